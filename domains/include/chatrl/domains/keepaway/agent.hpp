// SPDX-License-Identifier: MIT
// keepaway/agent.hpp: the learning keepers, the framework's LinearSarsaAgent (KA; research notes 5.2-5.3), as
// N chatrl::Agent instances (a Team: 3v2 by default): each keeper is one agent (SMDP SARSA(lambda) over the
// 4 N + 2 M - 3 state variables x 32 tilings, 416 active tiles for 3v2, the framework's widths), reward = cycles
// since the keeper's last decision, gamma = 1, all drawing from one generator (seed, AGENT_STREAM). Keepers<W, Memory, Tables, Selector> is a
// Brain for Players::decide (start / step / end by keeper index); the selector is epsilon-greedy with random ties
// (LearningKeepers: no prior) or PPR over a model (ChatKeepers, chat_agent.hpp).
// RAM: NUM_KEEPERS x (3 x Memory x sizeof(W) weights + 3 x Memory x 2 B trace index + TRACE_CAPACITY x 8 B
// + 2 x 416 x 4 B tiles + Memory / 8 B); for Memory = 2^14 and Q16.16 weights, 3 x 300 KB. With one table
// shared by the three learners (KeeperTables::shared, the framework's hive mind) two tables fewer. Cost per
// decision: 416 hashes, 3 Q sums (shared by action selection and the update), at most 416 weight updates.
#pragma once

#include "chatrl/agent.hpp"
#include "chatrl/domains/keepaway/features.hpp"
#include "chatrl/domains/keepaway/policies.hpp"
#include "chatrl/domains/keepaway/spec.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/q_function.hpp"
#include "chatrl/rng.hpp"
#include "chatrl/sarsa.hpp"
#include "chatrl/tile_coding.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

namespace chatrl::domains::keepaway {

/// Room for one state's tiles with lambda = 0 (both parameter sets); more only matters for lambda > 0.
inline constexpr std::size_t TRACE_CAPACITY = 1024;
inline constexpr std::size_t DEFAULT_MEMORY = std::size_t{1} << 14;

enum class ParamSet : std::uint8_t { paper, framework };

/// One weight table per keeper (the framework's default: a process and a weight file per keeper) or one table
/// the keepers share (its "hive mind" option, weights in shared memory). Each keeper keeps its own SMDP
/// bookkeeping (last tiles, action, Q(s, a)) either way.
enum class KeeperTables : std::uint8_t { per_keeper, shared };

constexpr const char* to_string(KeeperTables t) noexcept {
  switch (t) {
    case KeeperTables::per_keeper: return "per-keeper";
    case KeeperTables::shared: return "shared";
  }
  return "invalid tables";
}

constexpr const char* to_string(ParamSet p) noexcept {
  switch (p) {
    case ParamSet::paper: return "paper";
    case ParamSet::framework: return "framework";
  }
  return "invalid params";
}

/// A keeper's agent spec: SARSA on team T's Keepaway CMAC, weights in W, a trace list of TraceCapacity entries.
template <class W, std::size_t Memory, class T = Team3v2, std::size_t TraceCapacity = TRACE_CAPACITY>
struct KeeperSpec {
  using Weight = W;
  using Coder = TileCoder<KeepawayCmac<Memory, T>>;
  static constexpr std::size_t NUM_ACTIONS = T::NUM_ACTIONS;
  static_assert(Coder::NUM_ACTIVE <= TraceCapacity, "lambda = 0 traces hold one state's active tiles");
  static constexpr LearnerKind LEARNER = LearnerKind::sarsa;
  static constexpr std::size_t TRACE_CAPACITY = TraceCapacity;
};

/// The smallest trace list a keeper can have: one state's active tiles. Both parameter sets have lambda = 0, where
/// the learner's one-step path never reads the list, so a keeper learns the same bits with it as with
/// TRACE_CAPACITY (the small-memory configurations of port/README.md use it: 608 entries less per keeper in 3v2).
template <std::size_t Memory, class T = Team3v2>
inline constexpr std::size_t ONE_STATE_TRACES = TileCoder<KeepawayCmac<Memory, T>>::NUM_ACTIVE;

/// Learning parameters and exploration of a keeper.
template <class Unit>
struct KeeperParams {
  LearnerParams<Unit> learner;
  Unit epsilon;
};

/// CHAT section 4.3: alpha 0.05, epsilon 0.1, gamma 1 (lambda not given: 0, as the framework).
/// KA LinearSarsaAgent: alpha 0.125, epsilon 0.01, gamma 1, lambda 0, min trace 0.01.
template <class Unit>
constexpr KeeperParams<Unit> keeper_params(ParamSet p) noexcept {
  if (p == ParamSet::framework)
    return {{Unit::from_ratio(1, 8), Unit::one(), Unit{}, Unit::from_ratio(1, 100)}, Unit::from_ratio(1, 100)};
  return {{Unit::from_ratio(1, 20), Unit::one(), Unit{}, Unit::from_ratio(1, 100)}, Unit::from_ratio(1, 10)};
}

namespace detail {
/// Keepers' shared table, a base so that per-keeper tables cost no byte (empty base).
template <class Table, KeeperTables Mode>
struct HiveTable {};
template <class Table>
struct HiveTable<Table, KeeperTables::shared> {
  Table hive{};
};
template <class W, std::size_t Memory, KeeperTables Tables, class T = Team3v2>
using keeper_table_t = std::conditional_t<Tables == KeeperTables::shared, SharedQ<QFunction<W, T::NUM_ACTIONS, Memory>>,
                                          QFunction<W, T::NUM_ACTIONS, Memory>>;
}  // namespace detail

/// The team's keepers as a Brain: keeper k's decisions go to agent k. When learning is off, each decision is the
/// agent's greedy action (random ties) and nothing is learned (the framework's "learned" policy).
template <class W, std::size_t Memory, KeeperTables Tables, class Selector, class T = Team3v2,
          std::size_t TraceCapacity = TRACE_CAPACITY>
class Keepers : private detail::HiveTable<QFunction<W, T::NUM_ACTIONS, Memory>, Tables> {
  static constexpr int NUM_KEEPERS = T::NUM_KEEPERS;

