// SPDX-License-Identifier: MIT
// Tests for core/include/chatrl/traces.hpp and sarsa.hpp: the bounded trace list (replacing, eviction when
// full, decay), and the linear SARSA / Q-learning updates against their closed forms, fixed vs float.
#include "chatrl/sarsa.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <memory>

#include "chatrl/host/real.hpp"
#include "chatrl/q_function.hpp"
#include "chatrl/traces.hpp"

using chatrl::Q16_16;
using Unit = chatrl::unit_t<Q16_16>;

TEST_CASE("traces: set replaces, erase removes, get reads", "[traces]") {
  chatrl::Traces<Unit, 4, 100> t;
  t.set(7, Unit::one());
  t.set(7, Unit::from_ratio(1, 2));
  CHECK(t.size() == 1);
  CHECK(t.get(7) == Unit::from_ratio(1, 2));
  CHECK(t.get(8) == Unit{});
  t.erase(7);
  CHECK(t.size() == 0);
  t.set(100, Unit::one());  // key out of range: ignored
  CHECK(t.size() == 0);
}

TEST_CASE("traces: when full, set evicts the smallest trace and counts it", "[traces]") {
  chatrl::Traces<Unit, 3, 100> t;
  t.set(1, Unit::from_ratio(9, 10));
  t.set(2, Unit::from_ratio(2, 10));
  t.set(3, Unit::from_ratio(5, 10));
  t.set(4, Unit::one());
  CHECK(t.size() == 3);
  CHECK(t.evictions() == 1);
  CHECK(t.get(2) == Unit{});  // the smallest went
  CHECK(t.get(1) == Unit::from_ratio(9, 10));
  CHECK(t.get(3) == Unit::from_ratio(5, 10));
  CHECK(t.get(4) == Unit::one());
}

TEST_CASE("traces: decay multiplies and drops traces below the minimum", "[traces]") {
  chatrl::Traces<Unit, 8, 100> t;
  t.set(1, Unit::one());
  t.set(2, Unit::from_ratio(1, 60));
  t.decay(Unit::from_ratio(1, 2), Unit::from_ratio(1, 100));
  CHECK(t.size() == 1);
  CHECK(t.get(1) == Unit::from_ratio(1, 2));
  CHECK(t.get(2) == Unit{});  // 1/60 * 1/2 = 0.0083 < 0.01: dropped
  t.set(3, Unit::from_ratio(1, 50));
  t.decay(Unit::from_ratio(1, 2), Unit::from_ratio(1, 100));
  CHECK(t.get(3) == Unit::from_ratio(1, 100));  // exactly at the minimum: kept (dropped only below it)
}

namespace {
template <class W>
using Toy = chatrl::LinearLearner<W, 2, 16, 4, 64>;

template <class W>
double terminal_value_after(int episodes, double reward) {
  using L = Toy<W>;
  using U = typename L::Unit;
  L learner({U::from_ratio(1, 10), U::one(), U{}, U::from_ratio(1, 100)});
  const typename L::Tiles tiles = {1, 5, 9, 13};
  for (int e = 0; e < episodes; ++e) {
    learner.start(tiles, 1);
    learner.end(W::from_double(reward));
  }
  return learner.q().value(tiles, 1).to_double();
}
}  // namespace

TEST_CASE("sarsa: a terminal reward is learned at rate alpha, Q_k = r (1 - (1 - alpha)^k)", "[sarsa]") {
  for (int k : {1, 5, 20, 100}) {
    const double closed = 8.0 * (1.0 - std::pow(0.9, k));
    CAPTURE(k);
    CHECK(terminal_value_after<chatrl::RealD>(k, 8.0) == Approx(closed).epsilon(1e-12));
    // Fixed: 4 weights, each step rounded to 0.5 LSB, k steps: |error| <= 4 * k * 0.5 LSB.
    CHECK(std::abs(terminal_value_after<Q16_16>(k, 8.0) - closed) <= 4.0 * k * 0.5 / 65536);
  }
}

TEST_CASE("sarsa: an SMDP step uses r + gamma^tau Q(s', a') - Q(s, a)", "[sarsa]") {
  using L = Toy<chatrl::RealD>;
  using U = L::Unit;
  L learner({U::from_double(0.5), U::one(), U{}, U::from_double(0.01)});
  const L::Tiles s = {0, 1, 2, 3}, s2 = {4, 5, 6, 7};
  for (std::uint32_t i = 4; i < 8; ++i) learner.q().set(0, i, chatrl::RealD::from_double(2.5));  // Q(s2, 0) = 10
  learner.start(s, 1);
  learner.step(chatrl::RealD::from_double(3.0), U::from_double(0.81), s2, 0);  // tau = 2, gamma = 0.9
  // delta = 3 + 0.81 * 10 - 0 = 11.1; Q(s, 1) moves by alpha * delta = 5.55.
  CHECK(learner.q().value(s, 1).value() == Approx(5.55));
  CHECK(learner.q().value(s2, 0).value() == Approx(10.0));
}

