// SPDX-License-Identifier: MIT
// keepaway/chat_agent.hpp: CHAT keepers (Wang & Taylor 2017, section 6): the framework's SMDP SARSA keepers
// (agent.hpp's Keepers: one chatrl::Agent per keeper, 13 variables x 32 tilings) whose every decision goes
// through probabilistic policy reuse (the agent's PprSelector, CHAT's Algorithm 1) with a confidence model of a demonstration: with
// probability phi the model is asked, its action taken where confidence >= T, else the default action a0
// (Hold); otherwise epsilon-greedy on Q. Each keeper is its own agent, as in the framework's three processes,
// so each has its own phi, decayed per decision (PhiD = 0.999, section 4.3). With phi0 = 0 this is learning
// with no prior. It is a Brain for Players::decide. RAM: LearningKeepers' plus 3 x sizeof(PprSelector); the model is
// held by pointer (a header model stays in flash), so it must outlive the keepers.
#pragma once

#include "chatrl/agent.hpp"
#include "chatrl/domains/keepaway/agent.hpp"
#include "chatrl/domains/keepaway/features.hpp"
#include "chatrl/domains/keepaway/spec.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/ppr.hpp"
#include "chatrl/rng.hpp"
#include "chatrl/sarsa.hpp"
#include "chatrl/tile_coding.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::domains::keepaway {

inline constexpr std::size_t HOLD = 0;

/// A model that is never confident: with it (or with phi0 = 0) ChatKeepers learn with no prior.
template <class Conf>
struct NoModel {
  using Confidence = Conf;
  static constexpr std::size_t NUM_FEATURES = NUM_STATE_VARS;
  static constexpr std::size_t NUM_ACTIONS = keepaway::NUM_ACTIONS;
  template <class S>
  constexpr confidence::Prediction<Conf> predict(const std::array<S, NUM_FEATURES>&) const noexcept {
    return {HOLD, Conf{}};
  }
};

/// CHAT keepers: W the weight format, Model the confidence model (held by pointer: it must outlive them).
template <class W, class Model, std::size_t Memory = DEFAULT_MEMORY>
class ChatKeepers : public Keepers<W, Memory, KeeperTables::per_keeper, PprSelector<Model, probability_t<W>>> {
  using P_ = probability_t<W>;
  using Base = Keepers<W, Memory, KeeperTables::per_keeper, PprSelector<Model, P_>>;

 public:
  using Unit = typename Base::Unit;
  using Params = KeeperParams<Unit>;
  using P = P_;
  using Confidence = typename Model::Confidence;
  static_assert(Model::NUM_FEATURES == NUM_STATE_VARS, "a Keepaway model reads the 13 state variables");
  static_assert(Model::NUM_ACTIONS == keepaway::NUM_ACTIONS, "a Keepaway model answers Hold, Pass1 or Pass2");

  static constexpr Params params_of(ParamSet p) noexcept { return keeper_params<Unit>(p); }
  /// CHAT's Keepaway settings: phi0 = PhiD = 0.999, a0 = Hold, epsilon from the learner's parameters.
  static constexpr PprParams<P, Confidence> ppr_params(Confidence threshold, P epsilon) noexcept {
    return {P::from_ratio(999, 1000), P::from_ratio(999, 1000), threshold, HOLD, epsilon};
  }

  /// p.epsilon is not used: exploration is reuse's epsilon.
  ChatKeepers(Params p, PprParams<P, Confidence> reuse, const Model& model, std::uint64_t seed) noexcept
      : Base(p.learner, PprSelector<Model, P>(reuse, model), seed) {}
  /// The keepers keep a reference to the model: a temporary would dangle.
  ChatKeepers(Params, PprParams<P, Confidence>, const Model&&, std::uint64_t) = delete;

  P phi(int keeper) const noexcept { return this->agent_of(keeper).selector().phi(); }
};

}  // namespace chatrl::domains::keepaway