 public:
  using Team = T;
  using Spec = KeeperSpec<W, Memory, T, TraceCapacity>;
  using Table = QFunction<W, T::NUM_ACTIONS, Memory>;
  using Agent = chatrl::Agent<Spec, Selector, detail::keeper_table_t<W, Memory, Tables, T>>;
  using Cmac = KeepawayCmac<Memory, T>;
  using Coder = typename Agent::Coder;
  using Learner = typename Agent::Learner;
  using Unit = typename Agent::Unit;
  using Tiles = typename Agent::Tiles;
  static constexpr KeeperTables TABLES = Tables;

  using Selectors = std::array<Selector, static_cast<std::size_t>(T::NUM_KEEPERS)>;

  /// Every keeper starts with the same parameters and selector; all draw from Pcg32(seed, AGENT_STREAM).
  Keepers(const LearnerParams<Unit>& lp, const Selector& selector, std::uint64_t seed) noexcept
      : rng_(seed, AGENT_STREAM), agents_(make_agents(lp, &selector, 0, KeeperIndices{})) {}
  /// Each keeper with a selector of its own (DRoP: each keeper's confidence tables).
  Keepers(const LearnerParams<Unit>& lp, const Selectors& selectors, std::uint64_t seed) noexcept
      : rng_(seed, AGENT_STREAM), agents_(make_agents(lp, selectors.data(), 1, KeeperIndices{})) {}
  // The agents point at this object's generator (and hive table): a copy would share the original's.
  Keepers(const Keepers&) = delete;
  Keepers& operator=(const Keepers&) = delete;

  /// When false, actions are greedy and nothing is learned.
  void set_learning(bool on) noexcept { learning_ = on; }

