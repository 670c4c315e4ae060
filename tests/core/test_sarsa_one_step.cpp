// SPDX-License-Identifier: MIT
// Tests for core/include/chatrl/sarsa.hpp's one-step path (lambda = 0) and its Q(s', .) reuse: the learner must
// be bit-identical to the general trace-list update it replaces. reference::Learner below is that update as
// sarsa.hpp had it before the one-step path (trace list rebuilt every step, Q(s', a') and Q(s', a') after the
// update recomputed); both run the same random transitions, with duplicate and out-of-table tiles, saturating
// rewards, exploratory Q-learning steps, out-of-range actions and terminal steps, and their weight tables are
// compared byte for byte after every call. lambda > 0 and min_trace = 0 (the general path) are compared too.
#include "chatrl/sarsa.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

#include "chatrl/host/real.hpp"
#include "chatrl/q_function.hpp"
#include "chatrl/rng.hpp"
#include "chatrl/traces.hpp"

namespace {

namespace reference {

/// sarsa.hpp's LinearLearner before the one-step path, kept verbatim as the specification.
template <class Weight, std::size_t NumActions, std::size_t Memory, std::size_t NumActive, std::size_t TraceCapacity,
          chatrl::LearnerKind Kind>
class Learner {
 public:
  using Unit = chatrl::unit_t<Weight>;
  using Q = chatrl::QFunction<Weight, NumActions, Memory>;
  using Tiles = std::array<std::uint32_t, NumActive>;
  using Values = std::array<Weight, NumActions>;
  using TraceList = chatrl::Traces<Unit, TraceCapacity, NumActions * Memory>;

  explicit Learner(chatrl::LearnerParams<Unit> p) noexcept
      : params_(p), alpha_n_(p.alpha / static_cast<std::int32_t>(NumActive)) {}

  const Q& q() const noexcept { return q_; }
  const TraceList& traces() const noexcept { return traces_; }

  void start(const Tiles& tiles, std::size_t action) noexcept {
    traces_.clear();
    last_action_ = action;
    q_last_ = q_.value(tiles, action);
    set_traces(tiles, action);
  }
  void step(Weight reward, Unit discount, const Tiles& tiles, std::size_t action, bool greedy) noexcept {
    Weight target{};
    if constexpr (Kind == chatrl::LearnerKind::sarsa) {
      target = q_.value(tiles, action);
    } else {
      Values v{};
      for (std::size_t a = 0; a < NumActions; ++a) v[a] = q_.value(tiles, a);
      target = v[0];
      for (std::size_t a = 1; a < NumActions; ++a)
        if (target < v[a]) target = v[a];
    }
    const Weight delta = reward + chatrl::mul<Weight>(target, discount) - q_last_;
    update(delta);
    if constexpr (Kind == chatrl::LearnerKind::q_learning) {
      if (!greedy) traces_.clear();
    }
    traces_.decay(chatrl::mul<Unit>(discount, params_.lambda), params_.min_trace);
    last_action_ = action;
    q_last_ = q_.value(tiles, action);
    set_traces(tiles, action);
  }
  void end(Weight reward) noexcept {
    update(reward - q_last_);
    traces_.clear();
  }
  std::size_t last_action() const noexcept { return last_action_; }

 private:
  void update(Weight delta) noexcept {
    for (std::size_t i = 0; i < traces_.size(); ++i) {
      const auto& e = traces_[i];
      const Unit alpha_e = chatrl::mul<Unit>(alpha_n_, e.value);
      q_.add(e.key / Memory, static_cast<std::uint32_t>(e.key % Memory), chatrl::mul<Weight>(delta, alpha_e));
    }
  }
  void set_traces(const Tiles& tiles, std::size_t action) noexcept {
    for (std::uint32_t t : tiles) {
      for (std::size_t a = 0; a < NumActions; ++a) {
        const auto key = static_cast<std::uint32_t>(a * Memory + (t < Memory ? t : Memory - 1));
        if (a == action) {
          traces_.set(key, Unit::one());
        } else {
          traces_.erase(key);
        }
      }
    }
  }

