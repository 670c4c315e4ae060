// SPDX-License-Identifier: MIT
// cartpole_small_demo.cpp: cartpole_demo.cpp (same seed and stream, 150 episodes, 16 tilings, SARSA(0.8), epsilon
// 0.05) on 1,024 weights per action instead of 4,096 (small_memory.hpp). lambda 0.8 keeps about 20 steps x 16
// tiles live (domains/cartpole/spec.hpp), so the trace list holds 256 instead of 512. RAM: 8 KiB of weights.
#include <chatrl/domains/cartpole/spec.hpp>

#include "small_memory.hpp"

namespace {

namespace cp = chatrl::domains::cartpole;
using Spec = chatrl::demos::SmallSpec<cp::AgentSpec<chatrl::Q16_16>, cp::CmacSpec, 256>;
using SmallAgent = chatrl::Agent<Spec>;

chatrl::Pcg32 rng(20170519, cp::STREAM);  // cartpole_demo.cpp's seed and stream
SmallAgent agent(cp::default_params<chatrl::Q16_16>(),
                 chatrl::EpsilonGreedy<SmallAgent::Unit>(cp::default_epsilon<chatrl::Q16_16>()), rng);

}  // namespace

int main() {
  cp::CartPole<cp::State> env;
  chatrl::demos::learn_and_print(env, agent, rng, 150, cp::MAX_EPISODE_STEPS);
  return 0;
}
