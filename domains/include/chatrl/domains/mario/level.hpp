// SPDX-License-Identifier: MIT
// level.hpp: the Mario level (a fixed-size tile grid plus enemy spawn templates) and its seeded generator, a
// port of MarioAI 0.1.9 LevelGenerator (research notes section 5): a safe start straight, then zones drawn
// with weights straight 20, hill-straight 1, tubes 2+d, gaps 3d, cannons -10+5d (dead ends weigh 2+2d but
// are disabled, as by default, so their draw builds nothing), decorations (block rows, coin rows), one
// enemy scan per zone and an exit column. The generator's java.util.Random streams are reproduced bit for
// bit (JavaRandom), so level seed s is MarioAI's level s (overground, levelSeed = s + type 0); the same seed
// gives the same bytes on every target. RAM: 256 x 15 tile bytes + 256 templates x 4 B + 64 multi-coin counters.
#pragma once

#include "chatrl/domains/mario/spec.hpp"
#include "chatrl/java_random.hpp"

#include <array>
#include <cstdint>

namespace chatrl::domains::mario {

/// Tile classes. The MarioAI tile bytes collapse to these; each has one collision behaviour and one
/// zoom-1 observation value (tile_obs).
enum Tile : std::uint8_t {
  EMPTY = 0,
  GROUND,       // ground and earth (1+9*16 and the fixWalls skins): solid, obs -60
  ROCK,         // stair block (9): solid, obs -60
  USED,         // bumped block (4): solid, obs -60
  PLATFORM,     // hill top (132-134, 180, 182): blocks only downward motion, obs -62
  HILL,         // hill body: background, obs 0, but not "empty" for the generator
  BRICK,        // 16: solid, breakable by a large Mario, obs -24
  BRICK_COIN,   // 17: bumpable, one coin
  BRICK_POWER,  // 18: bumpable, mushroom or flower
  Q_COIN,       // 21: bumpable, one coin
  Q_POWER,      // 22: bumpable, mushroom or flower
  Q_MULTI,      // 23: bumpable, N + 1 coins (research notes 3.2)
  COIN,         // 34: pickable, obs 2
  PIPE,         // 10, 11, 26, 27: solid, obs -85
  CANNON,       // 14 muzzle: solid, fires bullet bills, obs -85
  CANNON_BODY,  // 30, 46: solid, obs -85
  EXIT,         // the princess marker at (xExit, yExit): not blocking, obs 0
  NUM_TILES
};

namespace tile_bit {
inline constexpr std::uint8_t BLOCK_UPPER = 1U << 0, BLOCK_ALL = 1U << 1, BUMPABLE = 1U << 2,
                              BREAKABLE = 1U << 3, SPECIAL = 1U << 4, PICKUPABLE = 1U << 5;
}  // namespace tile_bit

/// Behaviour bits per Tile (tiles.dat as dumped in the research notes, 3.2).
inline constexpr std::array<std::uint8_t, NUM_TILES> TILE_BEHAVIOUR = {
    0,                                                           // EMPTY
    tile_bit::BLOCK_ALL,                                         // GROUND
    tile_bit::BLOCK_ALL,                                         // ROCK
    tile_bit::BLOCK_ALL,                                         // USED
    tile_bit::BLOCK_UPPER,                                       // PLATFORM
    0,                                                           // HILL
    tile_bit::BLOCK_ALL | tile_bit::BREAKABLE,                   // BRICK
    tile_bit::BLOCK_ALL | tile_bit::BUMPABLE,                    // BRICK_COIN
    tile_bit::BLOCK_ALL | tile_bit::BUMPABLE | tile_bit::SPECIAL,  // BRICK_POWER
    tile_bit::BLOCK_ALL | tile_bit::BUMPABLE,                    // Q_COIN
    tile_bit::BLOCK_ALL | tile_bit::BUMPABLE | tile_bit::SPECIAL,  // Q_POWER
    tile_bit::BLOCK_ALL | tile_bit::BUMPABLE,                    // Q_MULTI
    tile_bit::PICKUPABLE,                                        // COIN
    tile_bit::BLOCK_ALL,                                         // PIPE
    tile_bit::BLOCK_ALL,                                         // CANNON
    tile_bit::BLOCK_ALL,                                         // CANNON_BODY
    0,                                                           // EXIT
};

/// Zoom-1 generalised scene values (LevelScene.ZLevelMapElementGeneralization, ZLevel 1).
inline constexpr std::int8_t OBS_BRICK = -24, OBS_SOLID = -60, OBS_HILL_TOP = -62, OBS_PIPE = -85, OBS_COIN = 2;
inline constexpr std::array<std::int8_t, NUM_TILES> TILE_OBS = {
    0, OBS_SOLID, OBS_SOLID, OBS_SOLID, OBS_HILL_TOP, 0, OBS_BRICK, OBS_BRICK, OBS_BRICK,
    OBS_BRICK, OBS_BRICK, OBS_BRICK, OBS_COIN, OBS_PIPE, OBS_PIPE, OBS_PIPE, 0,
};

/// Creature kinds of spawn templates and sprites. The scene value (80 stompable, 93 spiky-like) is
/// LevelScene.ZLevelEnemyGeneralization at zoom 1.
enum class Kind : std::uint8_t {
  none,
  goomba, goomba_winged, red_koopa, red_koopa_winged, green_koopa, green_koopa_winged,
  spiky, spiky_winged, wave_goomba, piranha,  // template kinds
  shell, bullet_bill, mushroom, fire_flower, fireball,  // spawned by the engine only
};

/// One spawn template: a creature kind in a cell (Level.spriteTemplates).
struct Template {
  std::int16_t x = 0;
  std::int8_t y = 0;
  Kind kind = Kind::none;
};

struct LevelConfig {
  std::uint64_t seed = 0;        ///< -ls
  std::int32_t difficulty = 0;   ///< -ld, 0..
  std::int32_t length = MAX_LENGTH_TILES;  ///< -ll, in tiles (clamped to [32, MAX_LENGTH_TILES])
  bool enemies = true;           ///< false: no templates (-le off)
};

inline constexpr std::size_t MAX_TEMPLATES = 256;
inline constexpr std::size_t MAX_MULTI_COIN = 64;
inline constexpr std::size_t MAX_CANNONS = 64;

/// A level: tiles column-major (x * HEIGHT_TILES + y), templates sorted by (x, y) as the engine's spawn
/// scan visits them, multi-coin counters, cannon muzzles, and the exit.
struct Level {
  std::array<std::uint8_t, static_cast<std::size_t>(MAX_LENGTH_TILES * HEIGHT_TILES)> tiles{};
  std::array<Template, MAX_TEMPLATES> templates{};
  std::array<std::int16_t, MAX_MULTI_COIN> multi_cell{};   // cell index of a Q_MULTI block
  std::array<std::uint8_t, MAX_MULTI_COIN> multi_coins{};  // coins it still holds
  std::array<std::int16_t, MAX_CANNONS> cannon_cell{};
  std::int32_t length = MAX_LENGTH_TILES;
  std::int32_t x_exit = MAX_LENGTH_TILES - 1, y_exit = 11;
  std::uint16_t num_templates = 0;
  std::uint8_t num_multi = 0, num_cannons = 0;

