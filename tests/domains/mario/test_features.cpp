// SPDX-License-Identifier: MIT
// Tests for domains/include/chatrl/domains/mario/features.hpp: the research notes' section 7 observation
// facts (obstacle bits at a gap, a pipe and on flat ground; enemy windows; stomp and hurt flags) and the
// state-id round trip.
#include "chatrl/domains/mario/features.hpp"

#include <catch2/catch.hpp>

#include <memory>

#include "chatrl/rng.hpp"

namespace mario = chatrl::domains::mario;
using mario::Px;

namespace {

std::unique_ptr<mario::Level> flat_with(void (*edit)(mario::Level&)) {
  auto lv = std::make_unique<mario::Level>();
  mario::flat_level(*lv, 12);
  edit(*lv);
  return lv;
}

/// Mario placed standing at x px on the floor of row 12; returns the features after `ticks` no-op ticks.
mario::Features stand_at(const mario::Level& lv, int x, int ticks = 1) {
  auto e = std::make_unique<mario::Engine<Px>>();
  e->reset(lv);
  e->place_mario(Px::from_int(x), Px::from_int(191));
  mario::FeatureTracker<Px> tr;
  mario::Features f{};
  for (int t = 0; t < ticks; ++t) {
    e->tick();
    f = tr.update(*e);
  }
  return f;
}

}  // namespace

TEST_CASE("mario features: flat ground ahead gives obstacle bits (1, 0, 0)", "[mario]") {
  auto lv = flat_with([](mario::Level&) {});
  const auto f = stand_at(*lv, 40, 3);
  CHECK(f[24] == 1);
  CHECK(f[25] == 0);
  CHECK(f[26] == 0);
  CHECK(f[mario::feature::ON_GROUND] == 1);
  CHECK(f[mario::feature::MODE] == 2);
}

TEST_CASE("mario features: at a gap edge the obstacle bits are (0, 0, 0)", "[mario]") {
  auto lv = flat_with([](mario::Level& l) {
    for (int x = 4; x < 7; ++x)
      for (int y = 12; y < 15; ++y) l.set(x, y, mario::EMPTY);
  });
  const auto f = stand_at(*lv, 56, 3);  // column 3, the gap starts at column 4
  CHECK(f[24] == 0);
  CHECK(f[25] == 0);
  CHECK(f[26] == 0);
}

TEST_CASE("mario features: facing a 2-high pipe the obstacle bits are (1, 1, 1)", "[mario]") {
  auto lv = flat_with([](mario::Level& l) {
    for (int x = 4; x < 6; ++x)
      for (int y = 10; y < 12; ++y) l.set(x, y, mario::PIPE);
  });
  const auto f = stand_at(*lv, 56, 3);
  CHECK(f[24] == 1);
  CHECK(f[25] == 1);
  CHECK(f[26] == 1);
}

TEST_CASE("mario features: an enemy 1 tile right is near-RIGHT, 2 tiles right mid-RIGHT", "[mario]") {
  auto near = flat_with([](mario::Level& l) { l.set_template(4, 11, mario::Kind::goomba); });
  auto f = stand_at(*near, 56);  // Mario in column 3
  CHECK(f[6 + 1] == 1);
  for (std::size_t i = 6; i < 22; ++i)
    if (i != 7) CHECK(f[i] == 0);
  auto mid = flat_with([](mario::Level& l) { l.set_template(5, 11, mario::Kind::goomba); });
  f = stand_at(*mid, 56);
  CHECK(f[14 + 1] == 1);
  for (std::size_t i = 6; i < 22; ++i)
    if (i != 15) CHECK(f[i] == 0);
}

TEST_CASE("mario features: a stomp kills, scores +10, sets killedByStomp for one tick", "[mario]") {
  auto lv = flat_with([](mario::Level& l) { l.set_template(3, 11, mario::Kind::goomba); });
  auto e = std::make_unique<mario::Engine<Px>>();
  e->reset(*lv);
  e->place_mario(Px::from_int(56), Px::from_int(150));  // above the goomba, falling
  mario::FeatureTracker<Px> tr;
  int stomp_tick = -1, flag_ticks = 0;
  for (int t = 1; t <= 30; ++t) {
    e->tick();
    const auto f = tr.update(*e);
    if (stomp_tick < 0 && e->counters().kills_stomp == 1) {
      stomp_tick = t;
      CHECK(e->mario().ya.to_double() == Approx(-15.2).margin(1e-3));
    }
    flag_ticks += f[mario::feature::KILLED_BY_STOMP];
  }
  CHECK(stomp_tick > 0);
  CHECK(flag_ticks == 1);
  CHECK(e->counters().bonus == -1 + 10);
  CHECK(e->counters().collisions == 0);
}

