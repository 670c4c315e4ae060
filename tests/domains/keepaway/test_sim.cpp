// SPDX-License-Identifier: MIT
// test_sim.cpp: keepaway/sim.hpp against the closed-form soccer-server kinematics of the research notes
// (section 2 and 8.2, noise off), the KeepawayRef referee rules and the reset boxes, in Q16.16 and double.
#include "chatrl/domains/keepaway/sim.hpp"
#include "chatrl/host/real.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace chatrl;
using namespace chatrl::domains::keepaway;

namespace {

/// A quiet field: noise off, players parked on the far side, ball at rest at the origin.
template <class S>
Sim<S> quiet_sim() {
  Sim<S> sim(Era::v19, 7);
  sim.rules_mut().noise = false;
  World<S>& w = sim.world_mut();
  for (std::size_t i = 0; i < NUM_PLAYERS; ++i) {
    w.players[i].pos = {S::from_int(-8), S::from_int(8) - S::from_int(2) * static_cast<std::int32_t>(i)};
    w.players[i].vel = {};
    w.players[i].angle = S{};
  }
  w.ball.pos = {};
  w.ball.vel = {};
  return sim;
}

template <class S>
double d(S x) {
  return x.to_double();
}

}  // namespace

TEMPLATE_TEST_CASE("sim: a ball at 2.7 m/cycle travels 2.7 (1 - 0.94^t) / 0.06", "[keepaway][sim]", Q16_16, RealD) {
  using S = TestType;
  Sim<S> sim = quiet_sim<S>();
  sim.world_mut().ball.pos = {S::from_int(-9), S::from_int(-3)};
  sim.world_mut().ball.vel = {S::from_double(2.7), S{}};
  Commands<S> none{};
  double expect = 0, v = 2.7;
  for (int t = 1; t <= 5; ++t) {
    REQUIRE(sim.step(none) == EndCause::none);
    expect += v;
    v *= 0.94;
    CAPTURE(t);
    // tolerance: Q16.16 rounds the velocity once per cycle (1.5e-5) and the decay constant (8e-6 relative)
    CHECK(d(sim.world().ball.pos.x) + 9.0 == Approx(expect).margin(1e-3));
  }
  CHECK(expect == Approx(2.7 * (1 - std::pow(0.94, 5)) / 0.06).margin(1e-9));
  // the limit of the series: 45 m, and 20.8 m after 10 cycles (notes 8.2)
  CHECK(2.7 / 0.06 == Approx(45.0));
  CHECK(2.7 * (1 - std::pow(0.94, 10)) / 0.06 == Approx(20.76).margin(0.01));
}

TEMPLATE_TEST_CASE("sim: full dashes from rest cover 0.6, 1.44, 2.376, 3.350 m", "[keepaway][sim]", Q16_16, RealD) {
  using S = TestType;
  Sim<S> sim = quiet_sim<S>();
  Commands<S> cmds{};
  cmds[0] = Command<S>::dash(S::from_int(100));
  const double x0 = d(sim.world().players[0].pos.x);
  const double expect[] = {0.6, 1.44, 2.376, 3.3504, 4.34016};
  for (int t = 0; t < 5; ++t) {
    sim.step(cmds);
    CAPTURE(t);
    CHECK(d(sim.world().players[0].pos.x) - x0 == Approx(expect[t]).margin(1e-3));
    // speed during the cycle = |v| / decay; stays below the 1.0 m/cycle steady state
    CHECK(d(sim.world().players[0].vel.x) / 0.4 < 1.0);
  }
}

TEMPLATE_TEST_CASE("sim: a kick at 0.875 m dead ahead has power rate 0.825 x 0.027", "[keepaway][sim]", Q16_16, RealD) {
  using S = TestType;
  Sim<S> sim = quiet_sim<S>();
  World<S>& w = sim.world_mut();
  w.players[0].pos = {S::from_int(-5), S{}};
  w.ball.pos = {S::from_int(-5) + S::from_double(0.875), S{}};
  CHECK(d(kick_effectiveness(w.players[0].pos, w.players[0].angle, w.ball.pos)) == Approx(0.825).margin(1e-4));
  Commands<S> cmds{};
  cmds[0] = Command<S>::kick(S::from_int(100), S{});
  sim.step(cmds);
  // the ball moves by the kick's acceleration in the cycle of the kick (notes 7)
  CHECK(d(sim.world().ball.pos.x) - (-5 + 0.875) == Approx(100 * 0.027 * 0.825).margin(1e-3));
  CHECK(d(sim.world().ball.vel.x) == Approx(100 * 0.027 * 0.825 * 0.94).margin(1e-3));
}

