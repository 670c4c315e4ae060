// SPDX-License-Identifier: MIT
// features.hpp: the 27-feature Mario state (Suay et al. 2016 as reconstructed in the research notes 1.2: the
// Stanford CS229 MarioState with two observation levels, half-sizes {1, 3}) read from the engine after each
// tick, and state_id(), its mixed-radix index < 3 * 9 * 2^25 = 905,969,664. Features, in order: mode,
// direction, stuck, onGround, canJump, collided, enemy near (8 directions), enemy mid (8), killedByStomp,
// killedByFire, obstacles ahead at rows +1, 0, -1. Scene cells come from the 19 x 19 zoom-1 merged view
// around Mario's cell (sprites overwrite tiles, later sprites in list order last). Cost: one pass over the
// sprites and 7 x 7 cells per tick; RAM: 40 B of tracker state.
#pragma once

#include "chatrl/domains/mario/engine.hpp"
#include "chatrl/domains/mario/level.hpp"
#include "chatrl/domains/mario/spec.hpp"

#include <array>
#include <cstdint>

namespace chatrl::domains::mario {

inline constexpr std::size_t NUM_FEATURES = 27;
using Features = std::array<std::uint8_t, NUM_FEATURES>;

namespace feature {
inline constexpr std::size_t MODE = 0, DIRECTION = 1, STUCK = 2, ON_GROUND = 3, CAN_JUMP = 4, COLLIDED = 5;
inline constexpr std::size_t ENEMY_NEAR = 6, ENEMY_MID = 14, KILLED_BY_STOMP = 22, KILLED_BY_FIRE = 23;
inline constexpr std::size_t OBSTACLE = 24;  // 24: ahead-below (ground ahead), 25: ahead at feet, 26: ahead at head
}  // namespace feature

/// Cardinality of each feature: 3 modes, 9 directions, then 25 flags.
inline constexpr std::array<std::uint8_t, NUM_FEATURES> FEATURE_CARD = {3, 9, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2,
                                                                      2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2};
inline constexpr std::uint32_t NUM_STATES = 905969664U;  // 3 * 9 * 2^25

/// Mixed-radix index, feature 0 most significant; each value is clamped into its cardinality.
constexpr std::uint32_t state_id(const Features& f) noexcept {
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < NUM_FEATURES; ++i) {
    const std::uint32_t v = f[i] < FEATURE_CARD[i] ? f[i] : FEATURE_CARD[i] - 1U;
    id = id * FEATURE_CARD[i] + v;
  }
  return id;
}
/// Inverse of state_id for id < NUM_STATES.
constexpr Features decode_state_id(std::uint32_t id) noexcept {
  Features f{};
  for (std::size_t i = NUM_FEATURES; i-- > 0;) {
    f[i] = static_cast<std::uint8_t>(id % FEATURE_CARD[i]);
    id /= FEATURE_CARD[i];
  }
  return f;
}

/// CS229 Direction codes of (dx, dy), screen y downward: 0 "UP" (dy > 0), 1 RIGHT, 2 "DOWN", 3 LEFT,
/// 4 (+,+), 5 (+,-), 6 (-,-), 7 (-,+), 8 none.
constexpr std::uint8_t direction_code(std::int32_t dx, std::int32_t dy) noexcept {
  if (dx == 0 && dy > 0) return 0;
  if (dx > 0 && dy > 0) return 4;
  if (dx > 0 && dy == 0) return 1;
  if (dx > 0 && dy < 0) return 5;
  if (dx == 0 && dy < 0) return 2;
  if (dx < 0 && dy < 0) return 6;
  if (dx < 0 && dy == 0) return 3;
  if (dx < 0 && dy > 0) return 7;
  return 8;
}

inline constexpr std::int32_t NUM_STUCK_FRAMES = 25;  // CS229 LearningParams
inline constexpr std::int32_t MIN_MOVE_DISTANCE = 2;
inline constexpr std::int8_t OBS_LADDER = 61;

/// Tracks the "previous" values the features difference against; reset at the start of each episode.
template <class S>
class FeatureTracker {
 public:
  void reset() noexcept { first_ = true; }

