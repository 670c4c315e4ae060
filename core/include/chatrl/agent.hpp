// SPDX-License-Identifier: MIT
// agent.hpp: the one CHAT agent: an encoder (a CMAC, or any coder with the same interface), a linear
// learner (SMDP SARSA(lambda) or Watkins Q(lambda), sarsa.hpp) and an action selector in one slot:
// epsilon-greedy (learning with no prior) or probabilistic policy reuse over a confidence model (CHAT's
// Algorithm 1, ppr.hpp). Allocation-free; every size comes from the Spec:
//
//   struct MySpec {
//     using Weight = Q16_16;                          // Q values, rewards, TD errors (Real<double> as reference)
//     using Coder  = TileCoder<MyCmac>;               // static active_tiles(obs, tiles), NUM_ACTIVE, MEMORY
//     static constexpr std::size_t NUM_ACTIONS = 2;
//     static constexpr LearnerKind LEARNER = LearnerKind::sarsa;   // or q_learning (Watkins)
//     static constexpr std::size_t TRACE_CAPACITY = 1024;          // bounded eligibility traces
//   };
//   Pcg32 rng(seed, stream);
//   Agent<MySpec> agent(params, EpsilonGreedy<Unit>{epsilon}, rng);                // no prior
//   Agent<MySpec, PprSelector<Model>> chat(params, PprSelector<Model>(ppr, model), rng);  // CHAT
//   a = agent.start(obs);  a = agent.step(reward, duration, obs);  agent.end(reward);   // or truncate()
//
// The agent draws from the caller's generator (one stream may drive the environment too, or a team of
// agents). Several agents can learn one weight table: Table = SharedQ<QFunction<...>> (the keepaway
// framework's hive mind). act(obs) is the greedy policy and learns nothing. A selector is any type with
//   template <class Obs, class V, std::size_t N>
//   std::size_t select(const Obs&, const std::array<V, N>& q, Pcg32&, bool& exploited) noexcept;
//   void end_episode() noexcept;   const PprCounts& counts() const noexcept;
// so a new way of reusing knowledge plugs in without touching the learner. A selector that learns from reward
// (DRoP, drop.hpp) says `static constexpr bool LEARNS = true`; the agent then passes it the state's tiles,
//   select(obs, tiles, q, rng, exploited);  learn(reward, gamma^tau, next_tiles, next_q);  learn_terminal(reward);
// before the learner's own update at every step. Cost per decision: one coder call,
// one pass over the tiles for Q(s, .), the selector, and the learner's update (sarsa.hpp).
// RAM: the learner's (table, traces, last tiles) + NUM_ACTIVE x 4 B tiles + NUM_ACTIONS Q values + the selector.
#pragma once

#include "chatrl/checksum.hpp"
#include "chatrl/confidence/model.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/ppr.hpp"
#include "chatrl/q_function.hpp"
#include "chatrl/rng.hpp"
#include "chatrl/sarsa.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace chatrl {

/// How greedy ties are broken: uniformly at random (one draw, only on a tie) or toward the lowest action.
enum class TieBreak : std::uint8_t { random, lowest };

/// argmax_a values[a], ties to the lowest action (no draw).
template <class V, std::size_t N>
constexpr std::size_t lowest_argmax(const std::array<V, N>& values) noexcept {
  std::size_t best = 0;
  for (std::size_t a = 1; a < N; ++a)
    if (values[best] < values[a]) best = a;
  return best;
}

/// The model's input for an observation: the observation itself when it is the model's state vector. A
/// domain whose learner and model read different views of one state (Mario: a state id for the table, 27
/// features for the model) declares model_input(const ItsObservation&) in its own namespace (found by ADL).
template <class S, std::size_t N>
constexpr const std::array<S, N>& model_input(const std::array<S, N>& obs) noexcept {
  return obs;
}

/// Learning with no prior: with probability epsilon a uniformly random action, else greedy on Q.
template <class P>
class EpsilonGreedy {
 public:
  constexpr explicit EpsilonGreedy(P epsilon, TieBreak ties = TieBreak::random) noexcept
      : epsilon_(epsilon), ties_(ties) {}

