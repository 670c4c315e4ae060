// SPDX-License-Identifier: MIT
// engine.hpp: the Mario engine, one LevelScene.tick() of MarioAI 0.1.9 per call (research notes 3.3-3.7):
// time, camera, far-sprite removal, camera-driven spawning and cannons, every sprite's move (enemies first,
// Mario last), contact checks (stomp, hurt, pick-up), shell and fireball checks, then pending adds/removes.
// Mario follows Mario.move(): walk/run, jumpTime and the release rule, wall slide and wall jump, fireballs,
// damping 0.89/0.85, gravity 3, collisions sub-stepped by <= 8 px against the probe points with the
// own-cell exemption, snapping, coins, head bumps. Engine<S> takes the scalar S: Px (Q16.16) on the MCU
// path, Real<float> as the reference that repeats Java's float operations one for one. No heap, no
// exceptions; RAM: a level copy (~5.5 KB) + MAX_SPRITES x ~80 B. A tick costs O(sprites^2) in the worst case.
#pragma once

#include "chatrl/domains/mario/level.hpp"
#include "chatrl/domains/mario/spec.hpp"
#include "chatrl/fixed.hpp"

#include <array>
#include <cstdint>

namespace chatrl::domains::mario {

inline constexpr std::size_t MAX_SPRITES = 48;

/// Scene value of a sprite kind at zoom 1 (LevelScene.ZLevelEnemyGeneralization): 80 stompable, 93 spiky
/// or piranha, other sprites 0 here (items and fireballs are not enemies for the features).
inline constexpr std::int8_t OBS_ENEMY = 80, OBS_SPIKY = 93;
constexpr std::int8_t kind_obs(Kind k) noexcept {
  switch (k) {
    case Kind::goomba: case Kind::goomba_winged: case Kind::red_koopa: case Kind::red_koopa_winged:
    case Kind::green_koopa: case Kind::green_koopa_winged: case Kind::wave_goomba: case Kind::shell:
    case Kind::bullet_bill:
      return OBS_ENEMY;
    case Kind::spiky: case Kind::spiky_winged: case Kind::piranha:
      return OBS_SPIKY;
    case Kind::none: case Kind::mushroom: case Kind::fire_flower: case Kind::fireball:
      return 0;
  }
  return 0;
}
/// Full zoom-1 scene value of a sprite: enemies as kind_obs; mushroom 2, fire flower 3, fireball 25
/// (Sprite.KIND_*), which overwrite the scene cell too but are not enemies.
constexpr std::int8_t sprite_scene_value(Kind k) noexcept {
  if (k == Kind::mushroom) return 2;
  if (k == Kind::fire_flower) return 3;
  if (k == Kind::fireball) return 25;
  return kind_obs(k);
}

/// A sprite other than Mario: enemies, shells, bullet bills, items, fireballs.
template <class S>
struct Body {
  S x{}, y{}, xa{}, ya{}, y_start{};
  std::int32_t map_x = 0, map_y = 0;  // cell before this tick's move (Sprite.tick's mapX/mapY)
  std::int32_t facing = 1, width = 4, height = 12;
  std::int32_t dead_time = 0;   // > 0: dying, removed when it runs out
  std::int32_t life = 0;        // items: emerging ticks; piranha: ticks at rest (jumpTime)
  std::int32_t template_index = -1;
  Kind kind = Kind::none;
  bool winged = false, on_ground = false, fly_death = false, avoid_cliffs = false, dead = false;
  bool removed = false;
};

/// Mario's state (Mario.java); height is the box height set at the last move (calcPic).
template <class S>
struct MarioBody {
  S x{}, y{}, xa{}, ya{}, x_jump_speed{}, y_jump_speed{};
  std::int32_t map_x = 0, map_y = 0, facing = 1, jump_time = 0, invulnerable = 0;
  std::int32_t height = MARIO_HEIGHT_LARGE_PX;
  bool on_ground = false, was_on_ground = false, may_jump = false, sliding = false, able_to_shoot = false;
  bool large = true, fire = true;
  std::uint8_t keys = 0;
  constexpr Mode mode() const noexcept { return fire ? Mode::fire : (large ? Mode::large : Mode::small); }
};

/// Episode counters the features, the score and the weighted fitness read.
struct Counters {
  std::int32_t bonus = reward::START;  ///< intermediate reward (MarioAI getIntermediateReward)
  std::int32_t coins = 0, collisions = 0, kills_stomp = 0, kills_fire = 0, kills_shell = 0, kills_total = 0;
  std::int32_t mushrooms = 0, flowers = 0;
};

template <class S>
class Engine {
 public:
  using Scalar = S;

  /// Starts an episode on a copy of level; start_mode is -mm (fire by default).
  void reset(const Level& level, Mode start_mode = Mode::fire) noexcept {
    level_ = level;
    m_ = MarioBody<S>{};
    m_.x = S::from_int(START_X_PX);
    m_.y = S::from_int(START_Y_PX);
    m_.map_x = START_X_PX / TILE_PX;
    m_.map_y = START_Y_PX / TILE_PX;
    m_.large = start_mode != Mode::small;
    m_.fire = start_mode == Mode::fire;
    m_.height = m_.large ? MARIO_HEIGHT_LARGE_PX : MARIO_HEIGHT_SMALL_PX;
    c_ = Counters{};
    status_ = Status::running;
    time_left_ = TIME_LIMIT_TICKS;
    tick_ = 0;
    ticks_run_ = 0;
    x_cam_ = S{};
    num_order_ = num_added_ = 0;
    num_shell_checks_ = num_fire_checks_ = 0;
    for (auto& s : slot_used_) s = false;
    tmpl_first_ = 0;
    for (std::size_t i = 0; i < MAX_TEMPLATES; ++i) {
      tmpl_last_visible_[i] = -2;
      tmpl_dead_[i] = false;
      tmpl_live_[i] = false;
    }
  }

