// SPDX-License-Identifier: MIT
// keepaway_demo.hpp: the episode loop and output of the Keepaway learning demos (keepaway-demo, 3v2;
// keepaway-4v3-demo): `episodes` episodes of `game` with `keepers` learning, one line of integers per episode (its
// .kwy fields, episode, start and end cycle, duration; cause 1 = out, 2 = taken; the keepers' decisions so far and
// the FNV-1a checksum of keeper 0's raw weight table), then a final line with the total cycles and the other
// keepers' checksums (q1 .. q(N-1)). Integers only, so host and QEMU output can be compared byte for byte.
#pragma once

#include <chatrl/checksum.hpp>
#include <chatrl/domains/keepaway/players.hpp>
#include <chatrl/port/io.hpp>

#include <cstddef>
#include <cstdint>

namespace chatrl::demos {

template <class Game, class Keepers>
int run_keepaway_demo(Game& game, Keepers& keepers, std::uint32_t episodes) {
  namespace ka = chatrl::domains::keepaway;
  std::int64_t total_cycles = 0;
  for (std::uint32_t e = 1; e <= episodes; ++e) {
    const ka::EpisodeRecord r = game.episode(keepers);
    total_cycles += r.duration();
    chatrl::port::Line{}
        .text("episode ")
        .sint(r.episode)
        .text(" start ")
        .sint(r.start)
        .text(" end ")
        .sint(r.end)
        .text(" duration ")
        .sint(r.duration())
        .text(" cause ")
        .uint(static_cast<std::uint32_t>(r.cause))
        .text(" decisions ")
        .uint(static_cast<std::uint32_t>(keepers.decisions()))
        .text(" q ")
        .uint(chatrl::checksum(keepers.learner_of(0).q().table()))
        .end();
  }
  chatrl::port::Line line{};
  line.text("final episodes ").uint(episodes).text(" cycles ").sint(total_cycles);
  for (int k = 1; k < Keepers::Team::NUM_KEEPERS; ++k)
    line.text(" q").uint(static_cast<std::uint32_t>(k)).text(" ").uint(chatrl::checksum(keepers.learner_of(k).q().table()));
  line.end();
  return 0;
}

}  // namespace chatrl::demos
