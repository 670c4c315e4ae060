// SPDX-License-Identifier: MIT
// small_memory.hpp: issue 22 item 4's small-memory configurations and the loop their demos share
// (mountain_car_small_demo.cpp, cartpole_small_demo.cpp). A small agent is its domain's agent (same tilings, widths,
// parameters, exploration) with the weight table cut from 4,096 to SMALL_MEMORY = 1,024 weights per action (the
// tile hash masks into the smaller power of two, so more tiles share a weight) and the trace list cut to what its
// lambda keeps live. Static RAM falls under 24 KiB, so a program fits a 32 KiB part with an 8 KiB stack (the
// gd32vf103 board example links both). The loop prints what the default demos print, so the two curves compare
// line by line (port/README.md "Small-memory configurations").
#pragma once

#include <chatrl/agent.hpp>
#include <chatrl/episode.hpp>
#include <chatrl/port/io.hpp>
#include <chatrl/rng.hpp>
#include <chatrl/tile_coding.hpp>

#include <cstddef>
#include <cstdint>

namespace chatrl::demos {

inline constexpr std::size_t SMALL_MEMORY = 1024;

/// A domain's CMAC spec with the weight table cut to SMALL_MEMORY per action.
template <class Cmac>
struct SmallCmac : Cmac {
  static constexpr std::size_t MEMORY = SMALL_MEMORY;
};

/// A domain's agent spec over SmallCmac<Cmac>, its trace list cut to TraceCapacity.
template <class Spec, class Cmac, std::size_t TraceCapacity>
struct SmallSpec : Spec {
  using Coder = TileCoder<SmallCmac<Cmac>>;
  static constexpr std::size_t TRACE_CAPACITY = TraceCapacity;
};

/// Learns `episodes` episodes and prints, as the default demos do, "episode E steps S weights W" per episode and a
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