  /// Puts Mario at (x, y) px (bottom centre) at rest, airborne until the next move finds the ground: for
  /// tests, scenarios and human play. Does not tick.
  void place_mario(S x, S y) noexcept {
    m_.x = x;
    m_.y = y;
    m_.xa = m_.ya = S{};
    m_.map_x = tile_of(x);
    m_.map_y = tile_of(y);
    update_camera();
  }

  /// The keys Mario holds during the next ticks (LevelScene.performAction).
  void set_keys(std::uint8_t keys) noexcept { m_.keys = keys; }

  /// One engine tick; returns the status after it. A finished episode does not tick again.
  Status tick() noexcept {
    if (status_ != Status::running) return status_;
    ++ticks_run_;
    if (--time_left_ == 0) {
      die();
      return status_;
    }
    update_camera();
    std::int32_t fireballs = 0;
    for (std::size_t i = 0; i < num_order_; ++i) {
      Body<S>& b = pool_[order_[i]];
      const S xd = b.x - x_cam_;
      if (xd < S::from_int(-64) || xd > S::from_int(VIEW_W_PX + 64) || b.y < S::from_int(-64) ||
          b.y > S::from_int(VIEW_H_PX + 64)) {
        b.removed = true;
      } else if (b.kind == Kind::fireball) {
        ++fireballs;
      }
    }
    fireballs_on_screen_ = fireballs;
    ++tick_;
    spawn();
    for (std::size_t i = 0; i < num_order_; ++i) tick_body(order_[i]);
    tick_mario();
    for (std::size_t i = 0; i < num_order_; ++i) collide_check(pool_[order_[i]]);
    for (std::size_t k = 0; k < num_shell_checks_; ++k) {
      Body<S>& shell = pool_[shell_checks_[k]];
      for (std::size_t i = 0; i < num_order_; ++i) {
        const std::uint8_t j = order_[i];
        if (j != shell_checks_[k] && !shell.dead) shell_collide(pool_[j], shell);
      }
    }
    num_shell_checks_ = 0;
    for (std::size_t k = 0; k < num_fire_checks_; ++k) {
      Body<S>& ball = pool_[fire_checks_[k]];
      for (std::size_t i = 0; i < num_order_; ++i) {
        const std::uint8_t j = order_[i];
        if (j != fire_checks_[k] && !ball.dead && fireball_collide(pool_[j], ball)) die_fireball(ball);
      }
    }
    num_fire_checks_ = 0;
    commit();
    return status_;
  }

  const MarioBody<S>& mario() const noexcept { return m_; }
  const Level& level() const noexcept { return level_; }
  const Counters& counters() const noexcept { return c_; }
  Status status() const noexcept { return status_; }
  bool done() const noexcept { return status_ != Status::running; }
  /// Engine ticks run in this episode (the first tick is 1).
  std::int32_t ticks() const noexcept { return ticks_run_; }
  std::int32_t time_left() const noexcept { return time_left_; }
  S camera_x() const noexcept { return x_cam_; }
  /// distancePassedPhys: Mario's x truncated, px.
  std::int32_t distance_px() const noexcept { return trunc_int(m_.x); }

  /// Sprites in list order (index < num_sprites()).
  std::size_t num_sprites() const noexcept { return num_order_; }
  const Body<S>& sprite(std::size_t i) const noexcept { return pool_[order_[i < num_order_ ? i : 0]]; }

  /// MarioAI's computeWeightedFitness with the base SystemOfValues (research notes 3.7).
  std::int32_t weighted_fitness() const noexcept {
    const std::int32_t status = status_ == Status::win ? 1 : 0;
    return distance_px() + status * 1024 + static_cast<std::int32_t>(m_.mode()) * 32 + c_.coins * 16 +
           c_.mushrooms * 58 + c_.flowers * 64 + c_.kills_total * 42 + c_.kills_stomp * 12 + c_.kills_fire * 4 +
           c_.kills_shell * 17 + (time_left_ / 15) * 8;
  }

 private:
  // Constants of Mario.java / Enemy.java as integer ratios.
  static constexpr S K_WALK = konst<S>(6, 10), K_RUN = konst<S>(12, 10), K_INERTIA = konst<S>(89, 100);
  static constexpr S K_DAMP = konst<S>(85, 100), K_WING_DAMP = konst<S>(95, 100), K_JUMP = konst<S>(-19, 10);
  static constexpr S K_HALF = konst<S>(1, 2), K_ENEMY_SPEED = konst<S>(175, 100), K_WING_G = konst<S>(6, 10);
  static constexpr S K_FIRE_G = konst<S>(15, 10), K_PIRANHA_DAMP = konst<S>(9, 10), K_PIRANHA_G = konst<S>(1, 10);

