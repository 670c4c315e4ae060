// SPDX-License-Identifier: MIT
// Golden test of exported GPHAT models (issue #7): headers generated at build time; on every training row
// the core fixed-point evaluator must choose the trainer's (double) action on >= 99.5 % of rows, with the
// confidence within 1e-3 of the trainer's (measured <= 3.3e-4: Q16.16 means and inputs dominate, see
// tools/chat-train/README.md). The Real<double> instantiation of the same template is checked the same way.
#include <catch2/catch.hpp>

#include <chatrl/host/real.hpp>
#include <chatrl/models/glass_gauss_diag.hpp>
#include <chatrl/models/iris_gauss.hpp>
#include <chatrl/models/keepaway_like_gphat.hpp>
#include <chatrl/ppr.hpp>

#include <array>
#include <cmath>
#include <cstddef>

namespace {

inline constexpr double CONFIDENCE_TOLERANCE = 1e-3;

template <class Model, std::size_t NF, std::size_t NC>
void check_gaussian(const Model& model, const std::int32_t (&inputs)[NC][NF], const std::uint16_t (&actions)[NC],
                    const std::int32_t (&confidences)[NC]) {
  using Ref = chatrl::confidence::Gaussian<chatrl::RealD, NF, Model::NUM_ACTIONS, Model::NUM_CLUSTERS,
                                           Model::W_FRAC_BITS>;
  const Ref reference{model.params(), model.mode()};
  std::size_t agree = 0, ref_agree = 0;
  double max_err = 0, ref_max_err = 0;
  for (std::size_t i = 0; i < NC; ++i) {
    std::array<chatrl::Q16_16, NF> x{};
    for (std::size_t j = 0; j < NF; ++j) x[j] = chatrl::Q16_16::from_raw(inputs[i][j]);
    const auto p = model.predict(x);
    const auto r = reference.predict(x);
    {  // predict stops hopeless clusters early: the decision on all full scores must be the same, bit for bit
      const auto g = model.log_scores_raw(x);
      std::size_t full_action = 0;
      std::int32_t full_confidence = 0;
      chatrl::confidence::detail::gaussian_decide_raw(model.view(), g.data(), full_action, full_confidence);
      CHECK(full_action == p.action);
      CHECK(full_confidence == p.confidence.raw());
    }
    const double want = confidences[i] / 1073741824.0;
    CHECK(p.action < Model::NUM_ACTIONS);
    CHECK(p.confidence.raw() >= 0);
    CHECK(p.confidence.raw() <= chatrl::MODEL_CONFIDENCE_ONE_RAW);
    if (p.action == actions[i]) {
      ++agree;
      max_err = std::max(max_err, std::fabs(p.confidence.to_double() - want));
    }
    if (r.action == actions[i]) {
      ++ref_agree;
      ref_max_err = std::max(ref_max_err, std::fabs(r.confidence.to_double() - want));
    }
  }
  const double rate = static_cast<double>(agree) / static_cast<double>(NC);
  const double ref_rate = static_cast<double>(ref_agree) / static_cast<double>(NC);
  INFO("fixed: agreement " << rate << ", max confidence error " << max_err << "; real: " << ref_rate << ", "
                           << ref_max_err);
  CHECK(rate >= 0.995);
  CHECK(max_err <= CONFIDENCE_TOLERANCE);
  CHECK(ref_rate >= 0.995);
  CHECK(ref_max_err <= CONFIDENCE_TOLERANCE);
}

}  // namespace

TEST_CASE("golden: keepaway-like GPHAT (classifiers for Pass1, Pass2 only) agrees with the trainer", "[models][gaussian]") {
  namespace m = chatrl::models::keepaway_like_gphat;
  check_gaussian(m::model, m::check_input_raw, m::check_action, m::check_confidence_raw);
  for (std::size_t i = 0; i < m::NUM_CHECKS; ++i) CHECK(m::check_action[i] != 0);  // Hold has no classifier
}

TEST_CASE("golden: iris GPHAT (full covariance, 3 actions) agrees with the trainer", "[models][gaussian]") {
  namespace m = chatrl::models::iris_gauss;
  check_gaussian(m::model, m::check_input_raw, m::check_action, m::check_confidence_raw);
}

TEST_CASE("golden: glass GPHAT (Weka's diagonal covariance, 6 of 7 actions present) agrees", "[models][gaussian]") {
  namespace m = chatrl::models::glass_gauss_diag;
  check_gaussian(m::model, m::check_input_raw, m::check_action, m::check_confidence_raw);
}

TEST_CASE("golden: the Gaussian is total on hostile inputs", "[models][gaussian]") {
  namespace m = chatrl::models::keepaway_like_gphat;
  for (std::int32_t raw : {INT32_MIN, -1, 0, 1, INT32_MAX}) {
    std::array<chatrl::Q16_16, m::NUM_FEATURES> x{};
    for (auto& v : x) v = chatrl::Q16_16::from_raw(raw);
    const auto p = m::model.predict(x);
    CAPTURE(raw);
    CHECK((p.action == 1 || p.action == 2));
    CHECK(p.confidence.raw() >= 0);
    CHECK(p.confidence.raw() <= chatrl::MODEL_CONFIDENCE_ONE_RAW);
  }
}