  template <class Obs, class V, std::size_t N>
  constexpr std::size_t select(const Obs&, const std::array<V, N>& q, Pcg32& rng, bool& greedy) noexcept {
    std::size_t a = 0;
    if (ties_ == TieBreak::random) {
      bool explored = false;
      a = epsilon_greedy(q, epsilon_, rng, explored);
      greedy = !explored;
    } else {
      greedy = !(rng.uniform01<P>() < epsilon_);
      a = greedy ? lowest_argmax(q) : rng.below(static_cast<std::uint32_t>(N));
    }
    if (greedy) {
      ++counts_.exploit;
    } else {
      ++counts_.explore;
    }
    return a;
  }
  constexpr void end_episode() noexcept {}
  constexpr const PprCounts& counts() const noexcept { return counts_; }
  constexpr P epsilon() const noexcept { return epsilon_; }

 private:
  P epsilon_;
  TieBreak ties_;
  PprCounts counts_{};
};

/// CHAT's selector: probabilistic policy reuse (Algorithm 1) over a confidence model. The model is held
/// by pointer (a header model stays in flash) and must outlive the selector.
template <class Model, class P = Probability>
class PprSelector {
 public:
  using Confidence = typename Model::Confidence;
  using Params = PprParams<P, Confidence>;

  constexpr PprSelector(Params p, const Model& model) noexcept : ppr_(p), model_(&model) {}
  PprSelector(Params, const Model&&) = delete;  // a temporary model would dangle

  template <class Obs, class V, std::size_t N>
  constexpr std::size_t select(const Obs& obs, const std::array<V, N>& q, Pcg32& rng, bool& greedy) noexcept {
    PprBranch branch{};
    const std::size_t a = ppr_.select(*model_, model_input(obs), q, rng, branch);
    greedy = branch == PprBranch::exploit;
    return a;
  }
  constexpr void end_episode() noexcept { ppr_.end_episode(); }
  constexpr const PprCounts& counts() const noexcept { return ppr_.counts(); }
  constexpr P phi() const noexcept { return ppr_.phi(); }
  constexpr const Model& model() const noexcept { return *model_; }

 private:
  Ppr<P, Confidence> ppr_;
  const Model* model_;
};

/// gamma^tau by square-and-multiply (exact for gamma = 1 and tau = 1).
template <class Unit>
constexpr Unit discount_of(Unit gamma, std::uint32_t tau) noexcept {
  if (gamma == Unit::one() || tau == 0) return tau == 0 ? Unit::one() : gamma;
  Unit result = Unit::one();
  Unit base = gamma;
  for (std::uint32_t e = tau; e != 0; e >>= 1) {
    if ((e & 1U) != 0) result = mul<Unit>(result, base);
    base = mul<Unit>(base, base);
  }
  return result;
}

namespace detail {
template <class S, class = void>
struct selector_learns : std::false_type {};
template <class S>
struct selector_learns<S, std::void_t<decltype(S::LEARNS)>> : std::bool_constant<S::LEARNS> {};

template <class Spec>
using agent_table_t = QFunction<typename Spec::Weight, Spec::NUM_ACTIONS, Spec::Coder::MEMORY>;
template <class Spec>
using agent_unit_t = unit_t<typename Spec::Weight>;
}  // namespace detail

template <class Spec, class Selector = EpsilonGreedy<detail::agent_unit_t<Spec>>,
          class Table = detail::agent_table_t<Spec>>
class Agent {
 public:
  using Weight = typename Spec::Weight;
  using Coder = typename Spec::Coder;
  static constexpr std::size_t NUM_ACTIONS = Spec::NUM_ACTIONS;
  static constexpr std::size_t MEMORY = Coder::MEMORY;
  static constexpr std::size_t NUM_ACTIVE = Coder::NUM_ACTIVE;
  static constexpr LearnerKind LEARNER = Spec::LEARNER;
  using Learner = LinearLearner<Weight, NUM_ACTIONS, MEMORY, NUM_ACTIVE, Spec::TRACE_CAPACITY, LEARNER, Table>;
  using Unit = typename Learner::Unit;
  using Params = LearnerParams<Unit>;
  using Tiles = typename Learner::Tiles;
  using Values = typename Learner::Values;
  using SelectorType = Selector;
  static_assert(NUM_ACTIONS >= 1, "an agent needs at least one action");

  /// An agent with its own zeroed table, drawing from `random`; act_ties is the greedy policy's tie rule (act()).
  /// Not constexpr on purpose: an agent at namespace scope (an MCU program's) is then zero-initialised in .bss and
  /// constructed at start-up; a constant-initialised one would put its whole image, weights included, in flash.
  Agent(Params p, Selector selector, Pcg32& random, TieBreak act_ties = TieBreak::random) noexcept
      : learner_(p), selector_(selector), rng_(&random), act_ties_(act_ties) {}
  /// An agent on `table` (a SharedQ: other agents learn the same weights).
  Agent(Params p, Selector selector, Pcg32& random, Table table, TieBreak act_ties = TieBreak::random) noexcept
      : learner_(p, table), selector_(selector), rng_(&random), act_ties_(act_ties) {}