  static constexpr std::int32_t cell(std::int32_t x, std::int32_t y) noexcept { return x * HEIGHT_TILES + y; }
  /// Level.getBlock: x clamps into the level, rows above the top are empty, rows below repeat the last.
  constexpr std::uint8_t at(std::int32_t x, std::int32_t y) const noexcept {
    if (y < 0) return EMPTY;
    if (x < 0) x = 0;
    if (x >= length) x = length - 1;
    if (y >= HEIGHT_TILES) y = HEIGHT_TILES - 1;
    return tiles[static_cast<std::size_t>(cell(x, y))];
  }
  /// Level.setBlock: out-of-range writes are dropped.
  constexpr void set(std::int32_t x, std::int32_t y, std::uint8_t t) noexcept {
    if (x < 0 || y < 0 || x >= length || y >= HEIGHT_TILES) return;
    tiles[static_cast<std::size_t>(cell(x, y))] = t;
  }
  constexpr bool in_range(std::int32_t x, std::int32_t y) const noexcept {
    return x >= 0 && y >= 0 && x < length && y < HEIGHT_TILES;
  }
  constexpr std::int32_t template_at(std::int32_t x, std::int32_t y) const noexcept {
    for (std::uint16_t i = 0; i < num_templates; ++i)
      if (templates[i].x == x && templates[i].y == y) return i;
    return -1;
  }
  /// Level.setSpriteTemplate: replaces a template in the same cell; false when out of range or full.
  constexpr bool set_template(std::int32_t x, std::int32_t y, Kind k) noexcept {
    if (!in_range(x, y)) return false;
    const std::int32_t i = template_at(x, y);
    if (i >= 0) {
      templates[static_cast<std::size_t>(i)].kind = k;
      return true;
    }
    if (num_templates >= MAX_TEMPLATES) return false;
    templates[num_templates++] = Template{static_cast<std::int16_t>(x), static_cast<std::int8_t>(y), k};
    return true;
  }
  constexpr void add_multi(std::int32_t x, std::int32_t y, std::int32_t coins) noexcept {
    const auto c = static_cast<std::int16_t>(cell(x, y));
    for (std::uint8_t i = 0; i < num_multi; ++i)
      if (multi_cell[i] == c) {
        multi_coins[i] = static_cast<std::uint8_t>(coins);
        return;
      }
    if (num_multi >= MAX_MULTI_COIN) {
      set(x, y, Q_COIN);  // table full: an ordinary coin block (never reached by the generator's sizes)
      return;
    }
    multi_cell[num_multi] = c;
    multi_coins[num_multi++] = static_cast<std::uint8_t>(coins);
  }
  constexpr std::uint32_t count(Tile t) const noexcept {
    std::uint32_t n = 0;
    for (std::int32_t i = 0; i < length * HEIGHT_TILES; ++i) n += tiles[static_cast<std::size_t>(i)] == t ? 1U : 0U;
    return n;
  }
};

namespace detail {

class Generator {
 public:
  Generator(Level& level, const LevelConfig& c) noexcept
      : lv_(level),
        d_(c.difficulty < 0 ? 0 : c.difficulty),
        enemies_(c.enemies),
        layout_(c.seed),
        creatures_(c.seed),
        dx_(c.seed) {}

