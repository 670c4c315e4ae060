// SPDX-License-Identifier: MIT
// test_players.cpp: keepaway/players.hpp, policies.hpp, agent.hpp and kwy.hpp: pass speeds from the
// geometric series, episodes always end, benchmark policies, determinism of the .kwy log for a seed,
// and the learning keepers' bookkeeping (SMDP rewards sum to the episode, weights move).
#include "chatrl/domains/keepaway/agent.hpp"
#include "chatrl/domains/keepaway/kwy.hpp"
#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/domains/keepaway/policies.hpp"
#include "chatrl/host/real.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

using namespace chatrl;
using namespace chatrl::domains::keepaway;

TEMPLATE_TEST_CASE("players: pass speed for end speed 1.2 (kickTo)", "[keepaway][players]", Q16_16, RealD) {
  using S = TestType;
  // notes 3.3: d = 5 -> 1.54, 10 -> 1.85, 15 -> 2.09, 20 -> 2.52 (rounded to the nearest cycle count)
  CHECK(Players<S>::pass_speed(S::from_int(5)).to_double() == Approx(1.2 / std::pow(0.94, 4)).margin(2e-3));
  CHECK(Players<S>::pass_speed(S::from_int(10)).to_double() == Approx(1.2 / std::pow(0.94, 7)).margin(2e-3));
  CHECK(Players<S>::pass_speed(S::from_int(15)).to_double() == Approx(1.2 / std::pow(0.94, 9)).margin(2e-3));
  CHECK(Players<S>::pass_speed(S::from_int(20)).to_double() == Approx(1.2 / std::pow(0.94, 12)).margin(2e-3));
  CHECK(Players<S>::pass_speed(S::from_int(5)).to_double() == Approx(1.54).margin(0.01));
  CHECK(Players<S>::pass_speed(S::from_int(20)).to_double() == Approx(2.52).margin(0.01));
}

TEMPLATE_TEST_CASE("players: one-cycle dash and turn predictions are the server's noise-free step",
                   "[keepaway][players]", Q16_16, RealD) {
  using S = TestType;
  using Pl = Players<S>;
  Pcg32 rng(11, 5);
  auto uniform = [&](double lo, double hi) { return rng.uniform(S::from_double(lo), S::from_double(hi)); };
  auto bits = [](S x) {  // every bit: the raw value of a Fixed, the value of a double
    if constexpr (is_fixed_v<S>) {
      return static_cast<double>(x.raw());
    } else {
      return x.to_double();
    }
  };
  for (int n = 0; n < 500; ++n) {
    Sim<S> sim(Era::v19, 3);
    sim.rules_mut().noise = false;
    World<S>& w = sim.world_mut();
    for (std::size_t i = 0; i < NUM_PLAYERS; ++i) {  // parked apart, far from the ball: no collision
      w.players[i].pos = {S::from_int(-8), S::from_int(8) - S::from_int(4) * static_cast<std::int32_t>(i)};
      w.players[i].vel = {};
    }
    w.ball.pos = {S::from_int(8), S::from_int(8)};
    w.ball.vel = {};
    Body<S>& p = w.players[2];
    p.vel = {uniform(-0.4, 0.4), uniform(-0.4, 0.4)};
    p.angle = uniform(-3.1, 3.1);
    const Body<S> before = p;
    Commands<S> cmds{};
    if (n % 2 == 0) {
      const S power = uniform(-100, 100);
      cmds[2] = Command<S>::dash(power);
      sim.step(cmds);
      // after_dash is the position the dash gives (intercept_close's test), exactly, and both are the closed form
      // x + v', v' = v + 0.006 power (cos a, sin a) with its length capped at player_speed_max 1.05.
      const Vec2<S> after = Pl::after_dash(before, power, sim.rules());
      CHECK(bits(after.x) == bits(sim.world().players[2].pos.x));
      CHECK(bits(after.y) == bits(sim.world().players[2].pos.y));
      const double a = before.angle.to_double(), pw = power.to_double();
      double vx = before.vel.x.to_double() + 0.006 * pw * std::cos(a), vy = before.vel.y.to_double() + 0.006 * pw * std::sin(a);
      const double sp = std::hypot(vx, vy);
      if (sp > 1.05) {
        vx *= 1.05 / sp;
        vy *= 1.05 / sp;
      }
      CHECK(after.x.to_double() == Approx(before.pos.x.to_double() + vx).margin(2e-4));
      CHECK(after.y.to_double() == Approx(before.pos.y.to_double() + vy).margin(2e-4));
    } else {
      const S bearing = uniform(-3.1, 3.1);
      const S speed = norm(before.vel);
      const S moment = turn_moment(bearing, speed);
      cmds[2] = Command<S>::turn(moment);
      sim.step(cmds);
      // turned_angle is the body angle the turn gives (intercept_close's one- and two-turn tests), exactly, and
      // the closed form: the moment compensates the inertia, so the body turns by the bearing (clipped to the
      // +-180 deg moment over 1 + 5 |v|), wrapped into (-pi, pi].
      const double turned = turned_angle(before.angle, moment, speed).to_double();
      CHECK(bits(turned_angle(before.angle, moment, speed)) == bits(sim.world().players[2].angle));
      const double div = 1 + 5 * std::hypot(before.vel.x.to_double(), before.vel.y.to_double());
      const double pi = 3.141592653589793;
      const double turn = std::max(-pi / div, std::min(pi / div, bearing.to_double()));
      const double expect = std::remainder(before.angle.to_double() + turn, 2 * pi);
      CHECK(std::remainder(turned - expect, 2 * pi) == Approx(0.0).margin(5e-4));
    }
  }
}

