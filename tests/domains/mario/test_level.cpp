// SPDX-License-Identifier: MIT
// Tests for domains/include/chatrl/domains/mario/level.hpp: determinism of the generator and its statistics
// against the MarioAI 0.1.9 measurements of the research notes (section 5 table, 100 seeds; the notes ask
// for agreement within about 15 %, the bounds below are wider than that only where noted).
#include "chatrl/domains/mario/level.hpp"

#include <catch2/catch.hpp>

#include <memory>

namespace mario = chatrl::domains::mario;

namespace {

struct Stats {
  double gaps = 0, gap_cols = 0, pipes = 0, coins = 0, enemies = 0, piranhas = 0, cannons = 0;
  bool only_goombas = true;
};

bool open_column(const mario::Level& lv, int x) {
  for (int y = 0; y < mario::HEIGHT_TILES; ++y) {
    const auto t = lv.at(x, y);
    if (t != mario::EMPTY && t != mario::COIN && t != mario::HILL && t != mario::PLATFORM) return false;
  }
  return true;
}

Stats stats(int difficulty, int seeds) {
  Stats s;
  auto lv = std::make_unique<mario::Level>();
  for (int seed = 0; seed < seeds; ++seed) {
    mario::generate_level(*lv, {static_cast<std::uint64_t>(seed), difficulty, 256, true});
    for (int x = 0; x < lv->length; ++x) {
      if (open_column(*lv, x)) {
        s.gap_cols += 1;
        if (x == 0 || !open_column(*lv, x - 1)) s.gaps += 1;
      }
      for (int y = 1; y < mario::HEIGHT_TILES; ++y)
        if (lv->at(x, y) == mario::PIPE && lv->at(x, y - 1) != mario::PIPE && (x == 0 || lv->at(x - 1, y) != mario::PIPE)) {
          s.pipes += 1;
          break;
        }
    }
    s.coins += lv->count(mario::COIN);
    s.cannons += lv->count(mario::CANNON);
    for (std::size_t i = 0; i < lv->num_templates; ++i) {
      const auto k = lv->templates[i].kind;
      if (k == mario::Kind::piranha) {
        s.piranhas += 1;
      } else {
        s.enemies += 1;
        if (k != mario::Kind::goomba) s.only_goombas = false;
      }
    }
  }
  s.gaps /= seeds; s.gap_cols /= seeds; s.pipes /= seeds; s.coins /= seeds;
  s.enemies /= seeds; s.piranhas /= seeds; s.cannons /= seeds;
  return s;
}

}  // namespace

TEST_CASE("mario level: the same config gives byte-identical levels, another seed another level", "[mario]") {
  auto a = std::make_unique<mario::Level>(), b = std::make_unique<mario::Level>();
  for (int d : {0, 1, 3, 5}) {
    CAPTURE(d);
    mario::generate_level(*a, {42, d, 256, true});
    mario::generate_level(*b, {42, d, 256, true});
    CHECK(a->tiles == b->tiles);
    CHECK(a->num_templates == b->num_templates);
    for (std::size_t i = 0; i < a->num_templates; ++i) {
      CHECK(a->templates[i].x == b->templates[i].x);
      CHECK(a->templates[i].kind == b->templates[i].kind);
    }
    mario::generate_level(*b, {43, d, 256, true});
    CHECK(a->tiles != b->tiles);
  }
}

TEST_CASE("mario level: difficulty 0 statistics match MarioAI (100 seeds)", "[mario]") {
  const Stats s = stats(0, 100);
  CHECK(s.gaps == 0);
  CHECK(s.pipes == Approx(5.1).epsilon(0.15));     // MarioAI 5.1
  CHECK(s.coins > 100);                            // MarioAI 143; notes: 100-180
  CHECK(s.coins < 180);
  CHECK(s.enemies == Approx(42).epsilon(0.15));    // MarioAI 42
  CHECK(s.only_goombas);
  CHECK(s.piranhas < 1.0);                         // MarioAI 0.44
  CHECK(s.cannons == 0);
}

TEST_CASE("mario level: difficulty 1 gaps are 3 tiles wide, difficulty 3 adds cannons", "[mario]") {
  const Stats s1 = stats(1, 100);
  CHECK(s1.gaps == Approx(3.8).epsilon(0.15));     // MarioAI 3.8 gaps per level, all 3 wide
  CHECK(s1.gap_cols == Approx(3 * s1.gaps).epsilon(0.02));
  CHECK(s1.enemies == Approx(80).epsilon(0.15));   // MarioAI 80
  CHECK_FALSE(s1.only_goombas);
  const Stats s3 = stats(3, 100);
  CHECK(s3.cannons > 2);                           // MarioAI 5.0 cannons
}

TEST_CASE("mario level: JavaRandom is java.util.Random and level seed 0 is MarioAI's level 0", "[mario]") {
  chatrl::JavaRandom r(0);
  CHECK(r.next_int() == -1155484576);  // new java.util.Random(0).nextInt()
  auto lv = std::make_unique<mario::Level>();
  mario::generate_level(*lv, {0, 0, 256, true});
  // Research notes 4.2 [M]: MarioAI's seed-0 level holds 285 coins (tiles, coin blocks and multi-coin contents).
  std::uint32_t coins = lv->count(mario::COIN) + lv->count(mario::Q_COIN) + lv->count(mario::BRICK_COIN);
  for (std::size_t i = 0; i < lv->num_multi; ++i) coins += lv->multi_coins[i] - 1U;  // Java counts N, N + 1 come out
  CHECK(coins == 285);
  CHECK(lv->count(mario::COIN) == 169);
}

TEST_CASE("mario level: difficulty 0 and 1 statistics equal the notes' MarioAI table (100 seeds)", "[mario]") {
  // Notes section 5 [M]: d = 0: 5.1 pipes, 143 coin tiles, 0.44 piranhas; d = 1: 3.8 gaps, 5.9 pipes, 92 coins.
  const Stats s0 = stats(0, 100);
  CHECK(s0.pipes == Approx(5.10).margin(0.005));
  CHECK(s0.coins == Approx(142.9).margin(0.05));
  CHECK(s0.piranhas == Approx(0.44).margin(0.005));
  const Stats s1 = stats(1, 100);
  CHECK(s1.gaps == Approx(3.84).margin(0.005));
  CHECK(s1.pipes == Approx(5.91).margin(0.005));
  CHECK(s1.coins == Approx(92.3).margin(0.05));
}

TEST_CASE("mario level: a flat level is ground from row 12 with the exit above the last column", "[mario]") {
  auto lv = std::make_unique<mario::Level>();
  mario::flat_level(*lv, 12);
  CHECK(lv->at(0, 12) == mario::GROUND);
  CHECK(lv->at(255, 14) == mario::GROUND);
  CHECK(lv->at(100, 11) == mario::EMPTY);
  CHECK(lv->x_exit == 255);
  CHECK(lv->y_exit == 11);
  CHECK(lv->num_templates == 0);
}
