// SPDX-License-Identifier: MIT
// Tests for domains/include/chatrl/domains/mario/demonstrators.hpp: the scripted stand-in for the paper's
// human player is reproducible, clears a flat level, and plays the learning level (seed 0, difficulty 0) near
// the paper's 1,876-point human (section 5.1) over the paper's 20 demonstration episodes.
#include "chatrl/domains/mario/agent.hpp"
#include "chatrl/domains/mario/demonstrators.hpp"

#include <catch2/catch.hpp>

#include <memory>

namespace mario = chatrl::domains::mario;

TEST_CASE("mario demonstrators: the scripted player is reproducible and clears a flat level", "[mario]") {
  auto level = std::make_unique<mario::Level>();
  auto env = std::make_unique<mario::Env<mario::Px>>();
  mario::flat_level(*level);
  mario::ScriptedPlayer a(3), b(3);
  const auto ra = mario::run_scripted_episode(*env, *level, a);
  const auto rb = mario::run_scripted_episode(*env, *level, b);
  CHECK(ra.status == mario::Status::win);
  CHECK(ra.score == rb.score);
  CHECK(ra.ticks == rb.ticks);
  CHECK(ra.ticks < 450);  // it runs: RIGHT+SPEED alone wins at tick 382
}

// The learning level is MarioAI's level 0 (JavaRandom): the scripted player wins every episode there with about
// 2,165 points, 15.4 % above the paper's human (1,876 on the paper's level, which the paper does not name). It was
// calibrated to 1,876 on the earlier Pcg32 level 0 (1,733 there) and not retuned: a slip rate of 3-15 % changes
// its mean by under 10 points on this level (domains/mario/README.md).
TEST_CASE("mario demonstrators: 20 episodes on the learning level win, within 20 % of the paper's 1,876 points "
          "(a regression pin on the measured 2,165.4)",
          "[mario]") {
  auto level = std::make_unique<mario::Level>();
  auto env = std::make_unique<mario::Env<mario::Px>>();
  mario::generate_level(*level, {0, 0, mario::MAX_LENGTH_TILES, true});
  mario::ScriptedPlayer player(1);
  double sum = 0;
  int wins = 0;
  for (int e = 0; e < 20; ++e) {
    const auto r = mario::run_scripted_episode(*env, *level, player);
    sum += r.score;
    wins += r.status == mario::Status::win;
  }
  const double mean = sum / 20;
  CAPTURE(mean, wins);
  CHECK(mean >= 0.80 * 1876);  // the paper's level is not named: the human's score is a band, not a value
  CHECK(mean <= 1.20 * 1876);
  CHECK(mean == Approx(2165.4).margin(0.05));  // the measured value: a change to the player or the level shows
  CHECK(wins == 20);
}

TEST_CASE("mario agent: PPR with phi = 1 and a confident model replays the model's actions", "[mario]") {
  using P = chatrl::Probability;
  auto level = std::make_unique<mario::Level>();
  auto env = std::make_unique<mario::Env<mario::Px>>();
  mario::flat_level(*level);
  // A model that always says RIGHT+SPEED with confidence 1: on a flat level that wins at tick 382.
  const chatrl::confidence::StumpModel<P, mario::NUM_FEATURES, mario::NUM_ACTIONS, 0> model(
      chatrl::Q16_16::from_int(100), mario::ACTION_RIGHT_SPEED, P::one(), mario::ACTION_RIGHT_SPEED, P::one());
  using Sel = chatrl::PprSelector<decltype(model), P>;
  chatrl::Pcg32 rng(1, 1);
  auto agent = std::make_unique<mario::Agent<chatrl::Q16_16, 1024, Sel>>(
      mario::default_params<chatrl::Q16_16>(), Sel({P::one(), P::one(), P::from_ratio(9, 10), 0, P::from_ratio(1, 10)}, model),
      rng);
  const auto r = mario::run_episode(*env, *level, *agent);
  CHECK(r.status == mario::Status::win);
  CHECK(r.ticks == 382);
  CHECK(agent->counts().model == agent->counts().total());
  const auto g = mario::run_greedy_episode(*env, *level, *agent);  // Q learned from 382 ticks of positive rewards
  CHECK(g.distance_px > 0);
}
