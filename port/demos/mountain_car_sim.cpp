// SPDX-License-Identifier: MIT
// mountain_car_sim.cpp: the Mountain Car simulator alone (Q8.24 state, fixed-point cosine), driven by the
// energy-pumping rule "push the way the car moves" instead of a learner. Prints per episode the steps and the
// raw final state, so the host-vs-MCU diff checks the domain on its own, and its size minus chatrl-hello's is
// the simulator's flash/RAM in the size report. Twenty episodes from a fixed seed; no heap.
#include <chatrl/domains/mountain_car/mountain_car.hpp>
#include <chatrl/fixed.hpp>
#include <chatrl/port/io.hpp>
#include <chatrl/rng.hpp>

#include <cstdint>

namespace {

namespace mc = chatrl::domains::mountain_car;
using State = chatrl::Fixed<std::int32_t, 24>;

constexpr std::uint64_t SEED = 7;
constexpr std::uint32_t NUM_EPISODES = 20;
constexpr std::uint32_t MAX_STEPS = 1000;

}  // namespace

int main() {
  chatrl::Pcg32 rng(SEED);
  mc::MountainCar<State> car;
  for (std::uint32_t episode = 1; episode <= NUM_EPISODES; ++episode) {
    car.reset(rng);
    const State start = car.position();
    while (car.steps() < MAX_STEPS) {
      const std::size_t action = car.velocity() < State{} ? 0 : 2;  // reverse or forward
      if (car.step(action)) break;
    }
    chatrl::port::Line{}
        .text("episode ")
        .uint(episode)
        .text(" start_raw ")
        .sint(start.raw())
        .text(" steps ")
        .uint(car.steps())
        .text(" position_raw ")
        .sint(car.position().raw())
        .text(" velocity_raw ")
        .sint(car.velocity().raw())
        .end();
  }
  return 0;
}
