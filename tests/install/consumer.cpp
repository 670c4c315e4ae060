// SPDX-License-Identifier: MIT
// The smallest user program: a fixed-point Mountain Car agent learning one episode from an installed chatrl.
#include <chatrl/domains/mountain_car/spec.hpp>

#include <cstdio>
#include <memory>

int main() {
  namespace mc = chatrl::domains::mountain_car;
  chatrl::Pcg32 rng(1, 0);
  auto agent = std::make_unique<mc::FixedAgent>(mc::default_params<chatrl::Q16_16>(),
                                                chatrl::EpsilonGreedy<mc::FixedAgent::Unit>({}), rng);
  mc::MountainCar<mc::FixedState> car;
  car.reset(rng);
  const auto steps = chatrl::run_episode(car, *agent, mc::MAX_EPISODE_STEPS).decisions;
  std::printf("steps %u\n", steps);
  return steps > 0 ? 0 : 1;
}