  chatrl::LearnerParams<Unit> params_;
  Unit alpha_n_;
  Q q_{};
  TraceList traces_{};
  std::size_t last_action_ = 0;
  Weight q_last_{};
};

}  // namespace reference

// 3 actions x 64 weights, 16 active tiles drawn from [0, 80): a state hashes some tiles twice and some
// outside the table (clamped to the last weight), the cases where traces and tiles differ.
constexpr std::size_t NUM_ACTIONS = 3, MEMORY = 64, NUM_ACTIVE = 16, CAPACITY = 40;

template <class W, chatrl::LearnerKind Kind>
struct Pair {
  using New = chatrl::LinearLearner<W, NUM_ACTIONS, MEMORY, NUM_ACTIVE, CAPACITY, Kind>;
  using Ref = reference::Learner<W, NUM_ACTIONS, MEMORY, NUM_ACTIVE, CAPACITY, Kind>;
  using Unit = typename New::Unit;
  New fresh;
  Ref ref;
  explicit Pair(chatrl::LearnerParams<Unit> p) : fresh(p), ref(p) {}
  bool same_weights() const {
    return std::memcmp(&fresh.q().table(), &ref.q().table(), sizeof(fresh.q().table())) == 0;
  }
};

template <class W>
W random_reward(chatrl::Pcg32& rng) {
  // Mostly small; sometimes near the Q16.16 limit, so weights, sums and TD errors saturate.
  if (rng.below(8) == 0) return W::from_int(static_cast<std::int32_t>(rng.below(60001)) - 30000);
  return W::from_ratio(static_cast<std::int32_t>(rng.below(2001)) - 1000, 100);
}

/// Runs `steps` random transitions through both learners; returns the number of calls compared. Every call
/// of the new learner alternates between the plain step and the step given Q(s', .) from values().
template <class W, chatrl::LearnerKind Kind>
int run_random(std::uint64_t seed, chatrl::LearnerParams<chatrl::unit_t<W>> params, int steps, bool check_traces) {
  using P = Pair<W, Kind>;
  using Unit = typename P::Unit;
  auto pair = std::make_unique<P>(params);
  chatrl::Pcg32 rng(seed, 7);
  typename P::New::Tiles tiles{};
  auto draw_state = [&] {
    for (auto& t : tiles) t = rng.below(80);
  };
  auto draw_action = [&]() -> std::size_t {
    return rng.below(50) == 0 ? NUM_ACTIONS + rng.below(3) : rng.below(NUM_ACTIONS);  // rarely out of range
  };
  int compared = 0;
  bool in_episode = false;
  for (int i = 0; i < steps; ++i) {
    CAPTURE(seed, i);
    const std::uint32_t what = rng.below(10);
    if (!in_episode || what == 0) {
      if (in_episode) {
        const W r = random_reward<W>(rng);
        pair->fresh.end(r);
        pair->ref.end(r);
      }
      draw_state();
      const std::size_t a = draw_action();
      if (rng.below(2) == 0) {
        pair->fresh.start(tiles, a);
      } else {
        typename P::New::Values q{};
        pair->fresh.values(tiles, q);
        pair->fresh.start(tiles, a, q);
      }
      pair->ref.start(tiles, a);
      in_episode = true;
    } else {
      const W r = random_reward<W>(rng);
      const Unit discount = rng.below(4) == 0 ? Unit::one() : Unit::from_ratio(rng.below(1001), 1000);
      draw_state();
      const std::size_t a = draw_action();
      const bool greedy = rng.below(3) != 0;
      if (i % 2 == 0) {
        pair->fresh.step(r, discount, tiles, a, greedy);
      } else {
        typename P::New::Values q{};
        pair->fresh.values(tiles, q);
        pair->fresh.step(r, discount, tiles, a, q, greedy);
      }
      pair->ref.step(r, discount, tiles, a, greedy);
    }
    REQUIRE(pair->same_weights());
    REQUIRE(pair->fresh.last_action() == pair->ref.last_action());
    if (check_traces) {
      const auto& tf = pair->fresh.traces();
      const auto& tr = pair->ref.traces();
      REQUIRE(tf.size() == tr.size());
      REQUIRE(tf.evictions() == tr.evictions());
      for (std::size_t k = 0; k < tf.size(); ++k) {
        REQUIRE(tf[k].key == tr[k].key);
        REQUIRE(tf[k].value == tr[k].value);
      }
    } else {
      REQUIRE(pair->fresh.traces().size() == 0);  // the one-step path keeps tiles, not traces
    }
    ++compared;
  }
  return compared;
}

template <class W>
chatrl::LearnerParams<chatrl::unit_t<W>> params_with(int alpha_percent, int lambda_percent, int min_trace_percent) {
  using U = chatrl::unit_t<W>;
  return {U::from_ratio(alpha_percent, 100), U::from_ratio(9, 10), U::from_ratio(lambda_percent, 100),
          U::from_ratio(min_trace_percent, 100)};
}

}  // namespace

