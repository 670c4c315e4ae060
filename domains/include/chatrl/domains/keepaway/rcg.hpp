// SPDX-License-Identifier: MIT
// keepaway/rcg.hpp: what the soccer server's game log (.rcg, text version 5) says of each player beyond its
// position: the state flags and the cumulative command counters of its show line. The server sets flag 0x2 when a
// player's kick command was processed in the step that produced the cycle, adds 0x4 when that kick did not reach
// the ball, and counts kicks that reached the ball, dashes and turns since the player connected (rcssserver
// Player::kick / dash / turn, the data README's ".rcg" section). ShowCounters is the observer of
// Game::cycle(brain, observer) that keeps them; a host writer formats them with the world into show lines.
// Not kept: the collision flags 0x400 / 0x800 (Sim::collide keeps no record, and adding one would cost the
// default path instructions), stamina (never limits here) and the neck (chatrl's players do not turn it).
#pragma once

#include "chatrl/domains/keepaway/sim.hpp"
#include "chatrl/domains/keepaway/state.hpp"

#include <array>
#include <cstdint>

namespace chatrl::domains::keepaway {

/// The state flags of a show line (rcssserver types.h).
enum RcgFlag : std::uint32_t { RCG_ACTIVE = 0x1, RCG_KICK = 0x2, RCG_KICK_FAULT = 0x4 };

/// One player's part of a show line beyond the kinematics.
struct RcgCounters {
  std::uint32_t flags = RCG_ACTIVE;
  std::uint32_t kicks = 0, dashes = 0, turns = 0;  ///< kicks that reached the ball, accepted dashes and turns
};

/// Game::cycle observer: the flags and counters of every player after each cycle.
template <class S, class T = Team3v2>
class ShowCounters {
  static constexpr std::size_t NUM_PLAYERS = static_cast<std::size_t>(T::NUM_PLAYERS);

 public:
  void cycle(const World<S, T>& before, const Commands<S, T>& cmds, const World<S, T>&, EndCause) noexcept {
    for (std::size_t i = 0; i < NUM_PLAYERS; ++i) {
      RcgCounters& c = counters_[i];
      c.flags = RCG_ACTIVE;
      switch (cmds[i].type) {
        case CommandType::none: break;
        case CommandType::dash: ++c.dashes; break;
        case CommandType::turn: ++c.turns; break;
        case CommandType::kick: {
          // Sim::apply_commands' test on the pre-move positions: a kick out of reach is ignored.
          const Body<S>& p = before.players[i];
          c.flags |= RCG_KICK;
          if (kick_effectiveness(p.pos, p.angle, before.ball.pos) > S{}) {
            ++c.kicks;
          } else {
            c.flags |= RCG_KICK_FAULT;
          }
          break;
        }
      }
    }
  }
  const std::array<RcgCounters, NUM_PLAYERS>& counters() const noexcept { return counters_; }

 private:
  std::array<RcgCounters, NUM_PLAYERS> counters_{};
};

}  // namespace chatrl::domains::keepaway
