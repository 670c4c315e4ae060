// SPDX-License-Identifier: MIT
// Tests for domains/include/chatrl/domains/mario/{agent,policies,render}.hpp: determinism of episodes (same
// seeds, same trajectory), the Q-learner's first steps, and the renderer's bounds. Learning curves and
// policy statistics are measured by chat-bench (see domains/mario/README.md), not here.
#include "chatrl/domains/mario/agent.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <memory>

#include "chatrl/domains/mario/render.hpp"

namespace mario = chatrl::domains::mario;
using mario::Px;

TEST_CASE("mario agent: same seeds give identical episodes, the learner changes its table", "[mario]") {
  auto lv = std::make_unique<mario::Level>();
  mario::generate_level(*lv, {0, 0, 256, true});
  using A = mario::Agent<chatrl::Q16_16, 1024>;
  chatrl::Pcg32 ra(3, 1), rb(3, 1);
  const auto p = mario::default_params<chatrl::Q16_16>();
  auto a = std::make_unique<A>(p, mario::default_selector<chatrl::Q16_16>(), ra);
  auto b = std::make_unique<A>(p, mario::default_selector<chatrl::Q16_16>(), rb);
  auto env = std::make_unique<mario::Env<Px>>();
  for (int e = 0; e < 3; ++e) {
    const auto x = mario::run_episode(*env, *lv, *a);
    const auto y = mario::run_episode(*env, *lv, *b);
    CHECK(x.score == y.score);
    CHECK(x.ticks == y.ticks);
    CHECK(x.distance_px == y.distance_px);
  }
  CHECK(a->learner().q().table() == b->learner().q().table());
  bool nonzero = false;
  for (const auto& row : a->learner().q().table())
    for (auto w : row) nonzero = nonzero || w.raw() != 0;
  CHECK(nonzero);
  static_assert(mario::RAM_BYTES<chatrl::Q16_16, 1024> == 12 * 1024 * 4, "12 actions x 1024 entries x Q16.16");
}

TEST_CASE("mario policies: the forward jumper is deterministic and clears a flat level", "[mario]") {
  auto lv = std::make_unique<mario::Level>();
  mario::flat_level(*lv, 12);
  mario::Env<Px> env;
  chatrl::Pcg32 rng(1, 2);
  const auto r = mario::run_policy_episode(env, *lv, mario::Policy::forward_jumper, rng);
  CHECK(r.status == mario::Status::win);
  CHECK(r.score == 1024);
}

TEST_CASE("mario policies: the benchmark forward jumper on level seed 0 repeats MarioAI's run", "[mario]") {
  // Research notes 4.2 [M]: on seed 0, d = 0, ForwardJumpingAgent wins at tick 509 with W = 8426, B = 2253,
  // 75 coins and 15 kills (score = B + 1).
  auto lv = std::make_unique<mario::Level>();
  mario::generate_level(*lv, {0, 0, 256, true});
  auto env = std::make_unique<mario::Env<Px>>();
  chatrl::Pcg32 rng(1, 2);
  const auto r = mario::run_policy_episode(*env, *lv, mario::Policy::forward_jumper_run, rng);
  CHECK(r.status == mario::Status::win);
  CHECK(r.ticks == 509);
  CHECK(r.fitness == 8426);
  CHECK(r.score == 2254);
  CHECK(r.coins == 75);
  CHECK(r.kills == 15);
}

TEST_CASE("mario render: a frame has 15 rows of 21 tiles, Mario, and never overruns", "[mario]") {
  auto lv = std::make_unique<mario::Level>();
  mario::generate_level(*lv, {7, 1, 256, true});
  auto e = std::make_unique<mario::Engine<Px>>();
  e->reset(*lv);
  for (int t = 0; t < 40; ++t) e->tick();
  std::array<char, mario::RENDER_BUFFER_BYTES> buf{};
  const std::size_t n = mario::render(*e, buf.data(), buf.size());
  CHECK(n < buf.size());
  CHECK(std::strchr(buf.data(), 'M') != nullptr);
  std::size_t lines = 0;
  for (std::size_t i = 0; i < n; ++i) lines += buf[i] == '\n' ? 1U : 0U;
  CHECK(lines == 16);
  CHECK(buf[static_cast<std::size_t>(mario::RENDER_COLS)] == '\n');
  std::array<char, 10> tiny{};
  CHECK(mario::render(*e, tiny.data(), tiny.size()) == tiny.size());
}