TEST_CASE("sarsa: the lambda = 0 path equals the trace-list update, SARSA, fixed and float", "[sarsa]") {
  const std::uint64_t seed = GENERATE(as<std::uint64_t>{}, 1, 2, 3, 4);
  const int alpha = GENERATE(10, 100, 150);  // 1.5: steps overshoot, so Q16.16 weights saturate
  CAPTURE(seed, alpha);
  CHECK(run_random<chatrl::Q16_16, chatrl::LearnerKind::sarsa>(seed, params_with<chatrl::Q16_16>(alpha, 0, 1), 3000,
                                                               false) == 3000);
  CHECK(run_random<chatrl::RealD, chatrl::LearnerKind::sarsa>(seed, params_with<chatrl::RealD>(alpha, 0, 1), 3000,
                                                              false) == 3000);
}

TEST_CASE("sarsa: the lambda = 0 path equals the trace-list update, Q-learning, fixed and float", "[sarsa]") {
  const std::uint64_t seed = GENERATE(as<std::uint64_t>{}, 5, 6, 7, 8);
  const int alpha = GENERATE(10, 100, 150);
  CAPTURE(seed, alpha);
  CHECK(run_random<chatrl::Q16_16, chatrl::LearnerKind::q_learning>(seed, params_with<chatrl::Q16_16>(alpha, 0, 1),
                                                                    3000, false) == 3000);
  CHECK(run_random<chatrl::RealD, chatrl::LearnerKind::q_learning>(seed, params_with<chatrl::RealD>(alpha, 0, 1),
                                                                   3000, false) == 3000);
}

TEST_CASE("sarsa: lambda > 0 and min_trace = 0 keep the trace-list update, traces and evictions included",
          "[sarsa]") {
  const std::uint64_t seed = GENERATE(as<std::uint64_t>{}, 11, 12);
  // (lambda, min_trace) in percent; lambda = 0 with min_trace = 0 keeps zero traces, so it stays general.
  const auto lt = GENERATE(std::array<int, 2>{50, 1}, std::array<int, 2>{95, 1}, std::array<int, 2>{0, 0});
  CAPTURE(seed, lt[0], lt[1]);
  CHECK(run_random<chatrl::Q16_16, chatrl::LearnerKind::sarsa>(
            seed, params_with<chatrl::Q16_16>(10, lt[0], lt[1]), 2000, true) == 2000);
  CHECK(run_random<chatrl::Q16_16, chatrl::LearnerKind::q_learning>(
            seed, params_with<chatrl::Q16_16>(10, lt[0], lt[1]), 2000, true) == 2000);
  CHECK(run_random<chatrl::RealD, chatrl::LearnerKind::sarsa>(seed, params_with<chatrl::RealD>(10, lt[0], lt[1]),
                                                              2000, true) == 2000);
}

TEST_CASE("sarsa: one-tile learners (a hashed Q-table, as Mario's) take the one-step path identically", "[sarsa]") {
  using W = chatrl::Q16_16;
  using New = chatrl::LinearLearner<W, 4, 8, 1, 1, chatrl::LearnerKind::q_learning>;
  using Ref = reference::Learner<W, 4, 8, 1, 1, chatrl::LearnerKind::q_learning>;
  const auto p = params_with<W>(50, 0, 1);
  New fresh(p);
  Ref ref(p);
  chatrl::Pcg32 rng(21, 7);
  New::Tiles s = {rng.below(10)};
  fresh.start(s, 0);
  ref.start(s, 0);
  for (int i = 0; i < 5000; ++i) {
    CAPTURE(i);
    s[0] = rng.below(10);  // 8 and 9 clamp to weight 7
    const auto a = static_cast<std::size_t>(rng.below(4));
    const W r = random_reward<W>(rng);
    if (rng.below(20) == 0) {
      fresh.end(r);
      ref.end(r);
      fresh.start(s, a);
      ref.start(s, a);
    } else {
      New::Values q{};
      fresh.values(s, q);
      const bool greedy = rng.below(4) != 0;
      fresh.step(r, chatrl::unit_t<W>::from_ratio(9, 10), s, a, q, greedy);
      ref.step(r, chatrl::unit_t<W>::from_ratio(9, 10), s, a, greedy);
    }
    REQUIRE(std::memcmp(&fresh.q().table(), &ref.q().table(), sizeof(fresh.q().table())) == 0);
  }
}