  static S px(std::int32_t v) noexcept { return S::from_int(v); }
  static bool blocks(std::uint8_t tile, S ya) noexcept {
    const std::uint8_t b = TILE_BEHAVIOUR[tile < NUM_TILES ? tile : 0];
    return (b & tile_bit::BLOCK_ALL) != 0 || (ya > S{} && (b & tile_bit::BLOCK_UPPER) != 0);
  }
  bool level_blocking(std::int32_t x, std::int32_t y, S ya) const noexcept { return blocks(level_.at(x, y), ya); }

  void add_bonus(std::int32_t v) noexcept { c_.bonus += v; }
  void gain_coin() noexcept {
    ++c_.coins;
    add_bonus(reward::COIN);
  }
  void die() noexcept {
    if (status_ != Status::running) return;
    status_ = Status::dead;
    add_bonus(reward::DEATH);
  }
  void win() noexcept {
    status_ = Status::win;
    add_bonus(reward::WIN);
  }

  void update_camera() noexcept {
    S cam = m_.x - px(160);
    if (cam < S{}) cam = S{};
    const S max_cam = px(level_.length * TILE_PX - VIEW_W_PX);
    if (cam > max_cam) cam = max_cam;
    x_cam_ = cam;
  }

  // ---- sprite pool: order_ is LevelScene.sprites (without Mario, who always ticks last), added_ the
  // sprites added during this tick (spritesToAdd, inserted at the front at the end of the tick).
  Body<S>* add_sprite(const Body<S>& b) noexcept {
    if (num_added_ >= MAX_SPRITES) return nullptr;
    for (std::size_t s = 0; s < MAX_SPRITES; ++s) {
      if (slot_used_[s]) continue;
      if (num_order_ + num_added_ >= MAX_SPRITES) return nullptr;  // pool full: the sprite is not created
      slot_used_[s] = true;
      pool_[s] = b;
      added_[num_added_++] = static_cast<std::uint8_t>(s);
      tick_body(static_cast<std::uint8_t>(s));  // LevelScene.addSprite ticks a new sprite at once
      return &pool_[s];
    }
    return nullptr;
  }
  void commit() noexcept {
    std::array<std::uint8_t, MAX_SPRITES> next{};
    std::size_t n = 0;
    auto keep = [&](std::uint8_t s) {
      Body<S>& b = pool_[s];
      if (b.removed) {
        slot_used_[s] = false;
        if (b.template_index >= 0) tmpl_live_[static_cast<std::size_t>(b.template_index)] = false;
      } else if (n < MAX_SPRITES) {
        next[n++] = s;
      }
    };
    for (std::size_t i = 0; i < num_added_; ++i) keep(added_[i]);
    for (std::size_t i = 0; i < num_order_; ++i) keep(order_[i]);
    order_ = next;
    num_order_ = n;
    num_added_ = 0;
  }

  void spawn() noexcept {
    const std::int32_t cam = trunc_int(x_cam_);
    const std::int32_t x0 = cam / TILE_PX - 1, x1 = (cam + VIEW_W_PX) / TILE_PX + 1;
    // Templates are sorted by x: start at the first with x >= x0 (a cursor that follows the camera both ways).
    while (tmpl_first_ > 0 && level_.templates[tmpl_first_ - 1].x >= x0) --tmpl_first_;
    while (tmpl_first_ < level_.num_templates && level_.templates[tmpl_first_].x < x0) ++tmpl_first_;
    for (std::uint16_t i = tmpl_first_; i < level_.num_templates; ++i) {
      const Template& t = level_.templates[i];
      if (t.x > x1) break;
      const std::int32_t dir = spawn_dir(t.x);
      if (tmpl_last_visible_[i] != tick_ - 1 && !tmpl_live_[i] && !tmpl_dead_[i]) spawn_template(i, t, dir);
      tmpl_last_visible_[i] = tick_;
    }
    for (std::uint8_t k = 0; k < level_.num_cannons; ++k) {
      const std::int32_t cx = level_.cannon_cell[k] / HEIGHT_TILES, cy = level_.cannon_cell[k] % HEIGHT_TILES;
      if (cx < x0 || cx > x1) continue;
      const std::int32_t dir = spawn_dir(cx);
      if (dir != 0 && (tick_ - cx * 2) % 100 == 0) {
        Body<S> b;
        b.kind = Kind::bullet_bill;
        b.x = px(cx * TILE_PX + 8 + dir * 8);
        b.y = px(cy * TILE_PX + 15);
        b.facing = dir;
        b.height = 12;
        b.ya = px(-5);
        add_sprite(b);
      }
    }
  }
  std::int32_t spawn_dir(std::int32_t cx) const noexcept {
    const S centre = px(cx * TILE_PX + 8);
    if (centre > m_.x + px(TILE_PX)) return -1;
    if (centre < m_.x - px(TILE_PX)) return 1;
    return 0;
  }
  void spawn_template(std::uint16_t i, const Template& t, std::int32_t dir) noexcept {
    Body<S> b;
    b.kind = t.kind;
    b.template_index = i;
    if (t.kind == Kind::piranha) {
      // FlowerEnemy: between the pipe's two columns, base 8 px into the pipe; pops up four moves at once.
      b.x = px(t.x * TILE_PX + 15);
      b.y = px(t.y * TILE_PX + 24);
      b.y_start = b.y;
      b.width = 2;
      b.height = 12;
      b.ya = px(-8);
      b.y = b.y - px(1);
      for (int k = 0; k < 4; ++k) move_piranha(b);
    } else {
      b.x = px(t.x * TILE_PX + 8);
      b.y = px(t.y * TILE_PX + 15);
      b.facing = dir == 0 ? 1 : dir;
      b.winged = t.kind == Kind::goomba_winged || t.kind == Kind::red_koopa_winged ||
                 t.kind == Kind::green_koopa_winged || t.kind == Kind::spiky_winged || t.kind == Kind::wave_goomba;
      b.avoid_cliffs = t.kind == Kind::red_koopa || t.kind == Kind::red_koopa_winged;
      const bool koopa = t.kind == Kind::red_koopa || t.kind == Kind::red_koopa_winged ||
                         t.kind == Kind::green_koopa || t.kind == Kind::green_koopa_winged;
      b.height = koopa ? 24 : 12;
    }
    if (add_sprite(b) != nullptr) tmpl_live_[i] = true;
  }