TEMPLATE_TEST_CASE("sim: a kick out of reach is ignored", "[keepaway][sim]", Q16_16, RealD) {
  using S = TestType;
  Sim<S> sim = quiet_sim<S>();
  sim.world_mut().players[0].pos = {S::from_double(-1.2), S{}};
  Commands<S> cmds{};
  cmds[0] = Command<S>::kick(S::from_int(100), S{});
  sim.step(cmds);
  CHECK(d(sim.world().ball.pos.x) == 0.0);
}

TEMPLATE_TEST_CASE("sim: turning 180 at speed 0.4 turns 60 degrees", "[keepaway][sim]", Q16_16, RealD) {
  using S = TestType;
  Sim<S> sim = quiet_sim<S>();
  sim.world_mut().players[0].vel = {S::from_double(0.4), S{}};
  Commands<S> cmds{};
  cmds[0] = Command<S>::turn(Phys<S>::PI);
  sim.step(cmds);
  CHECK(d(sim.world().players[0].angle) * 180 / 3.141592653589793 == Approx(60.0).margin(0.01));
  // the position still integrates the velocity (no acceleration)
  CHECK(d(sim.world().players[0].pos.x) == Approx(-8 + 0.4).margin(1e-4));
}

TEMPLATE_TEST_CASE("sim: a ball rolling into a player is stopped and bounced by -0.1", "[keepaway][sim]", Q16_16, RealD) {
  using S = TestType;
  Sim<S> sim = quiet_sim<S>();
  World<S>& w = sim.world_mut();
  w.players[0].pos = {S::from_int(2), S{}};
  w.ball.pos = {S::from_double(0.5), S{}};
  w.ball.vel = {S::from_double(1.5), S{}};
  sim.step(Commands<S>{});
  const double gap = d(dist(sim.world().ball.pos, sim.world().players[0].pos));
  CHECK(gap >= 0.385 - 1e-4);
  CHECK(d(sim.world().ball.vel.x) < 0.0);
  CHECK(d(sim.world().ball.vel.x) == Approx(-0.1 * 1.5 * 0.94).margin(1e-3));
}

TEMPLATE_TEST_CASE("sim: ball centre at x = 10.0 exactly is out", "[keepaway][referee]", Q16_16, RealD) {
  using S = TestType;
  Sim<S> sim = quiet_sim<S>();
  sim.world_mut().ball.pos = {S::from_int(10), S{}};
  REQUIRE(sim.step(Commands<S>{}) == EndCause::out);
  CHECK(sim.last_episode().cause == EndCause::out);
  CHECK(sim.last_episode().duration() == 1);
  Sim<S> inside = quiet_sim<S>();
  inside.world_mut().ball.pos = {S::from_double(9.99), S::from_double(-9.99)};
  CHECK(inside.step(Commands<S>{}) == EndCause::none);
}

TEMPLATE_TEST_CASE("sim: takeover after 4 counted cycles, declared on the next", "[keepaway][referee]", Q16_16, RealD) {
  using S = TestType;
  Sim<S> sim = quiet_sim<S>();
  World<S>& w = sim.world_mut();
  w.players[3].pos = {S::from_double(1.0), S{}};  // taker within 1.085 of the ball
  for (int t = 1; t <= 4; ++t) {
    REQUIRE(sim.step(Commands<S>{}) == EndCause::none);
    CHECK(sim.world().take_time == t);
  }
  CHECK(sim.step(Commands<S>{}) == EndCause::taken);
  CHECK(sim.last_episode().duration() == 5);
  CHECK(sim.world().take_time == 0);
}

