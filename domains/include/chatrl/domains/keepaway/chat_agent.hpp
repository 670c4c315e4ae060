// SPDX-License-Identifier: MIT
// keepaway/chat_agent.hpp: CHAT keepers (Wang & Taylor 2017, section 6): the framework's SMDP SARSA keepers
// (one learner per keeper over 13 variables x 32 tilings, agent.hpp's parameters) whose every decision goes
// through probabilistic policy reuse (ppr.hpp, Algorithm 1) with a confidence model of a demonstration: with
// probability phi the model is asked, its action taken where confidence >= T, else the default action a0
// (Hold); otherwise epsilon-greedy on Q. Each keeper is its own agent, as in the framework's three processes,
// so each has its own phi, decayed per decision (PhiD = 0.999, section 4.3). With phi0 = 0 this is learning
// with no prior. It is a Brain for Players::decide. RAM: LearningKeepers' plus 3 x sizeof(Ppr); the model is
// held by reference (a header model stays in flash), so it must outlive the keepers.
#pragma once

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

template <class W, class Model, std::size_t Memory = DEFAULT_MEMORY>
class ChatKeepers {
 public:
  using Base = LearningKeepers<W, Memory>;
  using Coder = typename Base::Coder;
  using Learner = typename Base::Learner;
  using Unit = typename Base::Unit;
  using Tiles = typename Base::Tiles;
  using Params = typename Base::Params;
  using P = probability_t<W>;
  using Confidence = typename Model::Confidence;
  using Reuse = Ppr<P, Confidence>;
  static_assert(Model::NUM_FEATURES == NUM_STATE_VARS, "a Keepaway model reads the 13 state variables");
  static_assert(Model::NUM_ACTIONS == keepaway::NUM_ACTIONS, "a Keepaway model answers Hold, Pass1 or Pass2");

  /// CHAT's Keepaway settings: phi0 = PhiD = 0.999, a0 = Hold, epsilon from the learner's parameters.
  static constexpr PprParams<P, Confidence> ppr_params(Confidence threshold, P epsilon) noexcept {
    return {P::from_ratio(999, 1000), P::from_ratio(999, 1000), threshold, HOLD, epsilon};
  }

  ChatKeepers(Params p, PprParams<P, Confidence> reuse, const Model& model, std::uint64_t seed) noexcept
      : learners_{Learner(p.learner), Learner(p.learner), Learner(p.learner)},
        ppr_{Reuse(reuse), Reuse(reuse), Reuse(reuse)},
        model_(model),
        rng_(seed, AGENT_STREAM) {}
  /// The keepers keep a reference to the model: a temporary would dangle.
  ChatKeepers(Params, PprParams<P, Confidence>, const Model&&, std::uint64_t) = delete;

  /// When false, actions are greedy on Q (no model, no exploration) and nothing is learned.
  void set_learning(bool on) noexcept { learning_ = on; }

  template <class S>
  std::size_t start(int keeper, const Features<S>& f) noexcept {
    const std::size_t a = choose(keeper, f);
    if (learning_) learner(keeper).start(tiles_, a, q_);
    return a;
  }
  template <class S>
  std::size_t step(int keeper, std::int32_t reward_cycles, const Features<S>& f) noexcept {
    const std::size_t a = choose(keeper, f);
    if (learning_) learner(keeper).step(W::from_int(reward_cycles), Unit::one(), tiles_, a, q_);
    return a;
  }
  void end(int keeper, std::int32_t reward_cycles) noexcept {
    if (learning_) learner(keeper).end(W::from_int(reward_cycles));
  }

  /// PPR branch counts summed over the keepers.
  PprCounts counts() const noexcept {
    PprCounts c{};
    for (const auto& r : ppr_) {
      c.model += r.counts().model;
      c.default_action += r.counts().default_action;
      c.explore += r.counts().explore;
      c.exploit += r.counts().exploit;
    }
    return c;
  }
  P phi(int keeper) const noexcept { return ppr_[index(keeper)].phi(); }
  const Learner& learner_of(int keeper) const noexcept { return learners_[index(keeper)]; }

 private:
  static constexpr std::size_t index(int k) noexcept {
    return k >= 0 && k < NUM_KEEPERS ? static_cast<std::size_t>(k) : 0;
  }
  Learner& learner(int k) noexcept { return learners_[index(k)]; }

  template <class S>
  std::size_t choose(int keeper, const Features<S>& f) noexcept {
    Coder::active_tiles(f, tiles_);
    learner(keeper).values(tiles_, q_);
    if (!learning_) return greedy(q_, rng_);
    PprBranch branch{};
    return ppr_[index(keeper)].select(model_, f, q_, rng_, branch);
  }

  std::array<Learner, NUM_KEEPERS> learners_;
  std::array<Reuse, NUM_KEEPERS> ppr_;
  const Model& model_;
  Pcg32 rng_;
  Tiles tiles_{};
  typename Learner::Values q_{};
  bool learning_ = true;
};

}  // namespace chatrl::domains::keepaway