  /// Features after the engine's latest tick.
  Features update(const Engine<S>& e) noexcept {
    const MarioBody<S>& m = e.mario();
    const Counters& c = e.counters();
    if (first_) {
      prev_x_ = m.x;
      prev_y_ = m.y;
      last_distance_ = e.distance_px();
      stuck_count_ = 0;
      stuck_ = 0;
      last_collisions_ = c.collisions;
      last_kills_stomp_ = c.kills_stomp;
      last_kills_fire_ = c.kills_fire;
      last_total_enemies_ = 0;
      first_ = false;
    }
    Features f{};
    f[feature::MODE] = static_cast<std::uint8_t>(m.mode());
    f[feature::DIRECTION] = direction_code(move_sign(m.x - prev_x_), move_sign(m.y - prev_y_));
    prev_x_ = m.x;
    prev_y_ = m.y;
    std::int32_t dd = e.distance_px() - last_distance_;
    if (dd <= MIN_MOVE_DISTANCE && dd >= -MIN_MOVE_DISTANCE) dd = 0;
    last_distance_ = e.distance_px();
    if (dd == 0) {
      ++stuck_count_;
    } else {
      stuck_count_ = 0;
      stuck_ = 0;
    }
    if (stuck_count_ >= NUM_STUCK_FRAMES) stuck_ = 1;
    f[feature::STUCK] = stuck_;
    f[feature::COLLIDED] = c.collisions > last_collisions_ ? 1 : 0;
    last_collisions_ = c.collisions;
    f[feature::CAN_JUMP] = (!m.on_ground || m.may_jump) ? 1 : 0;
    f[feature::ON_GROUND] = m.on_ground ? 1 : 0;

    // The merged scene around Mario's cell: cols 6..12, rows 9 - 3 - h + 1 .. 12 (h = 1 small, 2 large), tiles
    // overwritten by the sprites in pool order. Tiles never read as an enemy (TILE_OBS has no 80 or 93) and no
    // sprite reads as an obstacle, so only the sprite layer is built: the enemy features come from the cells a
    // sprite wrote last, the three obstacle cells from the tiles where no sprite is.
    const std::int32_t mx = trunc_int(m.x) / TILE_PX, my = trunc_int(m.y) / TILE_PX;
    const std::int32_t h = m.mode() == Mode::small ? 1 : 2;
    const std::int32_t y_first = 9 - 3 - h + 1;
    const std::int32_t rows = 12 - y_first + 1;
    std::array<std::int8_t, 7 * 8> sprite_layer{};  // [col 6..12][row y_first..12], 0 = no sprite
    std::array<std::uint8_t, MAX_SPRITES> written{};  // each written cell once
    std::size_t num_written = 0;
    for (std::size_t i = 0; i < e.num_sprites(); ++i) {
      const Body<S>& b = e.sprite(i);
      const std::int8_t v = sprite_scene_value(b.kind);
      if (v == 0 || b.map_x < 0 || b.map_y < 0) continue;
      const std::int32_t sx = b.map_x - mx + 3, sy = b.map_y - my + 9 - y_first;
      if (sx < 0 || sx >= 7 || sy < 0 || sy >= rows) continue;
      const auto cell = static_cast<std::size_t>(sx * 8 + sy);
      if (sprite_layer[cell] == 0 && num_written < written.size()) written[num_written++] = static_cast<std::uint8_t>(cell);
      sprite_layer[cell] = v;
    }
    std::int32_t total = 0;
    for (std::size_t k = 0; k < num_written; ++k) {
      const std::size_t cell = written[k];
      const std::int8_t v = sprite_layer[cell];
      if (v != OBS_ENEMY && v != OBS_SPIKY) continue;
      const std::int32_t x = static_cast<std::int32_t>(cell / 8) + 6, y = static_cast<std::int32_t>(cell % 8) + y_first;
      const std::int32_t dx = x - 9, dy = y - 9;
      const std::int32_t dist_y = y >= 9 ? y - 9 : 9 - h - y + 1;
      const std::int32_t adx = dx < 0 ? -dx : dx;
      std::int32_t level = -1;
      if (adx <= 1 && dist_y <= 1) level = 0;
      else if (adx <= 3 && dist_y <= 3) level = 1;
      const std::uint8_t d = direction_code(dx, dy);
      if (level < 0 || d == 8) continue;
      f[(level == 0 ? feature::ENEMY_NEAR : feature::ENEMY_MID) + d] = 1;
      ++total;
    }
    f[feature::KILLED_BY_STOMP] = c.kills_stomp > last_kills_stomp_ ? 1 : 0;
    f[feature::KILLED_BY_FIRE] = (total < last_total_enemies_ && c.kills_fire > last_kills_fire_) ? 1 : 0;
    last_total_enemies_ = total;
    last_kills_fire_ = c.kills_fire;
    last_kills_stomp_ = c.kills_stomp;
    for (std::int32_t r = 0; r < 3; ++r) {  // column 10 (one tile ahead), rows 10, 9, 8
      const std::int8_t sv = sprite_layer[static_cast<std::size_t>(4 * 8 + (10 - r) - y_first)];
      const std::int8_t v = sv != 0 ? sv : tile_value(e.level(), mx + 1, my + 1 - r);
      f[feature::OBSTACLE + static_cast<std::size_t>(r)] =
          (v == OBS_BRICK || v == OBS_SOLID || v == OBS_PIPE || v == OBS_LADDER) ? 1 : 0;
    }
    return f;
  }

