// SPDX-License-Identifier: MIT
// mountain_car_small_demo.cpp: mountain_car_demo.cpp (same seed, 200 episodes, 8 tilings, Sutton & Barto's
// one-step SARSA) on 1,024 weights per action instead of 4,096 (small_memory.hpp). lambda = 0 reads no trace
// beyond one state's 8 tiles, so the trace list holds 8. RAM: 12 KiB of weights, 6 KiB of trace index.
#include <chatrl/domains/mountain_car/spec.hpp>

#include "small_memory.hpp"

namespace {

namespace mc = chatrl::domains::mountain_car;
using Spec = chatrl::demos::SmallSpec<mc::AgentSpec<chatrl::Q16_16>, mc::CmacSpec, mc::CmacSpec::NUM_TILINGS>;
using SmallAgent = chatrl::Agent<Spec>;

chatrl::Pcg32 rng(20170519);  // mountain_car_demo.cpp's seed: the curves compare line by line
SmallAgent agent(mc::default_params<chatrl::Q16_16>(), chatrl::EpsilonGreedy<SmallAgent::Unit>({}), rng);

}  // namespace

int main() {
  mc::MountainCar<mc::FixedState> car;
  chatrl::demos::learn_and_print(car, agent, rng, 200, mc::MAX_EPISODE_STEPS);
  return 0;
}