  void run() noexcept {
    odds_ = {20, 1, 2 + d_, 3 * d_, -10 + 5 * d_, 2 + 2 * d_};
    total_odds_ = 0;
    for (auto& o : odds_) {
      if (o < 0) o = 0;
      total_odds_ += o;
      o = total_odds_ - o;
    }
    std::int32_t built = build_straight(0, lv_.length, true, DEFAULT_FLOOR, INFINITE);
    // A zone never exceeds what is left, so the loop ends; the bound guards a total function.
    for (std::int32_t guard = 0; built < lv_.length - 10 && guard < 4 * MAX_LENGTH_TILES; ++guard)
      built += build_zone(built, lv_.length - built);
    const std::int32_t floor = H - 1 - next(4);  // floor of the exit line
    lv_.x_exit = lv_.length - 1;
    lv_.y_exit = floor - 1;
    for (std::int32_t x = built; x < lv_.length; ++x)
      for (std::int32_t y = floor; y < H; ++y) lv_.set(x, y, GROUND);
    lv_.set(lv_.x_exit, lv_.y_exit, EXIT);
    sort_templates();
    for (std::int32_t x = 0; x < lv_.length; ++x)
      for (std::int32_t y = 0; y < H; ++y)
        if (lv_.at(x, y) == CANNON && lv_.num_cannons < MAX_CANNONS)
          lv_.cannon_cell[lv_.num_cannons++] = static_cast<std::int16_t>(Level::cell(x, y));
  }

