// SPDX-License-Identifier: MIT
// test_perception.cpp: what keepaway players see (players.hpp perceive, perceive_players; README "Perception").
// rcssserver's visual quantisation of a movable object (quantize_step 0.1): distance exp(round(ln d / 0.1) 0.1)
// rounded to 0.1 m, direction rounded to 1 degree. Closed-form values, the +-5 % bound over random worlds, the
// exact mode, and the see_players switch (off by default; on: deterministic, another game).
#include "chatrl/domains/keepaway/kwy.hpp"
#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/domains/keepaway/policies.hpp"
#include "chatrl/host/real.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <string>

using namespace chatrl;
using namespace chatrl::domains::keepaway;

namespace {
using S = Q16_16;
constexpr double PI = 3.14159265358979323846;

World<S> two_bodies(double ox, double oy, double bx, double by) {
  World<S> w{};
  for (std::size_t j = 0; j < NUM_PLAYERS; ++j) w.players[j].pos = {S::from_int(-9), S::from_int(-9 + 3 * static_cast<int>(j))};
  w.players[0].pos = {S::from_double(ox), S::from_double(oy)};
  w.ball.pos = {S::from_double(bx), S::from_double(by)};
  return w;
}

std::string kwy_of(std::uint64_t seed, bool see_players, int episodes) {
  Game<S> game(Era::v19, seed);
  game.sim().rules_mut().see_players = see_players;
  BenchmarkPolicy<S> policy(PolicyKind::hand, seed);
  std::string log;
  char line[KWY_LINE_MAX];
  for (int e = 0; e < episodes; ++e) log.append(line, format_kwy_line(game.episode(policy), line, sizeof line));
  return log;
}
}  // namespace

TEST_CASE("perception: the ball's quantised distance and direction, closed form", "[keepaway][perception]") {
  const Rules<S> rules = Rules<S>::make(Era::v19);
  // 7.3 m dead ahead: ln 7.3 / 0.1 = 19.88 -> 20, e^2.0 = 7.389 -> 7.4 m; the direction 0 degrees stays.
  World<S> v = Players<S>::perceive(two_bodies(0, 0, 7.3, 0), 0, rules);
  CHECK(v.ball.pos.x.to_double() == Approx(7.4).margin(2e-3));
  CHECK(v.ball.pos.y.to_double() == Approx(0.0).margin(2e-3));
  // 10 m at 30.4 degrees: ln 10 / 0.1 = 23.03 -> 23, e^2.3 = 9.974 -> 10.0 m, seen at 30 degrees.
  const double a = 30.4 * PI / 180, r = 30.0 * PI / 180;
  v = Players<S>::perceive(two_bodies(1, 2, 1 + 10 * std::cos(a), 2 + 10 * std::sin(a)), 0, rules);
  CHECK(v.ball.pos.x.to_double() == Approx(1 + 10 * std::cos(r)).margin(3e-3));
  CHECK(v.ball.pos.y.to_double() == Approx(2 + 10 * std::sin(r)).margin(3e-3));
  // 0.7 m (a ball at the feet): ln 0.7 / 0.1 = -3.57 -> -4, e^-0.4 = 0.670 -> 0.7 m.
  v = Players<S>::perceive(two_bodies(0, 0, 0, 0.7), 0, rules);
  CHECK(v.ball.pos.y.to_double() == Approx(0.7).margin(2e-3));
  CHECK(v.ball.pos.x.to_double() == Approx(0.0).margin(2e-3));
}

TEST_CASE("perception: exact vision is the truth, quantised vision within 5 % and 1 degree", "[keepaway][perception]") {
  Rules<S> rules = Rules<S>::make(Era::v19);
  std::uint64_t s = 0x9e3779b97f4a7c15ULL;
  auto coord = [&]() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 40) / static_cast<double>(1ULL << 24) * 20.0 - 10.0;
  };
  for (int k = 0; k < 2000; ++k) {
    World<S> w{};
    for (auto& p : w.players) p.pos = {S::from_double(coord()), S::from_double(coord())};
    w.ball.pos = {S::from_double(coord()), S::from_double(coord())};
    rules.quantised_vision = false;
    const World<S> exact = Players<S>::perceive(w, 1, rules);
    REQUIRE(exact.ball.pos.x == w.ball.pos.x);
    REQUIRE(exact.ball.pos.y == w.ball.pos.y);
    rules.quantised_vision = true;
    World<S> v = Players<S>::perceive(w, 1, rules);
    Players<S>::perceive_players(w, 1, v);
    REQUIRE(v.players[1].pos.x == w.players[1].pos.x);  // the observer itself is not moved
    for (std::size_t j = 0; j <= NUM_PLAYERS; ++j) {
      if (j == 1) continue;
      const Vec2<S> truth = j == NUM_PLAYERS ? w.ball.pos : w.players[j].pos;
      const Vec2<S> seen = j == NUM_PLAYERS ? v.ball.pos : v.players[j].pos;
      const double dx = (truth - w.players[1].pos).x.to_double(), dy = (truth - w.players[1].pos).y.to_double();
      const double sx = (seen - w.players[1].pos).x.to_double(), sy = (seen - w.players[1].pos).y.to_double();
      const double d = std::hypot(dx, dy), ds = std::hypot(sx, sy);
      if (d < 0.05) continue;
      // e^0.05 - 1 = 5.13 % from the log step, 0.05 m from the rounding, and a little fixed-point slack.
      REQUIRE(std::abs(ds - d) <= 0.0513 * d + 0.05 + 2e-3);
      const double err = std::abs(std::remainder(std::atan2(sy, sx) - std::atan2(dy, dx), 2 * PI)) * 180 / PI;
      REQUIRE(err <= 0.5 + 0.05);
    }
  }
}