TEMPLATE_TEST_CASE("sim: possession count rules", "[keepaway][referee]", Q16_16, RealD) {
  using S = TestType;
  Sim<S> sim = quiet_sim<S>();
  World<S>& w = sim.world_mut();
  w.players[3].pos = {S::from_double(1.0), S{}};
  w.players[0].pos = {S::from_double(-1.0), S{}};
  sim.step(Commands<S>{});
  CHECK(sim.world().take_time == 1);  // taker and keeper both near: the taker counts
  sim.world_mut().players[3].pos = {S::from_int(5), S::from_int(-5)};
  sim.step(Commands<S>{});
  CHECK(sim.world().take_time == 0);  // keeper only: reset
  sim.world_mut().players[3].pos = {S::from_double(1.0), S{}};
  sim.world_mut().players[0].pos = {S::from_int(-5), S::from_int(-5)};
  sim.step(Commands<S>{});
  sim.step(Commands<S>{});
  CHECK(sim.world().take_time == 2);
  sim.world_mut().players[3].pos = {S::from_int(5), S::from_int(-5)};
  sim.step(Commands<S>{});
  CHECK(sim.world().take_time == 2);  // nobody near: kept, not reset
}

TEST_CASE("sim: the 2003 rules need 5 counted cycles", "[keepaway][referee]") {
  using S = Q16_16;
  Sim<S> sim(Era::y2003, 3);
  sim.rules_mut().noise = false;
  World<S>& w = sim.world_mut();
  for (std::size_t i = 0; i < NUM_PLAYERS; ++i) w.players[i].pos = {S::from_int(-8), S::from_int(8) - S::from_int(2) * static_cast<std::int32_t>(i)};
  w.ball.pos = {};
  w.ball.vel = {};
  w.players[3].pos = {S::from_double(0.9), S{}};
  for (int t = 1; t <= 5; ++t) REQUIRE(sim.step(Commands<S>{}) == EndCause::none);
  CHECK(sim.step(Commands<S>{}) == EndCause::taken);
}

TEMPLATE_TEST_CASE("sim: reset puts keepers in three distinct corner boxes, takers in the fourth", "[keepaway][reset]",
                   Q16_16, RealD) {
  using S = TestType;
  Sim<S> sim(Era::v19, 11);
  std::array<int, 3> first_corner_use{};
  for (int r = 0; r < 300; ++r) {
    sim.reset_field();
    const World<S>& w = sim.world();
    CHECK(d(w.ball.pos.x) == -6.0);
    CHECK(d(w.ball.pos.y) == -6.0);
    CHECK(d(norm(w.ball.vel)) == 0.0);
    std::array<bool, 3> used{};
    for (std::size_t i = 0; i < NUM_KEEPERS; ++i) {
      const double x = d(w.players[i].pos.x), y = d(w.players[i].pos.y);
      int corner = -1;
      if (x >= -10 && x <= -7 && y >= -10 && y <= -7) corner = 0;
      if (x >= 7 && x <= 10 && y >= -10 && y <= -7) corner = 1;
      if (x >= 7 && x <= 10 && y >= 7 && y <= 10) corner = 2;
      CAPTURE(r, i, x, y);
      REQUIRE(corner >= 0);
      CHECK_FALSE(used[static_cast<std::size_t>(corner)]);
      used[static_cast<std::size_t>(corner)] = true;
      if (i == 0) ++first_corner_use[static_cast<std::size_t>(corner)];
      CHECK(d(norm(w.players[i].vel)) == 0.0);
    }
    for (std::size_t i = NUM_KEEPERS; i < NUM_PLAYERS; ++i) {
      const double x = d(w.players[i].pos.x), y = d(w.players[i].pos.y);
      CAPTURE(r, i, x, y);
      CHECK((x >= -10 && x <= -7 && y >= 7 && y <= 10));
    }
    CHECK(w.take_time == 0);
  }
  // the rotation k0 is uniform over 3: each corner gets keeper 0 about 100 of 300 times (binomial sd 8.2)
  for (int c : first_corner_use) CHECK(std::abs(c - 100) < 41);
}