 private:
  static constexpr std::int32_t H = HEIGHT_TILES, DEFAULT_FLOOR = -1, ANY_HEIGHT = -1, INFINITE = 0x7fffffff;

  std::int32_t next(std::int32_t n) noexcept { return layout_.next_int(n); }
  bool next_bool() noexcept { return layout_.next_boolean(); }
  bool empty(std::int32_t x, std::int32_t y) const noexcept { return lv_.at(x, y) == EMPTY; }

  /// (int) dxRnd.nextGaussian() (LevelGenerator.addEnemy's dx).
  constexpr std::int32_t gaussian_int() noexcept { return dx_.next_gaussian_int(); }

  /// RandomCreatureGenerator.nextCreature: it always draws one of nine kinds, then replaces it by a goomba
  /// at d = 0 or by a second draw of six kinds at d = 1..2.
  Kind next_creature() noexcept {
    // RandomCreatureGenerator.kinds: g, gw, gk, gkw, rk, rkw, s, sw, gww.
    static constexpr std::array<Kind, 9> kinds = {Kind::goomba,      Kind::goomba_winged,      Kind::green_koopa,
                                                  Kind::green_koopa_winged, Kind::red_koopa, Kind::red_koopa_winged,
                                                  Kind::spiky,       Kind::spiky_winged,       Kind::wave_goomba};
    const Kind nine = kinds[static_cast<std::size_t>(creatures_.next_int(9))];
    if (d_ == 0) return Kind::goomba;
    if (d_ < 3) return kinds[static_cast<std::size_t>(creatures_.next_int(6))];
    return nine;
  }

  void add_enemy(std::int32_t x, std::int32_t y) noexcept {
    if (!enemies_) return;
    const std::int32_t dx = gaussian_int();
    lv_.set_template(x + dx, y, next_creature());
  }

  std::int32_t build_zone(std::int32_t x, std::int32_t max_length) noexcept {
    const std::int32_t t = next(total_odds_);
    std::int32_t type = 0;
    for (std::int32_t i = 0; i < 6; ++i)
      if (odds_[static_cast<std::size_t>(i)] <= t) type = i;
    std::int32_t length = 0;
    switch (type) {
      case 0: length = build_straight(x, max_length, false, DEFAULT_FLOOR, INFINITE); break;
      case 1: length = build_hill(x, true, max_length, DEFAULT_FLOOR, false); break;
      case 2: length = build_tubes(x, max_length, ANY_HEIGHT, DEFAULT_FLOOR, INFINITE); break;
      case 3: length = build_gap(x, max_length, ANY_HEIGHT, DEFAULT_FLOOR, INFINITE); break;
      case 4: length = build_cannons(x, max_length, ANY_HEIGHT, DEFAULT_FLOOR, INFINITE); break;
      default: break;  // dead ends: disabled (-lde off), nothing is built
    }
    // One enemy scan of the zone's first column, bottom-up (yy = H reads the clamped last row, as in Java).
    std::int32_t placed = 0;
    for (std::int32_t yy = H; yy > 0; --yy) {
      if (lv_.at(x, yy) == EMPTY &&
          creatures_.next_int(d_ + 1) + 1 > (d_ + 1) / 2 &&
          placed < d_ + 1 && lv_.template_at(x, yy) < 0) {
        add_enemy(x, yy);
        ++placed;
      }
    }
    return length;
  }

  std::int32_t build_straight(std::int32_t xo, std::int32_t max_length, bool safe, std::int32_t vfloor,
                              std::int32_t floor_height) noexcept {
    std::int32_t length = 0;
    if (floor_height != INFINITE) {
      length = max_length;
    } else {
      length = next(8) + 2;
      if (safe) length = 10 + next(5);
      if (length > max_length) length = max_length;
    }
    std::int32_t floor = vfloor;
    if (vfloor == DEFAULT_FLOOR) {
      floor = H - 1 - next(4);
    } else {
      layout_.next_int();
    }
    const std::int32_t y1 = floor_height != INFINITE ? floor + floor_height : H;
    for (std::int32_t x = xo; x < xo + length; ++x)
      for (std::int32_t y = floor; y < y1; ++y) lv_.set(x, y, GROUND);
    if (!safe && length > 5) decorate(xo, xo + length, floor);
    return length;
  }