TEST_CASE("perception: see_players is off by default and on gives another deterministic game", "[keepaway][perception]") {
  CHECK_FALSE(Rules<S>::make(Era::v19).see_players);
  const std::string off = kwy_of(7, false, 40);
  CHECK(kwy_of(7, true, 40) == kwy_of(7, true, 40));
  CHECK(kwy_of(7, true, 40) != off);
}

TEST_CASE("perception: held_ball_belief stills a taker's belief of a ball another player can kick", "[keepaway][perception]") {
  // A keeper at (0, 0) with the ball 0.8 m ahead, rolling at 0.5 m/cycle; taker 3 at (4, 0), taker 4 far away.
  World<S> w{};
  for (std::size_t j = 0; j < NUM_PLAYERS; ++j) w.players[j].pos = {S::from_int(-9), S::from_int(-9 + 3 * static_cast<int>(j))};
  w.players[0].pos = {S{}, S{}};
  w.players[3].pos = {S::from_int(4), S{}};
  w.ball.pos = {S::from_double(0.8), S{}};
  w.ball.vel = {S{}, S::from_double(0.5)};
  w.time = 0;  // taker 3 sees at time 0 (sees(0, 3): (0 + 3) % 3 != 2)
  REQUIRE(Players<S>::sees(0, 3));
  Rules<S> rules = Rules<S>::make(Era::v19);
  REQUIRE_FALSE(rules.held_ball_belief);  // off by default
  BallBelief<S> off{}, on{}, keeper{};
  Players<S>::update_belief(w, 3, rules, off);
  CHECK(off.ball.vel.y.to_double() == Approx(0.5).margin(0.05));  // the perceived velocity
  rules.held_ball_belief = true;
  Players<S>::update_belief(w, 3, rules, on);
  CHECK(on.ball.vel.x == S{});
  CHECK(on.ball.vel.y == S{});
  CHECK(on.ball.pos.x == off.ball.pos.x);  // only the velocity changes
  // Taker 3's next unseen cycle is time 2 ((2 + 3) % 3 = 2): the belief rolls on, or stays with the rule on.
  World<S> w2 = w;
  w2.time = 2;
  REQUIRE_FALSE(Players<S>::sees(2, 3));
  BallBelief<S> rolled = off, still = on;
  rules.held_ball_belief = false;
  Players<S>::update_belief(w2, 3, rules, rolled);
  rules.held_ball_belief = true;
  Players<S>::update_belief(w2, 3, rules, still);
  CHECK(rolled.ball.pos.y.to_double() == Approx(off.ball.pos.y.to_double() + 0.5).margin(0.05));  // rolled on
  CHECK(still.ball.pos.y == on.ball.pos.y);  // believed where it was
  // Keepers keep the rolling belief; nor does a taker still a ball nobody else can reach.
  Players<S>::update_belief(w, 1, rules, keeper);
  CHECK(keeper.ball.vel.y.to_double() == Approx(0.5).margin(0.05));
  World<S> free_ball = w;
  free_ball.players[0].pos = {S::from_int(-5), S{}};
  BallBelief<S> free_belief{};
  Players<S>::update_belief(free_ball, 3, rules, free_belief);
  CHECK(free_belief.ball.vel.y.to_double() == Approx(0.5).margin(0.05));
  // Wider than the framework's test (the nearest opponent only): the other taker at the ball counts too.
  World<S> taker_ball = free_ball;
  taker_ball.players[4].pos = {S::from_double(1.2), S::from_double(0.3)};
  BallBelief<S> taker_belief{};
  Players<S>::update_belief(taker_ball, 3, rules, taker_belief);
  CHECK(taker_belief.ball.vel.y == S{});
}