  /// Takes other's action values (weight tables), nothing else: a checkpoint of a learning run, to be played
  /// greedily (set_learning(false)). Traces and SMDP bookkeeping stay this object's; call between episodes.
  void copy_values_from(const Keepers& other) noexcept {
    if constexpr (Tables == KeeperTables::shared) {
      this->hive = other.hive;
    } else {
      for (int k = 0; k < NUM_KEEPERS; ++k) agent(k).learner().q() = other.learner_of(k).q();
    }
  }

  template <class S>
  std::size_t start(int keeper, const Features<S, T>& f) noexcept {
    ++decisions_;
    return learning_ ? agent(keeper).start(f) : agent(keeper).act(f);
  }
  template <class S>
  std::size_t step(int keeper, std::int32_t reward_cycles, const Features<S, T>& f) noexcept {
    ++decisions_;
    if (!learning_) return agent(keeper).act(f);
    const auto cycles = static_cast<std::uint32_t>(reward_cycles > 0 ? reward_cycles : 0);
    return agent(keeper).step(W::from_int(reward_cycles), cycles, f);
  }
  void end(int keeper, std::int32_t reward_cycles) noexcept {
    if (learning_) agent(keeper).end(W::from_int(reward_cycles));
  }

  const Agent& agent_of(int keeper) const noexcept { return agents_[index(keeper)]; }
  const Learner& learner_of(int keeper) const noexcept { return agents_[index(keeper)].learner(); }
  std::uint64_t decisions() const noexcept { return decisions_; }

  /// PPR (or explore / exploit) branch counts summed over the keepers.
  PprCounts counts() const noexcept {
    PprCounts c{};
    for (const auto& a : agents_) {
      c.model += a.counts().model;
      c.default_action += a.counts().default_action;
      c.explore += a.counts().explore;
      c.exploit += a.counts().exploit;
    }
    return c;
  }

 private:
  using KeeperIndices = std::make_index_sequence<static_cast<std::size_t>(T::NUM_KEEPERS)>;
  /// The agents in keeper order (a braced list: constructed left to right), keeper k with selectors[k x stride].
  template <std::size_t... I>
  std::array<Agent, sizeof...(I)> make_agents(const LearnerParams<Unit>& lp, const Selector* selectors,
                                              std::size_t stride, std::index_sequence<I...>) noexcept {
    return {make_agent(lp, selectors[I * stride])...};
  }
  Agent make_agent(const LearnerParams<Unit>& lp, const Selector& selector) noexcept {
    if constexpr (Tables == KeeperTables::shared) {
      return Agent(lp, selector, rng_, SharedQ<Table>(this->hive));  // the base, constructed before agents_
    } else {
      return Agent(lp, selector, rng_);
    }
  }
  static constexpr std::size_t index(int k) noexcept {
    return k >= 0 && k < NUM_KEEPERS ? static_cast<std::size_t>(k) : 0;
  }
  Agent& agent(int k) noexcept { return agents_[index(k)]; }

  Pcg32 rng_;  // before agents_: they hold its address
  std::array<Agent, static_cast<std::size_t>(T::NUM_KEEPERS)> agents_;
  bool learning_ = true;
  std::uint64_t decisions_ = 0;
};

/// Learning with no prior: epsilon-greedy keepers. W: weight and Q format (Q16.16 on the MCU path, Real<double>
/// as reference); Tables: per keeper or shared.
template <class W, std::size_t Memory = DEFAULT_MEMORY, KeeperTables Tables = KeeperTables::per_keeper,
          class T = Team3v2, std::size_t TraceCapacity = TRACE_CAPACITY>
class LearningKeepers : public Keepers<W, Memory, Tables, EpsilonGreedy<unit_t<W>>, T, TraceCapacity> {
  using Base = Keepers<W, Memory, Tables, EpsilonGreedy<unit_t<W>>, T, TraceCapacity>;

 public:
  using Unit = typename Base::Unit;
  using Params = KeeperParams<Unit>;
  static constexpr Params params_of(ParamSet p) noexcept { return keeper_params<Unit>(p); }

  LearningKeepers(Params p, std::uint64_t seed) noexcept : Base(p.learner, EpsilonGreedy<Unit>(p.epsilon), seed) {}
};

}  // namespace chatrl::domains::keepaway