  // ---- generic sprite collision (Enemy.move(xa, ya) and its copies in Shell, Mushroom, Fireball)
  bool body_blocking(const Body<S>& b, S px_, S py_, S ya) const noexcept {
    const std::int32_t tx = tile_of(px_), ty = tile_of(py_);
    if (tx == tile_of(b.x) && ty == tile_of(b.y)) return false;
    return level_blocking(tx, ty, ya);
  }
  bool body_move(Body<S>& b, S xa, S ya) noexcept {
    const S eight = px(8);
    while (xa > eight) {
      if (!body_move(b, eight, S{})) return false;
      xa -= eight;
    }
    while (xa < -eight) {
      if (!body_move(b, -eight, S{})) return false;
      xa += eight;
    }
    while (ya > eight) {
      if (!body_move(b, S{}, eight)) return false;
      ya -= eight;
    }
    while (ya < -eight) {
      if (!body_move(b, S{}, -eight)) return false;
      ya += eight;
    }
    const S w = px(b.width), h = px(b.height);
    bool collide = false;
    if (ya > S{}) {
      if (body_blocking(b, b.x + xa - w, b.y + ya, S{})) collide = true;
      else if (body_blocking(b, b.x + xa + w, b.y + ya, S{})) collide = true;
      else if (body_blocking(b, b.x + xa - w, b.y + ya + px(1), ya)) collide = true;
      else if (body_blocking(b, b.x + xa + w, b.y + ya + px(1), ya)) collide = true;
    }
    if (ya < S{}) {
      if (body_blocking(b, b.x + xa, b.y + ya - h, ya)) collide = true;
      else if (body_blocking(b, b.x + xa - w, b.y + ya - h, ya)) collide = true;
      else if (body_blocking(b, b.x + xa + w, b.y + ya - h, ya)) collide = true;
    }
    const std::int32_t h2 = b.height / 2;
    if (xa > S{}) {
      if (body_blocking(b, b.x + xa + w, b.y + ya - h, ya)) collide = true;
      if (body_blocking(b, b.x + xa + w, b.y + ya - px(h2), ya)) collide = true;
      if (body_blocking(b, b.x + xa + w, b.y + ya, ya)) collide = true;
      if (b.avoid_cliffs && b.on_ground && !level_blocking(tile_of(b.x + xa + w), tile_of(b.y) + 1, px(1)))
        collide = true;
    }
    if (xa < S{}) {
      if (body_blocking(b, b.x + xa - w, b.y + ya - h, ya)) collide = true;
      if (body_blocking(b, b.x + xa - w, b.y + ya - px(h2), ya)) collide = true;
      if (body_blocking(b, b.x + xa - w, b.y + ya, ya)) collide = true;
      if (b.avoid_cliffs && b.on_ground && !level_blocking(tile_of(b.x + xa - w), tile_of(b.y) + 1, px(1)))
        collide = true;
    }
    if (!collide) {
      b.x += xa;
      b.y += ya;
      return true;
    }
    if (xa < S{}) {
      b.x = px(tile_of(b.x - w) * TILE_PX + b.width);
      b.xa = S{};
    }
    if (xa > S{}) {
      b.x = px((tile_of(b.x + w) + 1) * TILE_PX - b.width - 1);
      b.xa = S{};
    }
    if (ya < S{}) {
      b.y = px(tile_of(b.y - h) * TILE_PX + b.height);
      b.ya = S{};
    }
    if (ya > S{}) {
      b.y = px((tile_of(b.y) + 1) * TILE_PX - 1);
      b.on_ground = true;
    }
    return false;
  }

