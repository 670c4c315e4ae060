// SPDX-License-Identifier: MIT
// learn_loop.hpp: the loop the learning demos share (mountain_car_demo.cpp, cartpole_demo.cpp and their
// small-memory twins): learn episode by episode from one generator and print one line of integers per episode,
// then a final line. The mcu:<cpu>:<program> tests compare these lines with the host's, byte for byte.
#pragma once

#include <chatrl/episode.hpp>
#include <chatrl/port/io.hpp>
#include <chatrl/rng.hpp>

#include <cstdint>

namespace chatrl::demos {

/// Learns `episodes` episodes (each from env.reset(rng)) and prints "episode E steps S weights W" per episode and a
/// final line with the total, the weight checksum and the generator's state.
template <class Env, class AgentT>
void learn_and_print(Env& env, AgentT& agent, Pcg32& rng, std::uint32_t episodes, std::uint32_t max_steps) noexcept {
  std::uint64_t total_steps = 0;
  for (std::uint32_t episode = 1; episode <= episodes; ++episode) {
    env.reset(rng);
    const std::uint32_t steps = run_episode(env, agent, max_steps).decisions;
    total_steps += steps;
    port::Line{}
        .text("episode ")
        .uint(episode)
        .text(" steps ")
        .uint(steps)
        .text(" weights ")
        .uint(agent.checksum())
        .end();
  }
  port::Line{}
      .text("final episodes ")
      .uint(episodes)
      .text(" total_steps ")
      .uint(total_steps)
      .text(" weights ")
      .uint(agent.checksum())
      .text(" rng ")
      .uint(rng.state())
      .end();
}

}  // namespace chatrl::demos