 private:
  static std::int32_t move_sign(S d) noexcept {
    static constexpr S threshold = konst<S>(8, 10);  // CS229 DIRECTION_THRESHOLD 0.8 px
    if (d < threshold && d > -threshold) return 0;
    return d > S{} ? 1 : -1;
  }
  static std::int8_t tile_value(const Level& lv, std::int32_t x, std::int32_t y) noexcept {
    if (x < 0 || x >= lv.x_exit || y < 0 || y >= HEIGHT_TILES) return 0;
    const std::uint8_t t = lv.tiles[static_cast<std::size_t>(Level::cell(x, y))];
    return TILE_OBS[t < NUM_TILES ? t : 0];
  }

  S prev_x_{}, prev_y_{};
  std::int32_t last_distance_ = 0, stuck_count_ = 0, last_collisions_ = 0, last_kills_stomp_ = 0;
  std::int32_t last_kills_fire_ = 0, last_total_enemies_ = 0;
  std::uint8_t stuck_ = 0;
  bool first_ = true;
};

/// The reinforcement-learning view of one episode: reset() runs the first engine tick with no keys and
/// observes; step(a) holds action a's keys for one tick, observes, and returns r = change of the
/// intermediate reward (so an episode's score, the sum of r, is the final bonus + 1).
template <class S>
class Env {
 public:
  void reset(const Level& level, Mode start_mode = Mode::fire) noexcept {
    engine_.reset(level, start_mode);
    tracker_.reset();
    engine_.set_keys(0);
    engine_.tick();
    last_bonus_ = reward::START;
    score_ = 0;
    observe();
  }
  /// One tick under action a (0..11); returns the reward of that tick.
  std::int32_t step(std::size_t action) noexcept {
    engine_.set_keys(action_keys(action));
    engine_.tick();
    observe();
    const std::int32_t r = engine_.counters().bonus - last_bonus_;
    last_bonus_ = engine_.counters().bonus;
    score_ += r;
    return r;
  }
  bool done() const noexcept { return engine_.done(); }
  const Features& features() const noexcept { return f_; }
  std::uint32_t state() const noexcept { return state_id(f_); }
  /// Sum of rewards so far (includes what the first tick earned).
  std::int32_t score() const noexcept { return score_; }
  const Engine<S>& engine() const noexcept { return engine_; }

 private:
  void observe() noexcept {
    f_ = tracker_.update(engine_);
    const std::int32_t r = engine_.counters().bonus - last_bonus_;
    if (r != 0 && engine_.ticks() == 1) {  // the first tick's events count toward the score
      score_ += r;
      last_bonus_ = engine_.counters().bonus;
    }
  }
  Engine<S> engine_{};
  FeatureTracker<S> tracker_{};
  Features f_{};
  std::int32_t last_bonus_ = reward::START, score_ = 0;
};

}  // namespace chatrl::domains::mario