  // ---- sprite moves
  void tick_body(std::uint8_t s) noexcept {
    Body<S>& b = pool_[s];
    b.map_x = tile_of(b.x);
    b.map_y = tile_of(b.y);
    switch (b.kind) {
      case Kind::mushroom: move_mushroom(b); break;
      case Kind::fire_flower:
        if (b.life < 9) {
          b.y -= px(1);
          ++b.life;
        }
        break;
      case Kind::fireball: move_fireball(b, s); break;
      case Kind::shell: move_shell(b, s); break;
      case Kind::bullet_bill: move_bullet(b); break;
      case Kind::piranha: move_piranha(b); break;
      case Kind::none: break;
      case Kind::goomba: case Kind::goomba_winged: case Kind::red_koopa: case Kind::red_koopa_winged:
      case Kind::green_koopa: case Kind::green_koopa_winged: case Kind::spiky: case Kind::spiky_winged:
      case Kind::wave_goomba:
        move_enemy(b);
        break;
    }
  }
  /// Dying sprites count down and fall (flyDeath); returns true while dying.
  bool dying(Body<S>& b, bool fly) noexcept {
    if (b.dead_time <= 0) return false;
    if (--b.dead_time == 0) {
      b.dead_time = 1;
      b.removed = true;
    }
    if (fly) {
      b.x += b.xa;
      b.y += b.ya;
      b.ya = b.ya * K_WING_DAMP + px(1);
    }
    return true;
  }
  void move_enemy(Body<S>& b) noexcept {
    if (dying(b, b.fly_death)) return;
    if (b.xa > px(2)) b.facing = 1;
    if (b.xa < px(-2)) b.facing = -1;
    b.xa = K_ENEMY_SPEED * b.facing;
    if (!body_move(b, b.xa, S{})) b.facing = -b.facing;
    b.on_ground = false;
    body_move(b, S{}, b.ya);
    b.ya = b.ya * (b.winged ? K_WING_DAMP : K_DAMP);
    b.xa = b.xa * K_INERTIA;
    if (!b.on_ground) {
      b.ya += b.winged ? K_WING_G : px(2);
    } else if (b.winged) {
      b.ya = px(-10);
    }
  }
  void move_piranha(Body<S>& b) noexcept {
    if (dying(b, b.fly_death)) return;
    if (b.y >= b.y_start) {
      b.y = b.y_start;
      S xd = m_.x - b.x;
      if (xd < S{}) xd = -xd;
      ++b.life;
      b.ya = (b.life > 40 && trunc_int(xd) > 24) ? px(-8) : S{};
    } else {
      b.life = 0;
    }
    b.y += b.ya;
    b.ya = b.ya * K_PIRANHA_DAMP + K_PIRANHA_G;
  }
  void move_mushroom(Body<S>& b) noexcept {
    if (b.life < 9) {
      b.y -= px(1);
      ++b.life;
      return;
    }
    if (b.xa > px(2)) b.facing = 1;
    if (b.xa < px(-2)) b.facing = -1;
    b.xa = K_ENEMY_SPEED * b.facing;
    if (!body_move(b, b.xa, S{})) b.facing = -b.facing;
    b.on_ground = false;
    body_move(b, S{}, b.ya);
    b.ya = b.ya * K_DAMP;
    b.xa = b.xa * K_INERTIA;
    if (!b.on_ground) b.ya += px(2);
  }
  void move_shell(Body<S>& b, std::uint8_t s) noexcept {
    if (dying(b, true)) return;
    if (b.xa > px(2)) b.facing = 1;
    if (b.xa < px(-2)) b.facing = -1;
    b.xa = px(11) * b.facing;
    if (b.facing != 0 && num_shell_checks_ < MAX_SPRITES) shell_checks_[num_shell_checks_++] = s;
    if (!body_move(b, b.xa, S{})) b.facing = -b.facing;
    b.on_ground = false;
    body_move(b, S{}, b.ya);
    b.ya = b.ya * K_DAMP;
    b.xa = b.xa * K_INERTIA;
    if (!b.on_ground) b.ya += px(2);
  }
  void move_fireball(Body<S>& b, std::uint8_t s) noexcept {
    if (b.dead_time > 0) {  // a dead fireball disappears on its next move
      b.removed = true;
      return;
    }
    if (b.xa > px(2)) b.facing = 1;
    if (b.xa < px(-2)) b.facing = -1;
    b.xa = px(8) * b.facing;
    if (num_fire_checks_ < MAX_SPRITES) fire_checks_[num_fire_checks_++] = s;
    if (!body_move(b, b.xa, S{})) die_fireball(b);
    b.on_ground = false;
    body_move(b, S{}, b.ya);
    if (b.on_ground) b.ya = px(-10);
    b.ya = b.ya * K_WING_DAMP;
    b.xa = b.xa * K_INERTIA;
    if (!b.on_ground) b.ya += K_FIRE_G;
  }
  void die_fireball(Body<S>& b) noexcept {
    b.dead = true;
    b.xa = px(-2) * b.facing;
    b.ya = px(-5);
    b.dead_time = 100;
  }
  void move_bullet(Body<S>& b) noexcept {
    if (dying(b, true)) return;
    b.xa = px(4) * b.facing;
    b.x += b.xa;
  }

