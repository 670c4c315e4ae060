// SPDX-License-Identifier: MIT
// keepaway_demo.cpp: the Keepaway MCU demo (issue 4). 3v2 Keepaway under the v19 rules (fixed point, the same
// simulator as `chat-bench eval|learn --domain keepaway`) with the SMDP SARSA keepers of
// chatrl/domains/keepaway/agent.hpp (the framework's parameters: alpha 0.125, epsilon 0.01, lambda 0; one
// learner per keeper, 2^10 hashed weights per action) learning NUM_EPISODES episodes from seed SEED. Each episode
// prints one line of integers: its .kwy fields (episode, start and end cycle, duration; cause 1 = out,
// 2 = taken), the keepers' decisions so far and the FNV-1a checksum of keeper 0's raw weight table. The host
// build prints the same bytes (mcu:<cpu>:keepaway-demo). RAM: LearningKeepers<Q16_16, 1024> 90,632 B (M4), the
// game ~0.6 KiB, all static; nothing allocates.
#include "keepaway_demo.hpp"

#include <chatrl/domains/keepaway/agent.hpp>
#include <chatrl/domains/keepaway/players.hpp>

#include <cstddef>
#include <cstdint>

namespace {

namespace ka = chatrl::domains::keepaway;

constexpr std::uint64_t SEED = 20170519;
constexpr std::uint32_t NUM_EPISODES = 8;

using Keepers = ka::LearningKeepers<chatrl::Q16_16, std::size_t{1} << 10>;

ka::Game<chatrl::Q16_16> game(ka::Era::v19, SEED);
Keepers keepers(Keepers::params_of(ka::ParamSet::framework), SEED);

}  // namespace

int main() { return chatrl::demos::run_keepaway_demo(game, keepers, NUM_EPISODES); }
