// SPDX-License-Identifier: MIT
// mountain_car_demo.cpp: the Mountain Car MCU demo (issue 3). The fixed-point agent of
// chatrl/domains/mountain_car/spec.hpp (8x8x8 CMAC, SARSA, Q16.16 weights, Q8.24 state) learns NUM_EPISODES
// episodes from seed SEED, and each episode prints one line of integers: episode, steps, and the FNV-1a
// checksum of the raw weight table; then a final line. The host build prints the same bytes, which the
// mcu:<cpu>:mountain-car-demo tests require. RAM: the agent (48 KiB of weights plus traces) is a static object;
// nothing allocates. Cost: 0.25 s of QEMU wall time per run on either CPU (200 episodes, about 34500 steps).
#include <chatrl/checksum.hpp>
#include <chatrl/domains/mountain_car/spec.hpp>
#include <chatrl/rng.hpp>

#include <cstdint>

#include "learn_loop.hpp"

namespace {

namespace mc = chatrl::domains::mountain_car;

constexpr std::uint64_t SEED = 20170519;  // any fixed value; the output is compared, not judged
constexpr std::uint32_t NUM_EPISODES = 200;

chatrl::Pcg32 rng(SEED);  // drives the starts and the agent's choices
// Static storage: 48 KiB would not fit on a small MCU stack.
mc::FixedAgent agent(mc::default_params<chatrl::Q16_16>(), chatrl::EpsilonGreedy<mc::FixedAgent::Unit>({}), rng);

}  // namespace

int main() {
  mc::MountainCar<mc::FixedState> car;
  chatrl::demos::learn_and_print(car, agent, rng, NUM_EPISODES, mc::MAX_EPISODE_STEPS);
  return 0;
}