TEST_CASE("sarsa: lambda spreads the TD error back along the traces, Q-learning cuts them", "[sarsa]") {
  using U = chatrl::RealD;
  using L = chatrl::LinearLearner<U, 2, 16, 1, 64>;
  using LQ = chatrl::LinearLearner<U, 2, 16, 1, 64, chatrl::LearnerKind::q_learning>;
  const L::Tiles a = {0}, b = {1}, c = {2};
  L sarsa({U::from_double(1.0), U::one(), U::from_double(0.5), U::from_double(0.01)});
  sarsa.start(a, 0);
  sarsa.step(U{}, U::one(), b, 0);
  sarsa.end(U::from_double(4.0));
  CHECK(sarsa.q().value(b, 0).value() == Approx(4.0));  // e = 1
  CHECK(sarsa.q().value(a, 0).value() == Approx(2.0));  // e = lambda
  LQ q({U::from_double(1.0), U::one(), U::from_double(0.5), U::from_double(0.01)});
  q.start(a, 0);
  q.step(U{}, U::one(), b, 1, /*greedy=*/false);
  q.end(U::from_double(4.0));
  CHECK(q.q().value(b, 1).value() == Approx(4.0));
  CHECK(q.q().value(a, 0).value() == Approx(0.0));  // cut after the exploratory action
  (void)c;
}

TEST_CASE("sarsa: Q-learning bootstraps from the best next action", "[sarsa]") {
  using U = chatrl::RealD;
  using LQ = chatrl::LinearLearner<U, 3, 16, 1, 16, chatrl::LearnerKind::q_learning>;
  LQ q({U::from_double(1.0), U::from_double(0.9), U{}, U::from_double(0.01)});
  const LQ::Tiles s = {0}, s2 = {1};
  q.q().set(2, 1, U::from_double(5.0));
  q.q().set(0, 1, U::from_double(-1.0));
  q.start(s, 0);
  q.step(U::from_double(1.0), U::from_double(0.9), s2, 0);  // took action 0 but target uses max = 5
  CHECK(q.q().value(s, 0).value() == Approx(1.0 + 0.9 * 5.0));
}

TEST_CASE("sarsa: learners on one SharedQ update one table, each with its own bookkeeping", "[sarsa]") {
  using W = Q16_16;
  using Table = chatrl::QFunction<W, 2, 16>;
  using Own = chatrl::LinearLearner<W, 2, 16, 4, 64>;
  using Shared = chatrl::LinearLearner<W, 2, 16, 4, 64, chatrl::LearnerKind::sarsa, chatrl::SharedQ<Table>>;
  const chatrl::LearnerParams<Own::Unit> p{Own::Unit::from_ratio(1, 8), Own::Unit::one(), Own::Unit{},
                                           Own::Unit::from_ratio(1, 100)};
  const Own::Tiles s = {1, 5, 9, 13}, s2 = {2, 6, 10, 14};

  // One learner on a SharedQ is the learner on its own table, bit for bit (the wrapper only forwards).
  auto table = std::make_unique<Table>();
  Shared alone(p, chatrl::SharedQ<Table>(*table));
  Own own(p);
  for (int e = 0; e < 30; ++e) {
    alone.start(s, static_cast<std::size_t>(e % 2));
    own.start(s, static_cast<std::size_t>(e % 2));
    alone.step(W::from_int(3), Own::Unit::one(), s2, 1);
    own.step(W::from_int(3), Own::Unit::one(), s2, 1);
    alone.end(W::from_int(e % 7));
    own.end(W::from_int(e % 7));
  }
  CHECK(table->table() == own.q().table());
  CHECK(&alone.q().shared() == table.get());

  // Two learners on one table: the second sees the first's update, and its own pending Q(s, a) (taken before
  // that update) is what its TD error subtracts, as two framework processes on shared memory do.
  auto hive = std::make_unique<Table>();
  Shared a(p, chatrl::SharedQ<Table>(*hive)), b(p, chatrl::SharedQ<Table>(*hive));
  b.start(s, 0);                // b remembers Q(s, 0) = 0
  a.start(s, 0);
  a.end(W::from_int(8));        // Q(s, 0) += 8 / 8 = 1
  CHECK(b.q().value(s, 0).to_double() == Approx(1.0).margin(1e-4));
  b.end(W::from_int(8));        // delta = 8 - 0 (b's Q(s, 0) before a's update): + 1 more
  CHECK(a.q().value(s, 0).to_double() == Approx(2.0).margin(1e-4));
  CHECK(hive->value(s, 1) == W{});
}