TEST_CASE("mario features: a side hit demotes fire to large, -42, collided for one tick, then immunity",
          "[mario]") {
  auto lv = flat_with([](mario::Level& l) { l.set_template(6, 11, mario::Kind::goomba); });
  auto e = std::make_unique<mario::Engine<Px>>();
  e->reset(*lv);
  e->place_mario(Px::from_int(40), Px::from_int(191));
  mario::FeatureTracker<Px> tr;
  int hurt_tick = -1, collided_ticks = 0;
  for (int t = 1; t <= 80; ++t) {
    e->tick();
    const auto f = tr.update(*e);
    collided_ticks += f[mario::feature::COLLIDED];
    if (hurt_tick < 0 && e->counters().collisions == 1) {
      hurt_tick = t;
      CHECK(e->mario().mode() == mario::Mode::large);
      CHECK(e->counters().bonus == -1 - 42);
      CHECK(e->mario().invulnerable == 32);
    }
  }
  CHECK(hurt_tick > 0);
  CHECK(collided_ticks >= 1);
  // The goomba walks through Mario during the 32 immune ticks; a later contact may hurt again.
  CHECK(e->counters().collisions <= 2);
}

TEST_CASE("mario features: small Mario hurt dies with -554, a gap death is -512", "[mario]") {
  auto lv = flat_with([](mario::Level& l) { l.set_template(6, 11, mario::Kind::goomba); });
  mario::Env<Px> env;
  env.reset(*lv, mario::Mode::small);
  while (!env.done()) env.step(0);
  CHECK(env.engine().status() == mario::Status::dead);
  CHECK(env.score() == -554);
  auto gap = flat_with([](mario::Level& l) {
    for (int x = 0; x < 5; ++x)
      for (int y = 12; y < 15; ++y) l.set(x, y, mario::EMPTY);
  });
  env.reset(*gap);
  while (!env.done()) env.step(0);
  CHECK(env.engine().status() == mario::Status::dead);
  CHECK(env.score() == -512);
  CHECK(env.engine().ticks() < 100);
}

TEST_CASE("mario features: state_id round-trips and spans 3 x 9 x 2^25 states", "[mario]") {
  chatrl::Pcg32 rng(5, 9);
  for (int i = 0; i < 10000; ++i) {
    mario::Features f{};
    for (std::size_t k = 0; k < mario::NUM_FEATURES; ++k)
      f[k] = static_cast<std::uint8_t>(rng.below(mario::FEATURE_CARD[k]));
    const auto id = mario::state_id(f);
    CHECK(id < mario::NUM_STATES);
    CHECK(mario::decode_state_id(id) == f);
  }
  mario::Features top{};
  for (std::size_t k = 0; k < mario::NUM_FEATURES; ++k) top[k] = static_cast<std::uint8_t>(mario::FEATURE_CARD[k] - 1);
  CHECK(mario::state_id(top) == 905969663U);
  static_assert(mario::state_id(mario::Features{}) == 0, "the all-zero state is id 0");
}

TEST_CASE("mario features: the first tick reports direction 8 and canJump = 0 only on the landing tick",
          "[mario]") {
  auto lv = flat_with([](mario::Level&) {});
  mario::Env<Px> env;
  env.reset(*lv);
  CHECK(env.features()[mario::feature::DIRECTION] == 8);
  int zero_can_jump = 0, first_zero = -1;
  for (int t = 2; t <= 20; ++t) {
    env.step(0);
    if (env.features()[mario::feature::CAN_JUMP] == 0) {
      ++zero_can_jump;
      if (first_zero < 0) first_zero = t;
    }
  }
  CHECK(zero_can_jump == 1);
  CHECK(first_zero == 14);  // MarioAI tick 13 counted from 0
}