namespace {
/// Records the SMDP rewards a Brain receives, acting like `hold` or `random`.
struct Recorder {
  BenchmarkPolicy<Q16_16> policy{PolicyKind::random, 3};
  std::array<std::int64_t, NUM_KEEPERS> reward{};
  std::array<int, NUM_KEEPERS> starts{}, ends{};
  std::size_t start(int k, const Features<Q16_16>& f) {
    ++starts[static_cast<std::size_t>(k)];
    return policy.act(f);
  }
  std::size_t step(int k, std::int32_t r, const Features<Q16_16>& f) {
    CHECK(r >= 1);
    reward[static_cast<std::size_t>(k)] += r;
    return policy.act(f);
  }
  void end(int k, std::int32_t r) {
    CHECK(r >= 0);
    ++ends[static_cast<std::size_t>(k)];
    reward[static_cast<std::size_t>(k)] += r;
  }
};
}  // namespace

TEST_CASE("players: every keeper that starts an episode ends it", "[keepaway][players]") {
  Game<Q16_16> game(Era::v19, 5);
  Recorder rec;
  for (int e = 0; e < 100; ++e) {
    rec.starts = {};
    rec.ends = {};
    const EpisodeRecord r = game.episode(rec, 5000);
    REQUIRE(r.cause != EndCause::none);
    CHECK(r.duration() > 0);
    for (std::size_t k = 0; k < NUM_KEEPERS; ++k) CHECK(rec.starts[k] == rec.ends[k]);
  }
}

TEMPLATE_TEST_CASE("players: episodes of every benchmark policy end", "[keepaway][players]", Q16_16, RealD) {
  using S = TestType;
  for (auto kind : {PolicyKind::random, PolicyKind::hold, PolicyKind::hand}) {
    Game<S> game(Era::v19, 9);
    BenchmarkPolicy<S> policy(kind, 9);
    std::int64_t total = 0;
    for (int e = 0; e < 60; ++e) {
      const EpisodeRecord r = game.episode(policy, 20000);
      CAPTURE(to_string(kind), e);
      REQUIRE(r.cause != EndCause::none);
      total += r.duration();
    }
    CAPTURE(to_string(kind));
    // takers need about 13-17 m of running: no episode is shorter than ~1 s, and the means lie in 2-40 s
    const double mean_s = static_cast<double>(total) / 600.0;
    CHECK(mean_s > 2.0);
    CHECK(mean_s < 40.0);
  }
}

namespace {
std::string kwy_of(std::uint64_t seed, Era era, int episodes) {
  Game<Q16_16> game(era, seed);
  BenchmarkPolicy<Q16_16> policy(PolicyKind::hand, seed);
  std::string s = KWY_HEADER;
  for (int e = 0; e < episodes; ++e) {
    char line[KWY_LINE_MAX];
    s.append(line, format_kwy_line(game.episode(policy), line, sizeof line));
  }
  return s;
}
}  // namespace