  std::int32_t build_hill(std::int32_t x0, bool with_straight, std::int32_t max_length, std::int32_t vfloor,
                          bool in_gap) noexcept {
    std::int32_t length = next(10) + 10;
    if (length > max_length) length = max_length;
    std::int32_t floor = vfloor == DEFAULT_FLOOR ? H - 1 - next(4) : vfloor;
    if (with_straight)
      for (std::int32_t x = x0; x < x0 + length; ++x)
        for (std::int32_t y = floor; y < H; ++y) lv_.set(x, y, GROUND);
    std::int32_t top = floor;
    if (in_gap) floor = H;
    for (std::int32_t guard = 0; guard < H; ++guard) {
      top -= next(2) + 2;
      if (top < 0) break;
      const std::int32_t l = next(length / 2 > 0 ? length / 2 : 1) + 1;
      const std::int32_t xx0 = next(l + 1) + x0;
      const bool last = next(4) == 0;
      if (last) decorate(xx0 - 1, xx0 + l + 1, top);
      for (std::int32_t x = xx0; x < xx0 + l; ++x)
        for (std::int32_t y = top; y < floor; ++y)
          if (empty(x, y)) lv_.set(x, y, y == top ? PLATFORM : HILL);  // an occupied cell keeps its tile
      add_enemy(xx0, top - 1);
      if (last) break;
    }
    return length;
  }

  std::int32_t build_tubes(std::int32_t xo, std::int32_t max_length, std::int32_t max_height, std::int32_t vfloor,
                           std::int32_t floor_height) noexcept {
    std::int32_t max_tube_height = 0;
    std::int32_t length = next(10) + 5;
    if (length > max_length) length = max_length;
    std::int32_t floor = vfloor;
    if (vfloor == DEFAULT_FLOOR) {
      floor = H - 1 - next(4);
    } else {
      layout_.next_int();
    }
    std::int32_t x_tube = xo + 1 + next(4);
    std::int32_t tube_height = floor - next(3) - 1;  // the row of the tube's top
    if (max_height != ANY_HEIGHT && floor - tube_height > max_height) {
      if (max_height > 4) max_height = 4;
      while (floor - tube_height > max_height) ++tube_height;
    }
    if (floor_height == INFINITE) floor_height = H - floor;
    for (std::int32_t x = xo; x < xo + length; ++x) {
      if (x > x_tube + 1) {
        x_tube += 3 + next(4);
        tube_height = floor - next(2) - 2;
        if (max_height != ANY_HEIGHT)
          while (floor - tube_height > max_height - 1) ++tube_height;
        if (tube_height > max_tube_height) max_tube_height = tube_height;
      }
      if (x_tube >= xo + length - 2) x_tube += 10;
      if (x == x_tube && next(11) < d_ + 1 && enemies_) lv_.set_template(x, tube_height, Kind::piranha);
      for (std::int32_t y = 0; y < floor + floor_height; ++y) {
        if (y >= floor && y <= floor + floor_height) {
          lv_.set(x, y, GROUND);
        } else if ((x == x_tube || x == x_tube + 1) && y >= tube_height) {
          lv_.set(x, y, PIPE);
        }
      }
    }
    if (next_bool()) build_blocks(xo, xo + length, floor - max_tube_height - 2, false, 0, 0, false, false);
    return length;
  }

