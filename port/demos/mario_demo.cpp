// SPDX-License-Identifier: MIT
// mario_demo.cpp: the Mario MCU demo (issue 5). A generated level (seed LEVEL_SEED, difficulty 0) and the
// fixed-point Q-learning agent of chatrl/domains/mario/agent.hpp (CHAT section 5: alpha 1/320, epsilon 0.1,
// gamma 0.9, hashed table of 2^10 entries per action) learn NUM_EPISODES episodes from seed SEED; each prints
// one line of integers: episode, score, ticks, distance in px, status, and the FNV-1a checksum of the raw
// Q-table. The host build prints the same bytes (mcu:<cpu>:mario-demo). RAM: level ~5.5 KiB, engine ~10 KiB,
// Q-table 12 x 1024 x 4 B = 48 KiB, all static; nothing allocates.
#include <chatrl/checksum.hpp>
#include <chatrl/domains/mario/agent.hpp>
#include <chatrl/port/io.hpp>
#include <chatrl/rng.hpp>

#include <cstdint>

namespace {

namespace mario = chatrl::domains::mario;

constexpr std::uint64_t SEED = 20170519;
constexpr std::uint64_t LEVEL_SEED = 1;
constexpr std::uint32_t NUM_EPISODES = 6;

mario::Level level;
mario::Env<mario::Px> env;
chatrl::Pcg32 rng(SEED);  // the agent's exploration stream
mario::Agent<chatrl::Q16_16, std::size_t{1} << 10> agent(mario::default_params<chatrl::Q16_16>(),
                                                         mario::default_selector<chatrl::Q16_16>(), rng);

}  // namespace

int main() {
  mario::LevelConfig config;
  config.seed = LEVEL_SEED;
  config.difficulty = 0;
  mario::generate_level(level, config);
  std::int64_t total_score = 0;
  for (std::uint32_t episode = 1; episode <= NUM_EPISODES; ++episode) {
    const auto r = mario::run_episode(env, level, agent);
    total_score += r.score;
    chatrl::port::Line{}
        .text("episode ")
        .uint(episode)
        .text(" score ")
        .sint(r.score)
        .text(" ticks ")
        .sint(r.ticks)
        .text(" distance_px ")
        .sint(r.distance_px)
        .text(" status ")
        .uint(static_cast<std::uint32_t>(r.status))
        .text(" q ")
        .uint(agent.checksum())
        .end();
  }
  chatrl::port::Line{}
      .text("final episodes ")
      .uint(NUM_EPISODES)
      .text(" total_score ")
      .sint(total_score)
      .text(" q ")
      .uint(agent.checksum())
      .text(" rng ")
      .uint(rng.state())
      .end();
  return 0;
}