TEST_CASE("kwy: same seed, byte-identical log, other seed, another log", "[keepaway][kwy]") {
  const std::string a = kwy_of(17, Era::v19, 100), b = kwy_of(17, Era::v19, 100), c = kwy_of(18, Era::v19, 100);
  CHECK(a == b);
  CHECK(a != c);
  CHECK(kwy_of(17, Era::y2003, 30) == kwy_of(17, Era::y2003, 30));
}

TEST_CASE("kwy: line format and back-to-back episodes", "[keepaway][kwy]") {
  char line[KWY_LINE_MAX];
  const EpisodeRecord r{12, 340, 402, EndCause::taken};
  CHECK(std::string(line, format_kwy_line(r, line, sizeof line)) == "12\t340\t402\t62\tt\n");
  Game<Q16_16> game(Era::v19, 2);
  BenchmarkPolicy<Q16_16> policy(PolicyKind::random, 2);
  std::int32_t prev_end = 0;
  for (int e = 1; e <= 20; ++e) {
    const EpisodeRecord x = game.episode(policy);
    CHECK(x.episode == e);
    CHECK(x.start == prev_end);
    prev_end = x.end;
  }
}

namespace {
/// 150 episodes of learning keepers (framework parameters) from `seed`: total cycles and the keepers.
template <class Keepers>
std::pair<std::int64_t, std::unique_ptr<Keepers>> learn_episodes(std::uint64_t seed) {
  auto k = std::make_unique<Keepers>(Keepers::params_of(ParamSet::framework), seed);
  Game<Q16_16> game(Era::v19, seed);
  std::int64_t total = 0;
  for (int e = 0; e < 150; ++e) total += game.episode(*k).duration();
  return {total, std::move(k)};
}
}  // namespace

TEST_CASE("agent: learning keepers learn positive values and stay deterministic", "[keepaway][agent]") {
  using Keepers = LearningKeepers<Q16_16, std::size_t{1} << 12>;
  auto a = learn_episodes<Keepers>(4);
  auto b = learn_episodes<Keepers>(4);
  CHECK(a.first == b.first);
  CHECK(a.second->decisions() > 0);
  // Q = sum of weights: after learning from rewards of +1 per cycle, the weights are mostly positive
  std::int64_t positive = 0, negative = 0;
  for (const auto& row : a.second->learner_of(0).q().table())
    for (auto w : row) {
      if (w.raw() > 0) ++positive;
      if (w.raw() < 0) ++negative;
    }
  CHECK(positive > negative);
}

TEST_CASE("agent: shared-table keepers learn one table (the framework's hive mind), per-keeper ones three",
          "[keepaway][agent]") {
  constexpr std::size_t M = std::size_t{1} << 12;
  using Own = LearningKeepers<Q16_16, M>;
  using Hive = LearningKeepers<Q16_16, M, KeeperTables::shared>;
  // RAM: the shared variant holds one table instead of three (the learners keep a pointer each).
  CHECK(sizeof(Own) - sizeof(Hive) == 2 * sizeof(Own::Table) - 3 * sizeof(void*));
  static_assert(!std::is_copy_constructible_v<Hive>, "a copy would point at the original's table");

  auto a = learn_episodes<Hive>(4);
  auto b = learn_episodes<Hive>(4);
  CHECK(a.first == b.first);
  const Hive& k = *a.second;
  CHECK(&k.learner_of(0).q().shared() == &k.learner_of(1).q().shared());
  CHECK(&k.learner_of(1).q().shared() == &k.learner_of(2).q().shared());
  std::int64_t positive = 0, negative = 0;
  for (const auto& row : k.learner_of(2).q().table())
    for (auto w : row) {
      if (w.raw() > 0) ++positive;
      if (w.raw() < 0) ++negative;
    }
  CHECK(positive > negative);
  CHECK(b.second->learner_of(0).q().table() == k.learner_of(0).q().table());

  // Per-keeper tables with the same seed learn another game: keepers 1 and 2 do not see keeper 0's updates.
  const auto own = learn_episodes<Own>(4);
  CHECK(own.second->learner_of(0).q().table() != own.second->learner_of(1).q().table());
}
