// SPDX-License-Identifier: MIT
// The smallest user program: a fixed-point Mountain Car agent learning one episode from an installed chatrl.
#include <chatrl/domains/mountain_car/agent.hpp>

#include <cstdio>
#include <memory>

int main() {
  namespace mc = chatrl::domains::mountain_car;
  auto agent = std::make_unique<mc::FixedAgent>();
  mc::MountainCar<chatrl::Fixed<std::int32_t, 24>> car;
  chatrl::Pcg32 rng(1, 0);
  car.reset(rng);
  const auto steps = agent->run_episode(car, rng);
  std::printf("steps %u\n", steps);
  return steps > 0 ? 0 : 1;
}