  /// First decision of an episode.
  template <class Obs>
  constexpr std::size_t start(const Obs& obs) noexcept {
    encode(obs);
    const std::size_t a = choose(obs);
    learner_.start(tiles_, a, q_);
    return a;
  }
  /// A later decision: the return since the last decision over its `duration` primitive steps (the SMDP's tau:
  /// r_1 + gamma r_2 + ... + gamma^(tau-1) r_tau, the plain sum when gamma = 1; the update discounts Q(s', a') by
  /// gamma^tau), and the new observation.
  template <class Obs>
  constexpr std::size_t step(Weight reward, std::uint32_t duration, const Obs& obs) noexcept {
    const Unit discount = discount_of(learner_.params().gamma, duration);
    encode(obs);
    if constexpr (LEARNING_SELECTOR) selector_.learn(reward, discount, tiles_, q_);
    const std::size_t a = choose(obs);
    learner_.step(reward, discount, tiles_, a, q_, greedy_);
    return a;
  }
  /// The episode ended in a terminal state (value 0) after reward.
  constexpr void end(Weight reward) noexcept {
    learner_.end(reward);
    if constexpr (LEARNING_SELECTOR) selector_.learn_terminal(reward);
    selector_.end_episode();
  }
  /// The episode was cut (a time limit): no terminal update; the next start() begins afresh.
  constexpr void truncate() noexcept { selector_.end_episode(); }

  /// The greedy action on Q (ties by act_ties); nothing is learned and the selector is not asked.
  template <class Obs>
  constexpr std::size_t act(const Obs& obs) noexcept {
    encode(obs);
    return act_ties_ == TieBreak::random ? greedy(q_, *rng_) : lowest_argmax(q_);
  }
  /// The same without a draw: ties to the lowest action (evaluation, export).
  template <class Obs>
  constexpr std::size_t greedy_action(const Obs& obs) const noexcept {
    Tiles tiles{};
    Values q{};
    Coder::active_tiles(obs, tiles);
    learner_.values(tiles, q);
    return lowest_argmax(q);
  }

  /// How each decision was taken (model, a0, explore, exploit); a no-prior agent counts explore / exploit.
  constexpr const PprCounts& counts() const noexcept { return selector_.counts(); }
  constexpr const Selector& selector() const noexcept { return selector_; }
  constexpr const Learner& learner() const noexcept { return learner_; }
  constexpr Learner& learner() noexcept { return learner_; }
  /// Q(s, .) of the last decision (start, step or act).
  constexpr const Values& last_values() const noexcept { return q_; }

  /// FNV-1a of the weight table (Fixed weights): the number the host-vs-device identity checks print.
  constexpr std::uint32_t checksum() const noexcept {
    static_assert(is_fixed_v<Weight>, "the checksum hashes raw Fixed weights");
    return chatrl::checksum(learner_.q().table());
  }

 private:
  static constexpr bool LEARNING_SELECTOR = detail::selector_learns<Selector>::value;

  /// The state's tiles and Q(s, .).
  template <class Obs>
  constexpr void encode(const Obs& obs) noexcept {
    Coder::active_tiles(obs, tiles_);
    learner_.values(tiles_, q_);
  }
  /// The selector's action for the encoded state.
  template <class Obs>
  constexpr std::size_t choose(const Obs& obs) noexcept {
    bool exploited = true;  // the selector's own account (its counts); Watkins' test is on the action itself
    std::size_t a = 0;
    if constexpr (LEARNING_SELECTOR) {
      a = selector_.select(obs, tiles_, q_, *rng_, exploited);
    } else {
      a = selector_.select(obs, q_, *rng_, exploited);
    }
    a = a < NUM_ACTIONS ? a : NUM_ACTIONS - 1;
    // Q(lambda) cuts the traces after an action that is not greedy: one whose value is below the maximum, whoever
    // chose it (a model's action or an exploratory draw that is also an argmax keeps them; Sutton & Barto 12.10).
    // SARSA never reads the flag: no pass over Q for it.
    if constexpr (LEARNER == LearnerKind::q_learning) greedy_ = !(q_[a] < q_[lowest_argmax(q_)]);
    return a;
  }

  Learner learner_;
  Selector selector_;
  Pcg32* rng_;
  TieBreak act_ties_;
  bool greedy_ = true;
  Tiles tiles_{};
  Values q_{};
};

}  // namespace chatrl
