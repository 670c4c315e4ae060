// SPDX-License-Identifier: MIT
// The committed Cartpole headers (port/demos/models/cartpole_{mlp,gphat}.hpp, fitted on the PD demonstration
// tests/models/data/cartpole_pd.csv) in closed loop: each model alone drives the Q8.24 cart for 20 episodes from
// Pcg32(1, cartpole::STREAM) starts, taking its action whatever its confidence. The int8 MLP of cartpole-chat-demo
// balances every episode for 500 steps; the GPHAT of the same rows (94.3 % of the rows fitted) does not: a fitted
// classifier is not a controller, and domains/cartpole/README.md quotes these numbers. Exact (integer path, fixed
// seed), so the tolerances below are margins for a regenerated header, not noise.
#include <catch2/catch.hpp>

#include "models/cartpole_gphat.hpp"
#include "models/cartpole_mlp.hpp"

#include <chatrl/domains/cartpole/cartpole.hpp>
#include <chatrl/domains/cartpole/demonstrators.hpp>
#include <chatrl/fixed.hpp>
#include <chatrl/rng.hpp>

#include <array>
#include <cstddef>
#include <cstdint>

namespace {

namespace cp = chatrl::domains::cartpole;

struct ClosedLoop {
  double mean_steps = 0;
  double confident = 0;         ///< share of steps at or above the header's threshold
  double agrees_with_pd = 0;    ///< share of steps where it takes the noiseless PD action
};

template <class Model>
ClosedLoop closed_loop(const Model& model, std::int32_t threshold_raw) {
  chatrl::Pcg32 rng(1, cp::STREAM);
  cp::CartPole<cp::State> env;
  const cp::LinearController<cp::State> pd(cp::Demonstrator::pd);
  const auto threshold = Model::Confidence::from_raw(threshold_raw);
  std::uint64_t steps = 0, confident = 0, agree = 0;
  constexpr int EPISODES = 20;
  for (int e = 0; e < EPISODES; ++e) {
    env.reset(rng);
    while (env.steps() < cp::MAX_EPISODE_STEPS) {
      const auto obs = env.observation();
      const auto p = model.predict(obs);
      if (!(p.confidence < threshold)) ++confident;
      if (p.action == pd.decide(obs)) ++agree;
      ++steps;
      if (env.step(p.action)) break;
    }
  }
  const auto n = static_cast<double>(steps);
  return {n / EPISODES, static_cast<double>(confident) / n, static_cast<double>(agree) / n};
}

}  // namespace

TEST_CASE("golden: cartpole_mlp alone balances the pole for 500 steps", "[models][cartpole]") {
  namespace m = chatrl::models::cartpole_mlp;
  const ClosedLoop r = closed_loop(m::model, m::info.threshold_raw);
  CAPTURE(r.mean_steps, r.confident, r.agrees_with_pd);
  CHECK(r.mean_steps == 500.0);
  CHECK(r.confident > 0.95);
  CHECK(r.agrees_with_pd > 0.9);
}

TEST_CASE("golden: cartpole_gphat alone drops the pole: a classifier of the rows, not a controller",
          "[models][cartpole]") {
  namespace m = chatrl::models::cartpole_gphat;
  const ClosedLoop r = closed_loop(m::model, m::info.threshold_raw);
  CAPTURE(r.mean_steps, r.confident, r.agrees_with_pd);
  CHECK(r.mean_steps < 250.0);
  CHECK(r.agrees_with_pd > 0.8);
}