  // ---- Mario
  bool mario_blocking(S px_, S py_, S ya) noexcept {
    const std::int32_t tx = tile_of(px_), ty = tile_of(py_);
    if (tx == tile_of(m_.x) && ty == tile_of(m_.y)) return false;
    const std::uint8_t t = level_.at(tx, ty);
    const bool blocking = blocks(t, ya);
    if ((TILE_BEHAVIOUR[t < NUM_TILES ? t : 0] & tile_bit::PICKUPABLE) != 0) {
      gain_coin();
      level_.set(tx, ty, EMPTY);
    }
    if (blocking && ya < S{}) bump(tx, ty, m_.large);
    return blocking;
  }
  bool mario_move(S xa, S ya) noexcept {
    const S eight = px(8);
    while (xa > eight) {
      if (!mario_move(eight, S{})) return false;
      xa -= eight;
    }
    while (xa < -eight) {
      if (!mario_move(-eight, S{})) return false;
      xa += eight;
    }
    while (ya > eight) {
      if (!mario_move(S{}, eight)) return false;
      ya -= eight;
    }
    while (ya < -eight) {
      if (!mario_move(S{}, -eight)) return false;
      ya += eight;
    }
    const S w = px(MARIO_HALF_WIDTH_PX), h = px(m_.height);
    bool collide = false;
    if (ya > S{}) {
      if (mario_blocking(m_.x + xa - w, m_.y + ya, S{})) collide = true;
      else if (mario_blocking(m_.x + xa + w, m_.y + ya, S{})) collide = true;
      else if (mario_blocking(m_.x + xa - w, m_.y + ya + px(1), ya)) collide = true;
      else if (mario_blocking(m_.x + xa + w, m_.y + ya + px(1), ya)) collide = true;
    }
    if (ya < S{}) {
      if (mario_blocking(m_.x + xa, m_.y + ya - h, ya)) collide = true;
      else if (mario_blocking(m_.x + xa - w, m_.y + ya - h, ya)) collide = true;
      else if (mario_blocking(m_.x + xa + w, m_.y + ya - h, ya)) collide = true;
    }
    const S h2 = px(m_.height / 2);
    if (xa > S{} || xa < S{}) {
      const S side = xa > S{} ? w : -w;
      m_.sliding = true;
      if (mario_blocking(m_.x + xa + side, m_.y + ya - h, ya)) collide = true;
      else m_.sliding = false;
      if (mario_blocking(m_.x + xa + side, m_.y + ya - h2, ya)) collide = true;
      else m_.sliding = false;
      if (mario_blocking(m_.x + xa + side, m_.y + ya, ya)) collide = true;
      else m_.sliding = false;
    }
    if (!collide) {
      m_.x += xa;
      m_.y += ya;
      return true;
    }
    if (xa < S{}) {
      m_.x = px(tile_of(m_.x - w) * TILE_PX + MARIO_HALF_WIDTH_PX);
      m_.xa = S{};
    }
    if (xa > S{}) {
      m_.x = px((tile_of(m_.x + w) + 1) * TILE_PX - MARIO_HALF_WIDTH_PX - 1);
      m_.xa = S{};
    }
    if (ya < S{}) {
      m_.y = px(tile_of(m_.y - h) * TILE_PX + m_.height);
      m_.jump_time = 0;
      m_.ya = S{};
    }
    if (ya > S{}) {
      m_.y = px((tile_of(m_.y - px(1)) + 1) * TILE_PX - 1);
      m_.on_ground = true;
    }
    return false;
  }

  void tick_mario() noexcept {
    m_.map_x = tile_of(m_.x);
    m_.map_y = tile_of(m_.y);
    const std::uint8_t k = m_.keys;
    const bool left = (k & key::LEFT) != 0, right = (k & key::RIGHT) != 0, jump = (k & key::JUMP) != 0,
               speed = (k & key::SPEED) != 0;
    if (m_.invulnerable > 0) --m_.invulnerable;
    m_.was_on_ground = m_.on_ground;
    const S sideways = speed ? K_RUN : K_WALK;
    if (m_.xa > px(2)) m_.facing = 1;
    if (m_.xa < px(-2)) m_.facing = -1;
    if (jump || (m_.jump_time < 0 && !m_.on_ground && !m_.sliding)) {
      if (m_.jump_time < 0) {
        m_.xa = m_.x_jump_speed;
        m_.ya = m_.y_jump_speed * (-m_.jump_time);
        ++m_.jump_time;
      } else if (m_.on_ground && m_.may_jump) {
        m_.x_jump_speed = S{};
        m_.y_jump_speed = K_JUMP;
        m_.jump_time = JUMP_TICKS;
        m_.ya = m_.y_jump_speed * m_.jump_time;
        m_.on_ground = false;
        m_.sliding = false;
      } else if (m_.sliding && m_.may_jump) {  // wall jump
        m_.x_jump_speed = px(-6) * m_.facing;
        m_.y_jump_speed = px(-2);
        m_.jump_time = -6;
        m_.xa = m_.x_jump_speed;
        m_.ya = m_.y_jump_speed * (-m_.jump_time);
        m_.on_ground = false;
        m_.sliding = false;
        m_.facing = -m_.facing;
      } else if (m_.jump_time > 0) {
        m_.xa += m_.x_jump_speed;
        m_.ya = m_.y_jump_speed * m_.jump_time;
        --m_.jump_time;
      }
    } else {
      m_.jump_time = 0;
    }
    if (left) {
      if (m_.facing == 1) m_.sliding = false;
      m_.xa -= sideways;
      if (m_.jump_time >= 0) m_.facing = -1;
    }
    if (right) {
      if (m_.facing == -1) m_.sliding = false;
      m_.xa += sideways;
      if (m_.jump_time >= 0) m_.facing = 1;
    }
    if ((!left && !right) || m_.ya < S{} || m_.on_ground) m_.sliding = false;
    if (speed && m_.able_to_shoot && m_.fire && fireballs_on_screen_ < MAX_FIREBALLS) {
      Body<S> f;
      f.kind = Kind::fireball;
      f.x = m_.x + px(6 * m_.facing);
      f.y = m_.y - px(20);
      f.facing = m_.facing;
      f.width = 4;
      f.height = 8;
      f.ya = px(4);
      add_sprite(f);
    }
    m_.able_to_shoot = !speed;
    m_.may_jump = (m_.on_ground || m_.sliding) && !jump;
    if ((m_.xa < K_HALF) && (m_.xa > -K_HALF)) m_.xa = S{};
    m_.height = m_.large ? MARIO_HEIGHT_LARGE_PX : MARIO_HEIGHT_SMALL_PX;
    if (m_.sliding) m_.ya = m_.ya * K_HALF;
    m_.on_ground = false;
    mario_move(m_.xa, S{});
    mario_move(S{}, m_.ya);
    if (m_.y > px(HEIGHT_TILES * TILE_PX + TILE_PX)) die();
    if (m_.x < S{}) {
      m_.x = S{};
      m_.xa = S{};
    }
    if (status_ == Status::running && m_.map_x >= level_.x_exit && m_.map_y <= level_.y_exit) {
      m_.x = px((level_.x_exit + 1) * TILE_PX);
      win();
    }
    if (m_.x > px(level_.length * TILE_PX)) {
      m_.x = px(level_.length * TILE_PX);
      m_.xa = S{};
    }
    m_.ya = m_.ya * K_DAMP;
    m_.xa = m_.xa * K_INERTIA;
    if (!m_.on_ground) m_.ya += px(3);
  }

