// SPDX-License-Identifier: MIT
// small_memory.hpp: issue 22 item 4's small-memory configurations and the loop their demos share
// (mountain_car_small_demo.cpp, cartpole_small_demo.cpp). A small agent is its domain's agent (same tilings, widths,
// parameters, exploration) with the weight table cut from 4,096 to SMALL_MEMORY = 1,024 weights per action (the
// tile hash masks into the smaller power of two, so more tiles share a weight) and the trace list cut to what its
// lambda keeps live. Static RAM falls under 24 KiB, so a program fits a 32 KiB part with an 8 KiB stack (the
// gd32vf103 board example links both). Their demos run learn_loop.hpp's loop, as the default demos do, so the two
// curves compare line by line (port/README.md "Small-memory configurations").
#pragma once

#include "learn_loop.hpp"

#include <chatrl/agent.hpp>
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

}  // namespace chatrl::demos
