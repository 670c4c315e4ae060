// SPDX-License-Identifier: MIT
// Golden test of exported J48 trees (issue #7): headers generated at build time from fixture files; on every
// check vector (every training row unless the fit said --checks) the core evaluator must give the trainer's
// action and exactly its confidence, in the fixed build and in the Real<double> reference build of the same
// template. Also: the model plugs into Ppr unchanged.
#include <catch2/catch.hpp>

#include <chatrl/host/real.hpp>
#include <chatrl/models/diabetes_tree.hpp>
#include <chatrl/models/glass_tree_ova2.hpp>
#include <chatrl/models/iris_tree.hpp>
#include <chatrl/ppr.hpp>
#include <chatrl/rng.hpp>

#include <array>
#include <cstddef>

namespace {

template <std::size_t NF, std::size_t NC, class Model>
void check_tree(const Model& model, const std::int32_t (&inputs)[NC][NF], const std::uint16_t (&actions)[NC],
                const std::int32_t (&confidences)[NC]) {
  using Fixed = chatrl::Q16_16;
  using Ref = chatrl::confidence::Tree<chatrl::RealD, NF, Model::NUM_ACTIONS, Model::NUM_NODES>;
  const Ref reference{model.nodes()};
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < NC; ++i) {
    std::array<Fixed, NF> x{};
    std::array<chatrl::RealD, NF> xr{};
    for (std::size_t j = 0; j < NF; ++j) {
      x[j] = Fixed::from_raw(inputs[i][j]);
      xr[j] = chatrl::RealD::from_double(x[j].to_double());
    }
    const auto p = model.predict(x);
    const auto r = reference.predict(xr);
    CAPTURE(i);
    if (p.action != actions[i] || p.confidence.raw() != confidences[i]) ++mismatches;
    CHECK(p.action == actions[i]);
    CHECK(p.confidence.raw() == confidences[i]);
    CHECK(r.action == p.action);
    CHECK(r.confidence.to_double() == p.confidence.to_double());
  }
  CHECK(mismatches == 0);
}

}  // namespace

TEST_CASE("golden: iris tree (Weka's tree) answers as the trainer on all 150 rows", "[models][tree]") {
  namespace m = chatrl::models::iris_tree;
  static_assert(m::NUM_NODES == 9 && m::NUM_CHECKS == 150, "Weka's iris tree has 9 nodes");
  static_assert(m::info.kind == chatrl::ModelKind::tree);
  check_tree(m::model, m::check_input_raw, m::check_action, m::check_confidence_raw);
}

TEST_CASE("golden: glass one-vs-all tree gives action 1 with the trainer's P(1 | leaf) on every row", "[models][tree]") {
  namespace m = chatrl::models::glass_tree_ova2;
  static_assert(m::ONE_VS_ALL_ACTION == 1);
  check_tree(m::model, m::check_input_raw, m::check_action, m::check_confidence_raw);
}

TEST_CASE("golden: diabetes tree agrees on 200 evenly spaced rows", "[models][tree]") {
  namespace m = chatrl::models::diabetes_tree;
  static_assert(m::NUM_CHECKS == 200);
  check_tree(m::model, m::check_input_raw, m::check_action, m::check_confidence_raw);
}

TEST_CASE("golden: an exported tree drives Ppr with no conversion", "[models][tree]") {
  namespace m = chatrl::models::iris_tree;
  using P = chatrl::Probability;
  chatrl::Ppr<P, P> ppr({P::one(), P::from_double(0.999), P::from_raw(m::info.threshold_raw), 0, P::from_double(0.1)});
  chatrl::Pcg32 rng(1, 2);
  std::array<chatrl::Q16_16, m::NUM_FEATURES> x{};
  for (std::size_t j = 0; j < m::NUM_FEATURES; ++j) x[j] = chatrl::Q16_16::from_raw(m::check_input_raw[60][j]);
  const std::array<chatrl::Q16_16, m::NUM_ACTIONS> q{};
  chatrl::PprBranch branch{};
  const std::size_t a = ppr.select(m::model, x, q, rng, branch);
  CHECK(branch == chatrl::PprBranch::model);  // phi = 1 and the leaf is 47/48 > 0.85 confident
  CHECK(a == m::check_action[60]);
}