  void set_mode(bool large, bool fire) noexcept {
    if (fire) large = true;
    if (!large) fire = false;
    m_.large = large;
    m_.fire = fire;
  }
  void get_hurt() noexcept {
    if (status_ != Status::running || m_.invulnerable > 0) return;
    ++c_.collisions;
    add_bonus(reward::HURT);
    if (m_.large) {
      set_mode(m_.fire, false);
      m_.invulnerable = INVULNERABLE_TICKS;
    } else {
      die();
    }
  }
  /// Mario.stomp: lifted to the enemy's middle, bounced with jumpTime 8 (ya = -15.2), +10.
  void stomp(const Body<S>& e) noexcept {
    if (status_ != Status::running) return;
    const S target = e.y - px(e.height / 2);
    mario_move(S{}, target - m_.y);
    m_.map_y = tile_of(m_.y);
    m_.x_jump_speed = S{};
    m_.y_jump_speed = K_JUMP;
    m_.jump_time = JUMP_TICKS + 1;
    m_.ya = m_.y_jump_speed * m_.jump_time;
    m_.on_ground = false;
    m_.sliding = false;
    m_.invulnerable = 1;
    add_bonus(reward::STOMP);
  }
  bool stomping(S y_mario_d) const noexcept {
    return m_.ya > S{} && y_mario_d <= S{} && (!m_.on_ground || !m_.was_on_ground);
  }

  void bump(std::int32_t x, std::int32_t y, bool can_break) noexcept {
    const std::uint8_t t = level_.at(x, y);
    const std::uint8_t beh = TILE_BEHAVIOUR[t < NUM_TILES ? t : 0];
    if ((beh & tile_bit::BUMPABLE) != 0) {
      bump_into(x, y - 1);
      if (t == Q_MULTI) {
        gain_coin();
        const auto c = static_cast<std::int16_t>(Level::cell(x, y));
        bool left = false;
        for (std::uint8_t i = 0; i < level_.num_multi; ++i)
          if (level_.multi_cell[i] == c && level_.multi_coins[i] > 0) left = --level_.multi_coins[i] > 0;
        if (!left) level_.set(x, y, USED);
      } else {
        level_.set(x, y, USED);
        if ((beh & tile_bit::SPECIAL) != 0) {
          Body<S> item;
          item.kind = m_.large ? Kind::fire_flower : Kind::mushroom;
          item.x = px(x * TILE_PX + 8);
          item.y = px(y * TILE_PX + 8);
          item.height = 12;
          add_sprite(item);
        } else {
          gain_coin();
        }
      }
    }
    if ((beh & tile_bit::BREAKABLE) != 0) {
      bump_into(x, y - 1);
      if (can_break) level_.set(x, y, EMPTY);
    }
  }
  /// LevelScene.bumpInto: a coin on the bumped block is collected, sprites standing on it are hit.
  void bump_into(std::int32_t x, std::int32_t y) noexcept {
    const std::uint8_t t = level_.at(x, y);
    if ((TILE_BEHAVIOUR[t < NUM_TILES ? t : 0] & tile_bit::PICKUPABLE) != 0) {
      gain_coin();
      level_.set(x, y, EMPTY);
    }
    for (std::size_t i = 0; i < num_order_; ++i) {
      Body<S>& b = pool_[order_[i]];
      if (b.dead_time != 0) continue;
      const bool over = b.x + px(b.width) > px(x * TILE_PX) && b.x - px(b.width) < px(x * TILE_PX + TILE_PX) &&
                        y == tile_of(b.y - px(1));
      if (!over) continue;
      if (b.kind == Kind::mushroom || b.kind == Kind::shell) {
        b.facing = -m_.facing;
        b.ya = px(-10);
      } else if (kind_obs(b.kind) != 0 && b.kind != Kind::bullet_bill) {
        kill_flying(b, -m_.facing);
      }
    }
  }
  void kill_flying(Body<S>& b, std::int32_t dir) noexcept {
    b.xa = px(2) * dir;
    b.ya = px(-5);
    b.fly_death = true;
    if (b.template_index >= 0) tmpl_dead_[static_cast<std::size_t>(b.template_index)] = true;
    b.dead_time = 100;
    b.winged = false;
  }