  std::int32_t build_gap(std::int32_t xo, std::int32_t max_length, std::int32_t max_height, std::int32_t vfloor,
                         std::int32_t floor_height) noexcept {
    const std::int32_t gs = next(5) + 2;
    const std::int32_t gl = next(d_ > 0 ? d_ : 1) + d_ > 7 ? 10 : 3;  // Java's precedence: (U + d) > 7
    std::int32_t length = gs * 2 + gl;
    if (length > max_length) length = max_length;
    bool stairs = next(3) == 0;
    if (max_height <= 5 && max_height != ANY_HEIGHT) stairs = false;
    std::int32_t floor = vfloor == DEFAULT_FLOOR ? H - 1 - next(4) : vfloor;
    if (floor_height == INFINITE) floor_height = H - floor;
    for (std::int32_t x = xo; x < xo + length; ++x) {
      if (x < xo + gs || x > xo + length - gs - 1) {
        for (std::int32_t y = 0; y < H; ++y) {
          if (y >= floor && y <= floor + floor_height) {
            lv_.set(x, y, GROUND);
          } else if (stairs) {
            if (x < xo + gs) {
              if (y >= floor - (x - xo) + 1 && y <= floor + floor_height) lv_.set(x, y, ROCK);
            } else if (y >= floor - ((xo + length) - x) + 2 && y <= floor + floor_height) {
              lv_.set(x, y, ROCK);
            }
          }
        }
      }
    }
    if (gl > 8) build_hill(xo + gs + next((gl - 4) / 2 + 1), false, 3, floor, true);
    return length;
  }

  std::int32_t build_cannons(std::int32_t xo, std::int32_t max_length, std::int32_t max_height, std::int32_t vfloor,
                             std::int32_t floor_height) noexcept {
    std::int32_t max_cannon_height = 0;
    std::int32_t length = next(10) + 2;
    if (length > max_length) length = max_length;
    std::int32_t floor = vfloor;
    if (vfloor == DEFAULT_FLOOR) {
      floor = H - 1 - next(4);
    } else {
      layout_.next_int();
    }
    if (floor_height == INFINITE) floor_height = H - floor;
    std::int32_t x_cannon = xo + 1 + next(4);
    for (std::int32_t x = xo; x < xo + length; ++x) {
      if (x > x_cannon) x_cannon += 2 + next(4);
      if (x_cannon == xo + length - 1) x_cannon += 10;
      std::int32_t cannon_height = floor - next(3) - 1;  // the row of the muzzle
      if (max_height != ANY_HEIGHT) {
        if (floor - cannon_height >= max_height) {
          if (max_height > 4) max_height = 4;
          while (floor - cannon_height > max_height) ++cannon_height;
        }
        if (cannon_height > max_cannon_height) max_cannon_height = cannon_height;
      }
      for (std::int32_t y = 0; y < H; ++y) {
        if (y >= floor && y <= floor + floor_height) {
          lv_.set(x, y, GROUND);
        } else if (x == x_cannon && y >= cannon_height && y <= floor) {
          lv_.set(x, y, y == cannon_height ? CANNON : CANNON_BODY);
        }
      }
    }
    if (next_bool()) build_blocks(xo, xo + length, floor - max_cannon_height - 2, false, 0, 0, false, false);
    return length;
  }

  void build_coins(std::int32_t x0, std::int32_t x1, std::int32_t floor, std::int32_t s, std::int32_t e) noexcept {
    if (floor - 2 < 0) return;
    if ((x1 - 1 - e) - (x0 + 1 + s) > 1)
      for (std::int32_t x = x0 + 1 + s; x < x1 - 1 - e; ++x)
        if (empty(x, floor - 2)) lv_.set(x, floor - 2, COIN);
  }

