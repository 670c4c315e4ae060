// SPDX-License-Identifier: MIT
// cartpole_demo.cpp: the Cartpole MCU demo (issue 18). The fixed-point agent of chatrl/domains/cartpole/spec.hpp
// (SARSA(lambda) over a 16-tiling CMAC on x, x_dot, theta, theta_dot; Q16.16 weights, Q8.24 cart) learns
// NUM_EPISODES episodes with no prior from seed SEED (one Pcg32 on cartpole::STREAM draws the starts and the
// agent's choices, as `chat-bench learn --domain cartpole` does), and each episode prints one line of integers:
// episode, steps, and the FNV-1a checksum of the raw weight table; then a final line with the generator's state.
// The host build prints the same bytes, which the mcu:<cpu>:cartpole-demo tests require. RAM: the agent (32 KiB of
// weights, 20 KiB of traces) is a static object; nothing allocates. Cost: 0.4 s of QEMU wall time per run on either
// CPU (150 episodes, 25,801 steps).
#include <chatrl/domains/cartpole/spec.hpp>
#include <chatrl/rng.hpp>

#include <cstdint>

#include "learn_loop.hpp"

namespace {

namespace cp = chatrl::domains::cartpole;

constexpr std::uint64_t SEED = 20170519;  // any fixed value; the output is compared, not judged
constexpr std::uint32_t NUM_EPISODES = 150;

chatrl::Pcg32 rng(SEED, cp::STREAM);  // drives the starts and the agent's choices
// Static storage: 53 KiB would not fit on a small MCU stack.
cp::FixedAgent agent = cp::make_agent<chatrl::Q16_16>(rng);

}  // namespace

int main() {
  cp::CartPole<cp::State> env;
  chatrl::demos::learn_and_print(env, agent, rng, NUM_EPISODES, cp::MAX_EPISODE_STEPS);
  return 0;
}