  // ---- contacts (collideCheck, shellCollideCheck, fireballCollideCheck)
  void collide_check(Body<S>& b) noexcept {
    if (status_ != Status::running) return;
    const S dx = m_.x - b.x, dy = m_.y - b.y;
    const S mh = px(m_.height), eh = px(b.height);
    switch (b.kind) {
      case Kind::none: case Kind::fireball: return;
      case Kind::mushroom: case Kind::fire_flower:
        if (b.removed || dx <= px(-16) || dx >= px(16) || dy <= -eh || dy >= mh) return;
        if (b.kind == Kind::mushroom) {
          if (!m_.large) set_mode(true, false); else gain_coin();
          ++c_.mushrooms;
          add_bonus(reward::MUSHROOM);
        } else {
          if (!m_.fire) set_mode(true, true); else gain_coin();
          ++c_.flowers;
          add_bonus(reward::FLOWER);
        }
        b.removed = true;
        return;
      case Kind::shell:
        if (b.dead || b.dead_time > 0 || dx <= px(-16) || dx >= px(16) || dy <= -eh || dy >= mh) return;
        if (stomping(dy)) {
          stomp(b);
          if (b.facing != 0) {
            b.xa = S{};
            b.facing = 0;
          } else {
            b.facing = m_.facing;
          }
        } else if (b.facing != 0) {
          get_hurt();
        } else {
          m_.invulnerable = 1;  // Mario.kick without SPEED; carrying is not modelled
          b.facing = m_.facing;
        }
        return;
      case Kind::bullet_bill:
        if (b.dead_time != 0 || dx <= px(-16) || dx >= px(16) || dy <= -eh || dy >= mh) return;
        if (stomping(dy)) {
          stomp(b);
          b.dead = true;
          b.xa = S{};
          b.ya = px(1);
          b.dead_time = 100;
        } else {
          get_hurt();
        }
        return;
      case Kind::goomba: case Kind::goomba_winged: case Kind::red_koopa: case Kind::red_koopa_winged:
      case Kind::green_koopa: case Kind::green_koopa_winged: case Kind::spiky: case Kind::spiky_winged:
      case Kind::wave_goomba: case Kind::piranha:
        break;
    }
    if (b.dead_time != 0) return;
    const S reach = px(b.width * 2 + 4);
    if (dx <= -reach || dx >= reach || dy <= -eh || dy >= mh) return;
    const bool spiky = b.kind == Kind::spiky || b.kind == Kind::spiky_winged || b.kind == Kind::piranha;
    if (!spiky && stomping(dy)) {
      stomp(b);
      if (b.winged) {
        b.winged = false;
        b.ya = S{};
      } else {
        b.dead_time = 10;
        if (b.template_index >= 0) tmpl_dead_[static_cast<std::size_t>(b.template_index)] = true;
        ++c_.kills_total;
        ++c_.kills_stomp;
        const bool red = b.kind == Kind::red_koopa || b.kind == Kind::red_koopa_winged;
        const bool green = b.kind == Kind::green_koopa || b.kind == Kind::green_koopa_winged;
        if (red || green) {
          Body<S> shell;
          shell.kind = Kind::shell;
          shell.x = b.x;
          shell.y = b.y;
          shell.facing = 0;
          shell.height = 12;
          shell.ya = px(-5);
          add_sprite(shell);
        }
      }
    } else {
      get_hurt();
    }
  }
  void shell_collide(Body<S>& b, Body<S>& shell) noexcept {
    if (b.dead_time != 0) return;
    const S dx = shell.x - b.x, dy = shell.y - b.y;
    if (dx <= px(-16) || dx >= px(16) || dy <= -px(b.height) || dy >= px(shell.height)) return;
    if (b.kind == Kind::shell) {
      shell.dead = true;
      shell.xa = px(-2) * shell.facing;
      shell.ya = px(-5);
      shell.dead_time = 100;
      b.dead = true;
      b.xa = px(-2) * b.facing;
      b.ya = px(-5);
      b.dead_time = 100;
      return;
    }
    if (kind_obs(b.kind) == 0) return;
    kill_flying(b, shell.facing);
    ++c_.kills_shell;
    ++c_.kills_total;
  }
  bool fireball_collide(Body<S>& b, const Body<S>& ball) noexcept {
    if (b.dead_time != 0 || kind_obs(b.kind) == 0) return false;
    const S dx = ball.x - b.x, dy = ball.y - b.y;
    if (dx <= px(-16) || dx >= px(16) || dy <= -px(b.height) || dy >= px(ball.height)) return false;
    const bool immune = b.kind == Kind::spiky || b.kind == Kind::spiky_winged || b.kind == Kind::bullet_bill ||
                        (b.kind == Kind::shell && b.facing != 0);
    if (immune) return true;
    kill_flying(b, ball.facing);
    ++c_.kills_fire;
    ++c_.kills_total;
    return true;
  }

  Level level_{};
  MarioBody<S> m_{};
  Counters c_{};
  Status status_ = Status::running;
  std::int32_t time_left_ = TIME_LIMIT_TICKS, tick_ = 0, ticks_run_ = 0, fireballs_on_screen_ = 0;
  S x_cam_{};
  std::array<Body<S>, MAX_SPRITES> pool_{};
  std::array<bool, MAX_SPRITES> slot_used_{};
  std::array<std::uint8_t, MAX_SPRITES> order_{}, added_{}, shell_checks_{}, fire_checks_{};
  std::size_t num_order_ = 0, num_added_ = 0, num_shell_checks_ = 0, num_fire_checks_ = 0;
  std::array<std::int32_t, MAX_TEMPLATES> tmpl_last_visible_{};
  std::uint16_t tmpl_first_ = 0;  ///< spawn(): first template with x >= the camera's first column
  std::array<bool, MAX_TEMPLATES> tmpl_dead_{}, tmpl_live_{};
};

}  // namespace chatrl::domains::mario
