// SPDX-License-Identifier: MIT
// keepaway_small_demo.cpp: Keepaway at its smallest learning size (issue 22 item 4): keepaway-demo's game, seed,
// episodes, parameters and output with one weight table of 256 weights per action shared by the three keepers
// (the framework's hive mind) and each keeper's trace list cut to one state's tiles (unused at lambda 0: the same
// bits as the full list). `chat-bench learn --domain keepaway --params framework --tables shared --memory 256`
// runs the same learners for the 20-hour curves of port/README.md "Small-memory configurations". The host build
// prints the same bytes (mcu:<cpu>:keepaway-small-demo); all static, nothing allocates.
#include "keepaway_demo.hpp"

#include <chatrl/domains/keepaway/agent.hpp>
#include <chatrl/domains/keepaway/players.hpp>

#include <cstddef>
#include <cstdint>

namespace {

namespace ka = chatrl::domains::keepaway;

constexpr std::uint64_t SEED = 20170519;
constexpr std::uint32_t NUM_EPISODES = 8;
constexpr std::size_t MEMORY = 256;

using Keepers = ka::LearningKeepers<chatrl::Q16_16, MEMORY, ka::KeeperTables::shared, ka::Team3v2,
                                    ka::ONE_STATE_TRACES<MEMORY>>;

ka::Game<chatrl::Q16_16> game(ka::Era::v19, SEED);
Keepers keepers(Keepers::params_of(ka::ParamSet::framework), SEED);

}  // namespace

int main() { return chatrl::demos::run_keepaway_demo(game, keepers, NUM_EPISODES); }
