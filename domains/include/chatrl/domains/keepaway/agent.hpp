// SPDX-License-Identifier: MIT
// keepaway/agent.hpp: the learning keepers, the framework's LinearSarsaAgent (KA; research notes 5.2-5.3) on
// chatrl's core: each keeper owns one SMDP SARSA(lambda) learner over the 13 state variables x 32 tilings
// (416 active tiles, the framework's widths), epsilon-greedy with random ties; reward = cycles since the
// keeper's last decision, gamma = 1. It is a Brain for Players::decide (start / step / end).
// RAM: NUM_KEEPERS x (3 x Memory x sizeof(W) weights + 3 x Memory x 2 B trace index + TRACE_CAPACITY x 8 B
// + 416 x 4 B last tiles + Memory / 8 B); for Memory = 2^14 and Q16.16 weights, 3 x 300 KB. With one table
// shared by the three learners (KeeperTables::shared, the framework's hive mind) two tables fewer: 529 KB. Cost per decision:
// 416 hashes, 3 Q sums (shared by action selection and the update), at most 416 weight updates (lambda = 0).
#pragma once

#include "chatrl/domains/keepaway/features.hpp"
#include "chatrl/domains/keepaway/policies.hpp"
#include "chatrl/domains/keepaway/spec.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/ppr.hpp"
#include "chatrl/q_function.hpp"
#include "chatrl/rng.hpp"
#include "chatrl/sarsa.hpp"
#include "chatrl/tile_coding.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace chatrl::domains::keepaway {

/// Room for one state's tiles with lambda = 0 (both parameter sets); more only matters for lambda > 0.
inline constexpr std::size_t TRACE_CAPACITY = 1024;
inline constexpr std::size_t DEFAULT_MEMORY = std::size_t{1} << 14;

enum class ParamSet : std::uint8_t { paper, framework };

/// One weight table per keeper (the framework's default: three processes, three weight files) or one table
/// the three keepers share (its "hive mind" option, weights in shared memory). Each keeper keeps its own SMDP
/// bookkeeping (last tiles, action, Q(s, a)) either way.
enum class KeeperTables : std::uint8_t { per_keeper, shared };

constexpr const char* to_string(KeeperTables t) noexcept {
  switch (t) {
    case KeeperTables::per_keeper: return "per-keeper";
    case KeeperTables::shared: return "shared";
  }
  return "invalid tables";
}

namespace detail {
/// LearningKeepers' shared table, a base so that per-keeper tables cost no byte (empty base).
template <class Table, KeeperTables Mode>
struct HiveTable {};
template <class Table>
struct HiveTable<Table, KeeperTables::shared> {
  HiveTable() = default;
  HiveTable(const HiveTable&) = delete;  // the learners point at this table: a copy would share the original's
  HiveTable& operator=(const HiveTable&) = delete;
  Table hive{};
};
}  // namespace detail

constexpr const char* to_string(ParamSet p) noexcept {
  switch (p) {
    case ParamSet::paper: return "paper";
    case ParamSet::framework: return "framework";
  }
  return "invalid params";
}

/// W: weight and Q format (Q16.16 on the MCU path, Real<double> as reference); Tables: per keeper or shared.
template <class W, std::size_t Memory = DEFAULT_MEMORY, KeeperTables Tables = KeeperTables::per_keeper>
class LearningKeepers : private detail::HiveTable<QFunction<W, NUM_ACTIONS, Memory>, Tables> {
 public:
  using Cmac = KeepawayCmac<Memory>;
  using Coder = TileCoder<Cmac>;
  using Table = QFunction<W, NUM_ACTIONS, Memory>;
  static constexpr KeeperTables TABLES = Tables;
  using Learner = LinearLearner<W, NUM_ACTIONS, Memory, Coder::NUM_ACTIVE, TRACE_CAPACITY, LearnerKind::sarsa,
                                std::conditional_t<Tables == KeeperTables::shared, SharedQ<Table>, Table>>;
  using Unit = typename Learner::Unit;
  using Tiles = typename Coder::Tiles;

  struct Params {
    LearnerParams<Unit> learner;
    Unit epsilon;
  };

  /// CHAT section 4.3: alpha 0.05, epsilon 0.1, gamma 1 (lambda not given: 0, as the framework).
  /// KA LinearSarsaAgent: alpha 0.125, epsilon 0.01, gamma 1, lambda 0, min trace 0.01.
  static constexpr Params params_of(ParamSet p) noexcept {
    if (p == ParamSet::framework)
      return {{Unit::from_ratio(1, 8), Unit::one(), Unit{}, Unit::from_ratio(1, 100)}, Unit::from_ratio(1, 100)};
    return {{Unit::from_ratio(1, 20), Unit::one(), Unit{}, Unit::from_ratio(1, 100)}, Unit::from_ratio(1, 10)};
  }

  LearningKeepers(Params p, std::uint64_t seed) noexcept
      : learners_{make_learner(p.learner), make_learner(p.learner), make_learner(p.learner)}, epsilon_(p.epsilon),
        rng_(seed, AGENT_STREAM) {}

  /// When false, actions are greedy and nothing is learned (the framework's "learned" policy).
  void set_learning(bool on) noexcept { learning_ = on; }

  template <class S>
  std::size_t start(int keeper, const Features<S>& f) noexcept {
    Learner& l = learner(keeper);
    const std::size_t a = choose(l, f);
    if (learning_) l.start(tiles_, a, q_);
    ++decisions_;
    return a;
  }
  template <class S>
  std::size_t step(int keeper, std::int32_t reward_cycles, const Features<S>& f) noexcept {
    Learner& l = learner(keeper);
    const std::size_t a = choose(l, f);
    if (learning_) l.step(W::from_int(reward_cycles), Unit::one(), tiles_, a, q_);
    ++decisions_;
    return a;
  }
  void end(int keeper, std::int32_t reward_cycles) noexcept {
    if (learning_) learner(keeper).end(W::from_int(reward_cycles));
  }

  const Learner& learner_of(int keeper) const noexcept { return learners_[index(keeper)]; }
  std::uint64_t decisions() const noexcept { return decisions_; }

 private:
  Learner make_learner(const LearnerParams<Unit>& lp) noexcept {
    if constexpr (Tables == KeeperTables::shared) {
      return Learner(lp, SharedQ<Table>(this->hive));  // the base, constructed before learners_
    } else {
      return Learner(lp);
    }
  }
  static constexpr std::size_t index(int k) noexcept {
    return k >= 0 && k < NUM_KEEPERS ? static_cast<std::size_t>(k) : 0;
  }
  Learner& learner(int k) noexcept { return learners_[index(k)]; }

  template <class S>
  std::size_t choose(const Learner& l, const Features<S>& f) noexcept {
    Coder::active_tiles(f, tiles_);
    l.values(tiles_, q_);
    bool explored = false;
    if (!learning_) return greedy(q_, rng_);
    return epsilon_greedy(q_, epsilon_, rng_, explored);
  }

  std::array<Learner, NUM_KEEPERS> learners_;
  Unit epsilon_;
  Pcg32 rng_;
  Tiles tiles_{};
  typename Learner::Values q_{};
  bool learning_ = true;
  std::uint64_t decisions_ = 0;
};

}  // namespace chatrl::domains::keepaway