namespace {

/// The merged scene exactly as LevelScene builds it (tiles of the 7-column window, then every sprite written
/// over them in pool order) and the enemy and obstacle features read off it: the straightforward form the
/// tracker's sprite-layer shortcut must reproduce bit for bit.
struct SceneReference {
  std::array<std::uint8_t, 16> enemy{};  // ENEMY_NEAR 0..7, ENEMY_MID 0..7
  std::array<std::uint8_t, 3> obstacle{};
  std::int32_t total = 0;
};

SceneReference reference_scene(const mario::Engine<Px>& e) {
  const auto& m = e.mario();
  const std::int32_t mx = mario::trunc_int(m.x) / mario::TILE_PX, my = mario::trunc_int(m.y) / mario::TILE_PX;
  const std::int32_t h = m.mode() == mario::Mode::small ? 1 : 2;
  const std::int32_t y_first = 9 - 3 - h + 1, rows = 12 - y_first + 1;
  std::array<std::int8_t, 56> scene{};
  const auto& lv = e.level();
  for (std::int32_t sx = 0; sx < 7; ++sx)
    for (std::int32_t sy = 0; sy < rows; ++sy) {
      const std::int32_t x = mx + sx - 3, y = my + y_first + sy - 9;
      std::int8_t v = 0;
      if (x >= 0 && x < lv.x_exit && y >= 0 && y < mario::HEIGHT_TILES) {
        const std::uint8_t t = lv.tiles[static_cast<std::size_t>(mario::Level::cell(x, y))];
        v = mario::TILE_OBS[t < mario::NUM_TILES ? t : 0];
      }
      scene[static_cast<std::size_t>(sx * 8 + sy)] = v;
    }
  for (std::size_t i = 0; i < e.num_sprites(); ++i) {
    const auto& b = e.sprite(i);
    const std::int8_t v = mario::sprite_scene_value(b.kind);
    if (v == 0 || b.map_x < 0 || b.map_y < 0) continue;
    const std::int32_t sx = b.map_x - mx + 3, sy = b.map_y - my + 9 - y_first;
    if (sx < 0 || sx >= 7 || sy < 0 || sy >= rows) continue;
    scene[static_cast<std::size_t>(sx * 8 + sy)] = v;
  }
  SceneReference r;
  for (std::int32_t sx = 0; sx < 7; ++sx)
    for (std::int32_t sy = 0; sy < rows; ++sy) {
      const std::int8_t v = scene[static_cast<std::size_t>(sx * 8 + sy)];
      if (v != mario::OBS_ENEMY && v != mario::OBS_SPIKY) continue;
      const std::int32_t x = sx + 6, y = sy + y_first, dx = x - 9, dy = y - 9;
      const std::int32_t dist_y = y >= 9 ? y - 9 : 9 - h - y + 1, adx = dx < 0 ? -dx : dx;
      const int level = (adx <= 1 && dist_y <= 1) ? 0 : (adx <= 3 && dist_y <= 3) ? 1 : -1;
      const std::uint8_t d = mario::direction_code(dx, dy);
      if (level < 0 || d == 8) continue;
      r.enemy[static_cast<std::size_t>(level * 8 + d)] = 1;
      ++r.total;
    }
  for (std::int32_t k = 0; k < 3; ++k) {
    const std::int8_t v = scene[static_cast<std::size_t>(4 * 8 + (10 - k) - y_first)];
    r.obstacle[static_cast<std::size_t>(k)] =
        (v == mario::OBS_BRICK || v == mario::OBS_SOLID || v == mario::OBS_PIPE || v == mario::OBS_LADDER) ? 1 : 0;
  }
  return r;
}

}  // namespace

TEST_CASE("mario features: the sprite-layer scene equals the full merged scene over random play", "[mario][features]") {
  auto level = std::make_unique<mario::Level>();
  auto env = std::make_unique<mario::Env<Px>>();
  chatrl::Pcg32 rng(20261213, 5);
  std::int64_t ticks = 0, enemy_ticks = 0, obstacle_ticks = 0;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    mario::generate_level(*level, {seed, static_cast<std::int32_t>(seed % 3), mario::MAX_LENGTH_TILES, true});
    env->reset(*level);
    std::size_t action = 0;
    for (int t = 0; t < 3000 && !env->done(); ++t) {
      if (t % 6 == 0) action = rng.below(static_cast<std::uint32_t>(mario::NUM_ACTIONS));
      if (t % 3 == 0) action = 6;  // RIGHT_JUMP often, so Mario meets enemies, pipes and gaps
      env->step(action);
      const mario::Features& f = env->features();
      const SceneReference r = reference_scene(env->engine());
      for (std::size_t k = 0; k < 8; ++k) {
        REQUIRE(f[mario::feature::ENEMY_NEAR + k] == r.enemy[k]);
        REQUIRE(f[mario::feature::ENEMY_MID + k] == r.enemy[8 + k]);
      }
      for (std::size_t k = 0; k < 3; ++k) REQUIRE(f[mario::feature::OBSTACLE + k] == r.obstacle[k]);
      ++ticks;
      enemy_ticks += r.total > 0;
      obstacle_ticks += r.obstacle[0] + r.obstacle[1] + r.obstacle[2] > 0;
    }
  }
  // The comparison covered real situations, not empty scenes.
  CHECK(ticks > 10000);
  CHECK(enemy_ticks > 500);
  CHECK(obstacle_ticks > 1000);
}
