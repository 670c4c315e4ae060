// SPDX-License-Identifier: MIT
// keepaway_4v3_demo.cpp: the Keepaway demo of another team size (issue 20 item 4): 4 keepers against 3 takers on
// 20 m x 20 m, sizes fixed at compile time (ka::Team<4, 3>), under the v19 rules in fixed point (the simulator of
// `chat-bench eval|learn --domain keepaway --keepers 4 --takers 3`): the third taker marks the most open keeper,
// the keepers are SMDP SARSA learners over the 19 state variables x 32 tilings (608 active tiles; the
// framework's parameters and tile widths, 2^10 hashed weights per action) learning NUM_EPISODES episodes from
// seed SEED. Each episode prints one line of integers as keepaway-demo does (.kwy fields, decisions, keeper 0's
// weight checksum); the last line the other keepers' checksums. The host build prints the same bytes
// (mcu:<cpu>:keepaway-4v3-demo). RAM: LearningKeepers<Q16_16, 1024, per_keeper, Team<4, 3>> 151,648 B (host
// sizeof; 3v2's 90,680 B), the game 880 B, all static; nothing allocates.
#include "keepaway_demo.hpp"

#include <chatrl/domains/keepaway/agent.hpp>
#include <chatrl/domains/keepaway/players.hpp>

#include <cstddef>
#include <cstdint>

namespace {

namespace ka = chatrl::domains::keepaway;

constexpr std::uint64_t SEED = 20170519;
constexpr std::uint32_t NUM_EPISODES = 16;

using Team = ka::Team<4, 3>;
using Keepers = ka::LearningKeepers<chatrl::Q16_16, std::size_t{1} << 10, ka::KeeperTables::per_keeper, Team>;

ka::Game<chatrl::Q16_16, Team> game(ka::Era::v19, SEED);
Keepers keepers(Keepers::params_of(ka::ParamSet::framework), SEED);

}  // namespace

int main() { return chatrl::demos::run_keepaway_demo(game, keepers, NUM_EPISODES); }
