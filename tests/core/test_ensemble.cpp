// SPDX-License-Identifier: MIT
// Tests for core/include/chatrl/confidence/ensemble.hpp: the paper's five thresholds vote like a single
// threshold at their weighted median (0.7), and the ensemble plugs into PPR as a model.
#include "chatrl/confidence/ensemble.hpp"

#include <catch2/catch.hpp>

#include "chatrl/ppr.hpp"

using chatrl::Probability;
using chatrl::Q16_16;
using Stump = chatrl::confidence::StumpModel<Probability, 1, 3, 0>;
using Ensemble = chatrl::confidence::ThresholdEnsemble<Stump, 5>;

namespace {
constexpr std::array<Probability, 5> PAPER_THRESHOLDS = {
    Probability::from_double(0.5), Probability::from_double(0.6), Probability::from_double(0.7),
    Probability::from_double(0.8), Probability::from_double(0.9)};

chatrl::confidence::Prediction<Probability> ask(double confidence, std::size_t model_action) {
  const Stump stump(Q16_16{}, model_action, Probability::from_double(confidence), model_action,
                    Probability::from_double(confidence));
  const Ensemble e(stump, PAPER_THRESHOLDS, 0);
  return e.predict(std::array<Q16_16, 1>{});
}
}  // namespace

TEST_CASE("ensemble: thresholds 0.5..0.9 take the model's action from confidence 0.7 on", "[ensemble]") {
  CHECK(ask(0.95, 2).action == 2);
  CHECK(ask(0.95, 2).confidence == Probability::one());
  CHECK(ask(0.70, 2).action == 2);  // 0.5 + 0.6 + 0.7 = 1.8 against 0.8 + 0.9 = 1.7
  CHECK(std::abs(ask(0.70, 2).confidence.to_double() - 1.8 / 3.5) < 1e-8);
  CHECK(ask(0.69, 2).action == 0);  // 1.1 against 2.4: the default action
  CHECK(std::abs(ask(0.69, 2).confidence.to_double() - 2.4 / 3.5) < 1e-8);
  CHECK(ask(0.30, 1).action == 0);
  CHECK(ask(0.30, 0).action == 0);  // the model proposes a0 itself: every vote agrees
}

TEST_CASE("ensemble: used as PPR's model with threshold 0 it always answers", "[ensemble]") {
  const Stump stump(Q16_16{}, 1, Probability::from_double(0.75), 2, Probability::from_double(0.55));
  const Ensemble e(stump, PAPER_THRESHOLDS, 0);
  chatrl::Ppr<Probability, Probability> ppr({Probability::one(), Probability::one(), Probability{}, 0, Probability{}});
  chatrl::Pcg32 rng(1, 1);
  chatrl::PprBranch b{};
  const std::array<Q16_16, 3> q{};
  CHECK(ppr.select(e, std::array<Q16_16, 1>{Q16_16::from_int(-1)}, q, rng, b) == 1);
  CHECK(b == chatrl::PprBranch::model);
  CHECK(ppr.select(e, std::array<Q16_16, 1>{Q16_16::from_int(1)}, q, rng, b) == 0);  // 0.55 < 0.7
}