  /// LevelGenerator.buildBlocks with hidden blocks off: rows of "?" blocks and bricks from the ground up.
  bool build_blocks(std::int32_t x0, std::int32_t x1, std::int32_t floor, bool, std::int32_t s, std::int32_t e, bool,
                    bool distance) noexcept {
    bool result = false;
    --floor;
    for (std::int32_t guard = 0; floor > 0 && guard < H; ++guard) {
      if ((x1 - 1 - e) - (x0 + 1 + s) > 0) {
        for (std::int32_t x = x0 + s; x < x1 - e; ++x) {
          bool deco = false;
          if (x != x0 + 1 && x != x1 - 2 && next(3) == 0) {
            const std::int32_t r = next(6);
            if (r < 2) {
              if (empty(x, floor)) lv_.set(x, floor, Q_POWER);
            } else if (r < 4) {
              if (empty(x, floor)) lv_.set(x, floor, Q_COIN);
            } else {
              const std::int32_t coins = next(9) + 1;
              if (lv_.in_range(x, floor)) {
                lv_.set(x, floor, Q_MULTI);
                lv_.add_multi(x, floor, coins + 1);
              }
            }
            deco = true;
          } else if (next(4) == 0) {
            if (next(4) == 0) {
              if (empty(x, floor)) lv_.set(x, floor, BRICK_POWER);
            } else if (empty(x, floor)) {
              lv_.set(x, floor, BRICK_COIN);
            }
            deco = true;
          } else if (next(2) == 1) {
            if (empty(x, floor)) {
              lv_.set(x, floor, BRICK);
              deco = true;
            }
          }
          if (deco) build_coins(x0, x1, floor, s, e);
        }
        next(4);  // hb = globalRandom.nextInt(4) == 0: drawn, unused with hidden blocks off
      }
      const std::int32_t delta = distance ? 4 : next(6) + 3;
      if (delta > 4) result = true;
      floor -= delta;
      s = next(4);
      e = next(4);
    }
    next_bool();
    return result;
  }

  void decorate(std::int32_t x0, std::int32_t x1, std::int32_t floor) noexcept {
    if (floor < 1) return;
    const std::int32_t s = next(4);
    const std::int32_t e = next(4);
    const bool hb = next(d_ + 1) > 0;
    if (floor - 2 > 0 && !hb) build_coins(x0, x1, floor, s, e);
    build_blocks(x0, x1, floor, hb, s, e, false, false);
  }

  void sort_templates() noexcept {
    for (std::uint16_t i = 1; i < lv_.num_templates; ++i) {
      const Template t = lv_.templates[i];
      std::uint16_t j = i;
      while (j > 0 && (lv_.templates[j - 1U].x > t.x || (lv_.templates[j - 1U].x == t.x && lv_.templates[j - 1U].y > t.y))) {
        lv_.templates[j] = lv_.templates[j - 1U];
        --j;
      }
      lv_.templates[j] = t;
    }
  }

  Level& lv_;
  std::int32_t d_;
  bool enemies_;
  JavaRandom layout_, creatures_, dx_;  // globalRandom, creaturesRandom, dxRnd
  std::array<std::int32_t, 6> odds_{};
  std::int32_t total_odds_ = 1;
};

}  // namespace detail

/// Generates the level of config c into out (which is overwritten completely). Same config, same bytes.
inline void generate_level(Level& out, const LevelConfig& c) noexcept {
  out = Level{};
  out.length = c.length < 32 ? 32 : (c.length > MAX_LENGTH_TILES ? MAX_LENGTH_TILES : c.length);
  detail::Generator g(out, c);
  g.run();
}

/// A flat, empty level (MarioAI -lf on with every zone, coin, block and enemy switched off): ground from
/// floor_row down, exit at the last column. The research notes' section 7 invariants use floor_row 12.
inline void flat_level(Level& out, std::int32_t floor_row = 12, std::int32_t length = MAX_LENGTH_TILES) noexcept {
  out = Level{};
  out.length = length < 32 ? 32 : (length > MAX_LENGTH_TILES ? MAX_LENGTH_TILES : length);
  for (std::int32_t x = 0; x < out.length; ++x)
    for (std::int32_t y = floor_row; y < HEIGHT_TILES; ++y) out.set(x, y, GROUND);
  out.x_exit = out.length - 1;
  out.y_exit = floor_row - 1;
  out.set(out.x_exit, out.y_exit, EXIT);
}

}  // namespace chatrl::domains::mario
