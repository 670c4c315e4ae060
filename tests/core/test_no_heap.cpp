// SPDX-License-Identifier: MIT
// The allocation-free promise, checked at run time on the host: 10^5 agent steps (tile coding, PPR with a
// confidence model, SARSA updates, Mountain Car physics), 2 x 10^4 learning Keepaway cycles (both perception
// models) and two learning Mario episodes, with every operator new counted and glibc's allocated-bytes figure
// compared before and after. (The MCU link enforces the same with --wrap.)
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "chatrl/confidence/model.hpp"
#include "chatrl/domains/keepaway/agent.hpp"
#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/domains/mario/agent.hpp"
#include "chatrl/domains/mountain_car/spec.hpp"
#include "chatrl/ppr.hpp"

namespace {
std::atomic<std::uint64_t> g_news{0};
}

// ASan replaces operator new itself and reports a replacement that frees with free() as a mismatch, so
// the counting replacement exists only in builds without it (Release and Clang in CI run it).
#if !defined(__SANITIZE_ADDRESS__)

void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace mc = chatrl::domains::mountain_car;

TEST_CASE("no_heap: 10^5 agent steps with PPR and SARSA allocate nothing", "[no_heap]") {
  using P = chatrl::Probability;
  using Model = chatrl::confidence::StumpModel<P, 2, 3, 1>;
  using Agent = chatrl::Agent<mc::AgentSpec<chatrl::Q16_16>, chatrl::PprSelector<Model>>;
  const Model model(chatrl::Q16_16{}, 0, P::from_double(0.95), 2, P::from_double(0.95));
  chatrl::Pcg32 rng(5, 5);
  // The agent itself may live anywhere; the steps must not allocate.
  auto agent = std::make_unique<Agent>(
      mc::default_params<chatrl::Q16_16>(),
      chatrl::PprSelector<Model>({P::from_double(0.9999), P::from_double(0.9999), P::from_double(0.9), 1,
                                  P::from_double(0.1)},
                                 model),
      rng);
  mc::MountainCar<mc::FixedState> car;

#if defined(__GLIBC__)
  const auto bytes_before = mallinfo2().uordblks;
#endif
  const auto news_before = g_news.load();
  std::uint64_t steps = 0, episodes = 0;
  while (steps < 100000) {
    car.reset(rng);
    steps += chatrl::run_episode(car, *agent, 5000).decisions;
    ++episodes;
  }
  const auto news = g_news.load() - news_before;
#if defined(__GLIBC__)
  const auto bytes_after = mallinfo2().uordblks;  // read before CAPTURE, which allocates
  CHECK(bytes_after == bytes_before);
#endif
  const chatrl::PprCounts counts = agent->counts();
  CAPTURE(steps, episodes, counts.model, counts.exploit);
  CHECK(news == 0);
  CHECK(counts.total() >= steps);  // one decision per transition, plus one after the last of a cut episode
  CHECK(counts.total() <= steps + episodes);
  CHECK(counts.model > 0);
  CHECK(counts.exploit > 0);
}

TEST_CASE("no_heap: learning Keepaway cycles and Mario episodes allocate nothing", "[no_heap]") {
  namespace ka = chatrl::domains::keepaway;
  namespace mario = chatrl::domains::mario;
  using Keepers = ka::LearningKeepers<chatrl::Q16_16, std::size_t{1} << 10>;
  // Static, as in the MCU demos (about 130 KiB together); the cycles and episodes below must not allocate.
  static Keepers keepers(Keepers::params_of(ka::ParamSet::framework), 11);
  static ka::Game<chatrl::Q16_16> game(ka::Era::v19, 11);
  static mario::Level level;
  static mario::Env<mario::Px> env;
  static chatrl::Pcg32 rng(11);
  static mario::Agent<chatrl::Q16_16, std::size_t{1} << 10> agent(mario::default_params<chatrl::Q16_16>(),
                                                                   mario::default_selector<chatrl::Q16_16>(), rng);
  mario::LevelConfig config;
  config.seed = 1;
  mario::generate_level(level, config);

#if defined(__GLIBC__)
  const auto bytes_before = mallinfo2().uordblks;
#endif
  const auto news_before = g_news.load();
  int ends = 0;
  for (int c = 0; c < 20000; ++c) {
    if (c == 10000) {  // the other perception model: 150 ms sees, players seen by the ball holder
      game.sim().rules_mut().see_cadence = true;
      game.sim().rules_mut().see_players = true;
    }
    if (game.cycle(keepers) != ka::EndCause::none) ++ends;
  }
  std::int64_t ticks = 0;
  for (int e = 0; e < 2; ++e) ticks += mario::run_episode(env, level, agent).ticks;
  const auto news = g_news.load() - news_before;
#if defined(__GLIBC__)
  const auto bytes_after = mallinfo2().uordblks;
  CHECK(bytes_after == bytes_before);
#endif
  CAPTURE(ends, ticks);
  CHECK(news == 0);
  CHECK(ends > 100);   // about 15 episodes per 1,000 cycles: the cycles really played episodes
  CHECK(ticks > 100);  // and Mario really moved
}
