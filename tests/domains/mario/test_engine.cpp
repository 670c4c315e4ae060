// SPDX-License-Identifier: MIT
// Tests for domains/include/chatrl/domains/mario/engine.hpp: the research notes' section 7 invariants,
// measured on MarioAI 0.1.9 (tolerance +-1 px, +-1 tick, from the notes), for the Q16.16 engine and for the
// Real<float> engine that repeats Java's float operations; and the fixed build against the float build.
#include "chatrl/domains/mario/engine.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

#include "chatrl/domains/mario/features.hpp"
#include "chatrl/host/real.hpp"

namespace mario = chatrl::domains::mario;
using mario::Px;
using chatrl::RealF;

namespace {

const mario::Level& flat() {
  static const mario::Level lv = [] {
    mario::Level l;
    mario::flat_level(l, 12);
    return l;
  }();
  return lv;
}

template <class S>
std::unique_ptr<mario::Engine<S>> start(const mario::Level& lv, mario::Mode mode = mario::Mode::fire) {
  auto e = std::make_unique<mario::Engine<S>>();
  e->reset(lv, mode);
  return e;
}

/// Ticks until Mario stands (no keys); returns the engine ticks run.
template <class S>
void settle(mario::Engine<S>& e) {
  e.set_keys(0);
  for (int i = 0; i < 20; ++i) e.tick();
}

}  // namespace

TEMPLATE_TEST_CASE("mario engine: the spawn fall lands at tick 13 with y = 191", "[mario]", Px, RealF) {
  auto e = start<TestType>(flat());
  int landed = 0;
  for (int t = 1; t <= 20 && landed == 0; ++t) {
    e->tick();
    if (e->mario().on_ground) landed = t;
  }
  // MarioAI: tick 0 is the first tick and lands at 13; our ticks count from 1, so tick 14 here.
  CHECK(landed == 14);
  CHECK(e->mario().y.to_double() == Approx(191.0).margin(1e-9));
  e->tick();
  CHECK(e->mario().may_jump);
}

TEMPLATE_TEST_CASE("mario engine: walking tends to 5.4545 px/tick, running to 10.909", "[mario]", Px, RealF) {
  for (const bool run : {false, true}) {
    auto e = start<TestType>(flat());
    settle(*e);
    e->set_keys(run ? (mario::key::RIGHT | mario::key::SPEED) : mario::key::RIGHT);
    double last = e->mario().x.to_double(), step = 0;
    for (int t = 1; t <= 120; ++t) {
      e->tick();
      const double x = e->mario().x.to_double();
      step = x - last;
      last = x;
      if (t == 1) CHECK(step == Approx(run ? 1.2 : 0.6).margin(1e-4));
      if (!run && t == 37) CHECK(step == Approx(5.38).margin(0.01));
    }
    CHECK(step == Approx(run ? 1.2 / 0.11 : 0.6 / 0.11).margin(0.01));
    CHECK(e->mario().xa.to_double() == Approx(run ? 9.709 : 4.8545).margin(0.01));
  }
}

TEMPLATE_TEST_CASE("mario engine: a held jump rises 66.5 px in 15 airborne ticks, a tap 26.1 px in 8", "[mario]",
                   Px, RealF) {
  for (const int hold : {100, 1}) {
    auto e = start<TestType>(flat());
    settle(*e);
    const double floor_y = e->mario().y.to_double();
    double apex = 0;
    int airborne = 0;
    for (int t = 0; t < 40; ++t) {
      e->set_keys(t < hold ? mario::key::JUMP : 0);
      e->tick();
      if (!e->mario().on_ground) ++airborne;
      apex = std::max(apex, floor_y - e->mario().y.to_double());
    }
    if (hold > 1) {
      CHECK(apex == Approx(66.5).margin(1.0));
      CHECK(airborne == 15);
    } else {
      CHECK(apex == Approx(26.1).margin(1.0));
      CHECK(airborne == 8);
    }
  }
}

TEMPLATE_TEST_CASE("mario engine: holding JUMP jumps once, one release re-arms the jump", "[mario]", Px, RealF) {
  auto e = start<TestType>(flat());
  settle(*e);
  int takeoffs = 0;
  bool was_ground = true;
  e->set_keys(mario::key::JUMP);
  for (int t = 0; t < 100; ++t) {
    e->tick();
    if (was_ground && !e->mario().on_ground) ++takeoffs;
    was_ground = e->mario().on_ground;
  }
  CHECK(takeoffs == 1);
  e->set_keys(0);
  e->tick();  // one grounded tick without JUMP
  CHECK(e->mario().may_jump);
  e->set_keys(mario::key::JUMP);
  e->tick();
  CHECK_FALSE(e->mario().on_ground);
}

TEMPLATE_TEST_CASE("mario engine: flat level, no-op times out at -512, RIGHT+SPEED wins at 382 +- 2", "[mario]",
                   Px, RealF) {
  {
    mario::Env<TestType> env;
    env.reset(flat());
    while (!env.done()) env.step(0);
    CHECK(env.engine().status() == mario::Status::dead);
    CHECK(env.engine().ticks() == 3000);
    CHECK(env.score() == -512);
    CHECK(env.engine().weighted_fitness() == 32 + 2 * 32);  // distance 32 + mode 2 x 32; W = 96 in MarioAI
  }
  {
    mario::Env<TestType> env;
    env.reset(flat());
    while (!env.done()) env.step(8);  // RIGHT+SPEED
    CHECK(env.engine().status() == mario::Status::win);
    CAPTURE(env.engine().ticks());
    CHECK(env.engine().ticks() >= 382 - 2 + 1);
    CHECK(env.engine().ticks() <= 382 + 2 + 1);
    CHECK(env.score() == 1024);
    CHECK(env.engine().distance_px() == 4096);
    CHECK(env.engine().weighted_fitness() == Approx(6576).margin(16));
  }
  {
    mario::Env<TestType> env;
    env.reset(flat());
    while (!env.done()) env.step(2);  // RIGHT
    CAPTURE(env.engine().ticks());
    CHECK(env.engine().status() == mario::Status::win);
    CHECK(env.engine().ticks() >= 753 - 3 + 1);
    CHECK(env.engine().ticks() <= 753 + 3 + 1);
    CHECK(env.engine().weighted_fitness() == Approx(6376).margin(16));
  }
}

TEST_CASE("mario engine: Q16.16 follows the float engine on generated levels (forward jumper)", "[mario]") {
  // Measured: 50/50 levels end with the same score and tick, max |dx| + |dy| = 0.0105 px over 42,789 ticks.
  auto lv = std::make_unique<mario::Level>();
  auto a = std::make_unique<mario::Env<Px>>();
  auto b = std::make_unique<mario::Env<RealF>>();
  for (int s = 0; s < 20; ++s) {
    CAPTURE(s);
    mario::generate_level(*lv, {static_cast<std::uint64_t>(s), 0, 256, true});
    a->reset(*lv);
    b->reset(*lv);
    double dev = 0;
    while (!a->done() && !b->done()) {
      const std::size_t act = a->features()[mario::feature::CAN_JUMP] != 0 ? 6 : 2;
      a->step(act);
      b->step(act);
      dev = std::max(dev, std::abs(a->engine().mario().x.to_double() - b->engine().mario().x.to_double()) +
                              std::abs(a->engine().mario().y.to_double() - b->engine().mario().y.to_double()));
    }
    CHECK(dev < 0.05);  // Q16.16 resolution 1.5e-5 px, rounding once per operation over <= 3000 ticks
    CHECK(a->score() == b->score());
    CHECK(a->engine().ticks() == b->engine().ticks());
  }
}
