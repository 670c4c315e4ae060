// SPDX-License-Identifier: MIT
// test_chat_agent.cpp: keepaway/chat_agent.hpp, the CHAT keepers: PPR over a model of the Keepaway state.
// With phi held at 1 the keepers play the model exactly (a model that answers with the hand-coded rule plays
// the same episodes as the hand-coded policy; an unconfident one plays always-hold through a0); with phi0 = 0
// the model is never asked; phi decays per decision of each keeper; the model is held by reference.
#include "chatrl/domains/keepaway/chat_agent.hpp"
#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/domains/keepaway/policies.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

using namespace chatrl;
using namespace chatrl::domains::keepaway;

namespace {

using Conf = Probability;

/// Answers with the hand-coded rule (policies.hpp) at a fixed confidence, and counts the questions.
struct HandModel {
  using Confidence = Conf;
  static constexpr std::size_t NUM_FEATURES = NUM_STATE_VARS;
  static constexpr std::size_t NUM_ACTIONS = chatrl::domains::keepaway::NUM_ACTIONS;
  Conf confidence;
  mutable std::uint64_t asked = 0;
  confidence::Prediction<Conf> predict(const Features<Q16_16>& f) const noexcept {
    ++asked;
    return {hand_action(f), confidence};
  }
};

using ChatK = ChatKeepers<Q16_16, HandModel, std::size_t{1} << 10>;
using P = ChatK::P;

PprParams<P, Conf> reuse(P phi0, P decay, Conf threshold) {
  auto pp = ChatK::ppr_params(threshold, convert<P>(ChatK::params_of(ParamSet::paper).epsilon));
  pp.phi0 = phi0;
  pp.phi_decay = decay;
  return pp;
}

template <class Brain>
std::vector<std::int32_t> durations(Brain& brain, std::uint64_t seed, int episodes) {
  Game<Q16_16> game(Era::v19, seed);
  std::vector<std::int32_t> d;
  for (int e = 0; e < episodes; ++e) d.push_back(game.episode(brain).duration());
  return d;
}

}  // namespace

TEST_CASE("chat keepers: phi held at 1 and a confident model play the model's policy exactly", "[keepaway][chat]") {
  constexpr std::uint64_t seed = 11;
  constexpr int episodes = 60;
  const HandModel model{Conf::one(), 0};
  auto keepers = std::make_unique<ChatK>(ChatK::params_of(ParamSet::paper),
                                           reuse(P::one(), P::one(), Conf::from_ratio(9, 10)), model, seed);
  const auto chat = durations(*keepers, seed, episodes);
  BenchmarkPolicy<Q16_16> hand(PolicyKind::hand, seed);
  const auto reference = durations(hand, seed, episodes);
  CHECK(chat == reference);  // the learner learns, but every action is the model's
  const PprCounts c = keepers->counts();
  CHECK(c.total() > 300);
  CHECK(c.model == c.total());
  CHECK(model.asked == c.total());
  CHECK(keepers->phi(0) == P::one());
}

TEST_CASE("chat keepers: below the threshold the default action (Hold) is taken", "[keepaway][chat]") {
  constexpr std::uint64_t seed = 12;
  const HandModel model{Conf::from_ratio(1, 2), 0};
  auto keepers = std::make_unique<ChatK>(ChatK::params_of(ParamSet::paper),
                                           reuse(P::one(), P::one(), Conf::from_ratio(9, 10)), model, seed);
  const auto chat = durations(*keepers, seed, 60);
  BenchmarkPolicy<Q16_16> hold(PolicyKind::hold, seed);
  CHECK(chat == durations(hold, seed, 60));
  const PprCounts c = keepers->counts();
  CHECK(c.default_action == c.total());
  CHECK(c.model == 0);
  // at the threshold exactly the model is followed (Algorithm 1: confidence >= T)
  const HandModel at{Conf::from_ratio(9, 10), 0};
  ChatK k2(ChatK::params_of(ParamSet::paper), reuse(P::one(), P::one(), Conf::from_ratio(9, 10)), at,
             seed);
  durations(k2, seed, 5);
  CHECK(k2.counts().model == k2.counts().total());
}

TEST_CASE("chat keepers: with phi0 = 0 the model is never asked; phi decays per decision", "[keepaway][chat]") {
  constexpr std::uint64_t seed = 13;
  const HandModel model{Conf::one(), 0};
  ChatK none(ChatK::params_of(ParamSet::paper), reuse(P{}, P::from_ratio(999, 1000), Conf::one()), model,
               seed);
  durations(none, seed, 40);
  CHECK(model.asked == 0);
  CHECK(none.counts().model + none.counts().default_action == 0);
  CHECK(none.counts().explore > 0);
  CHECK(none.counts().exploit > none.counts().explore);

  const HandModel m2{Conf::one(), 0};
  ChatK decaying(ChatK::params_of(ParamSet::paper),
                   ChatK::ppr_params(Conf::from_ratio(9, 10), P::from_ratio(1, 10)), m2, seed);
  durations(decaying, seed, 40);
  // each keeper's phi is 0.999^(its decisions + 1) (phi0 = PhiD), multiplied in the same arithmetic here
  std::uint64_t decisions = 0;
  double expected = 0, variance = 0;  // the model is asked at decision i with probability 0.999^(i + 1)
  for (int k = 0; k < NUM_KEEPERS; ++k) {
    P phi = P::from_ratio(999, 1000);
    std::uint64_t n = 0;
    while (decaying.phi(k) < phi && n < 100000) {
      const double p = phi.to_double();
      expected += p;
      variance += p * (1 - p);
      phi = phi * P::from_ratio(999, 1000);
      ++n;
    }
    CHECK(phi == decaying.phi(k));
    decisions += n;
  }
  CHECK(decisions == decaying.counts().total());
  CHECK(decisions > 600);
  // the model is always confident, so the model branch is taken exactly when it is asked
  CHECK(m2.asked == decaying.counts().model);
  CHECK(std::abs(static_cast<double>(decaying.counts().model) - expected) < 4 * std::sqrt(variance));
}

TEST_CASE("chat keepers: the model is held by reference, so a temporary is refused", "[keepaway][chat]") {
  using Params = ChatK::Params;
  using Reuse = PprParams<P, Conf>;
  STATIC_REQUIRE(std::is_constructible_v<ChatK, Params, Reuse, const HandModel&, std::uint64_t>);
  STATIC_REQUIRE_FALSE(std::is_constructible_v<ChatK, Params, Reuse, HandModel, std::uint64_t>);
}
