// SPDX-License-Identifier: MIT
// Golden test of exported NNHAT models (issue #7): the int8 header against the trainer's double network on
// every training row: argmax agreement >= 99.5 %, and the confidence error within the bound the trainer
// measured and printed in the header (per-tensor int8: up to 0.3 on small over-fitted nets, mean < 0.005; see
// tools/chat-train/README.md). The Real<double> instantiation (no rounding) must agree as well.
#include <catch2/catch.hpp>

#include <chatrl/host/real.hpp>
#include <chatrl/models/iris_mlp.hpp>
#include <chatrl/models/keepaway_like_mlp.hpp>

#include <array>
#include <cmath>
#include <cstddef>

namespace {

template <class Model, std::size_t NF, std::size_t NC>
void check_mlp(const Model& model, const std::int32_t (&inputs)[NC][NF], const std::uint16_t (&actions)[NC],
               const std::int32_t (&confidences)[NC], double max_error, double mean_error) {
  std::size_t agree = 0;
  double worst = 0, total = 0;
  for (std::size_t i = 0; i < NC; ++i) {
    std::array<chatrl::Q16_16, NF> x{};
    for (std::size_t j = 0; j < NF; ++j) x[j] = chatrl::Q16_16::from_raw(inputs[i][j]);
    const auto p = model.predict(x);
    CHECK(p.confidence.raw() >= 0);
    CHECK(p.confidence.raw() <= chatrl::MODEL_CONFIDENCE_ONE_RAW);
    if (p.action == actions[i]) {
      ++agree;
      const double e = std::fabs(p.confidence.to_double() - confidences[i] / 1073741824.0);
      worst = std::max(worst, e);
      total += e;
    }
  }
  const double rate = static_cast<double>(agree) / static_cast<double>(NC);
  INFO("argmax agreement " << rate << ", max confidence error " << worst << ", mean " << total / NC);
  CHECK(rate >= 0.995);
  CHECK(worst <= max_error);
  CHECK(total / static_cast<double>(NC) <= mean_error);
}

}  // namespace

TEST_CASE("golden: keepaway-like NNHAT int8 agrees with the double network", "[models][mlp]") {
  namespace m = chatrl::models::keepaway_like_mlp;
  check_mlp(m::model, m::check_input_raw, m::check_action, m::check_confidence_raw, 1e-3, 1e-4);
}

TEST_CASE("golden: iris NNHAT int8 agrees with the double network", "[models][mlp]") {
  namespace m = chatrl::models::iris_mlp;
  check_mlp(m::model, m::check_input_raw, m::check_action, m::check_confidence_raw, 0.02, 1e-3);
}

TEST_CASE("golden: the float reference of the same template agrees with the int8 build", "[models][mlp]") {
  namespace m = chatrl::models::keepaway_like_mlp;
  using Ref = chatrl::confidence::Mlp<chatrl::RealD, m::NUM_FEATURES, m::HIDDEN1, m::HIDDEN2, m::NUM_ACTIONS>;
  const Ref reference{m::params};
  std::size_t agree = 0;
  for (std::size_t i = 0; i < m::NUM_CHECKS; ++i) {
    std::array<chatrl::Q16_16, m::NUM_FEATURES> x{};
    for (std::size_t j = 0; j < m::NUM_FEATURES; ++j) x[j] = chatrl::Q16_16::from_raw(m::check_input_raw[i][j]);
    if (reference.predict(x).action == m::model.predict(x).action) ++agree;
  }
  CHECK(static_cast<double>(agree) / m::NUM_CHECKS >= 0.995);
}

TEST_CASE("golden: the MLP is total on hostile inputs", "[models][mlp]") {
  namespace m = chatrl::models::keepaway_like_mlp;
  for (std::int32_t raw : {INT32_MIN, -1, 0, 1, INT32_MAX}) {
    std::array<chatrl::Q16_16, m::NUM_FEATURES> x{};
    for (auto& v : x) v = chatrl::Q16_16::from_raw(raw);
    const auto p = m::model.predict(x);
    CHECK(p.action < m::NUM_ACTIONS);
    CHECK(p.confidence.raw() >= 0);
    CHECK(p.confidence.raw() <= chatrl::MODEL_CONFIDENCE_ONE_RAW);
  }
}
