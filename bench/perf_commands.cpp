// SPDX-License-Identifier: MIT
// perf_commands.cpp: `chat-bench perf`, chatrl's own cost on the host (issue 8): Keepaway simulated hours per
// second with learning on, Mario engine ticks per second alone and with the learner, nanoseconds per PPR
// decision for each confidence model (the device's integer kernels, fitted in process on a recorded
// demonstration), nanoseconds per SARSA / Q-learning update, and the size of the agents and models. One core,
// wall clock; the MCU's deterministic instruction counts come from bench/mcu/insn-count.sh.
#include "commands.hpp"
#include "models.hpp"
#include "report.hpp"

#include "chatrl/domains/keepaway/agent.hpp"
#include "chatrl/domains/keepaway/demonstrators.hpp"
#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/domains/mario/agent.hpp"
#include "chatrl/domains/mario/demonstrators.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

namespace chatrl::bench {
namespace {

namespace ka = chatrl::domains::keepaway;
namespace mario = chatrl::domains::mario;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Nanoseconds per predict_raw over the demonstration's rows, repeated to at least `min_calls` calls.
double ns_per_decision(const HostModel& m, const chat_train::FitData& f, std::size_t nf, std::size_t min_calls) {
  const std::size_t rows = f.demo.rows();
  std::size_t calls = 0;
  volatile std::size_t sink = 0;  // a volatile store per call: the compiler cannot hoist the pure queries
  const auto t0 = std::chrono::steady_clock::now();
  while (calls < min_calls) {
    for (std::size_t r = 0; r < rows; ++r, ++calls) {
      std::size_t a = 0;
      std::int32_t c = 0;
      m.predict_raw(f.raw.data() + r * nf, a, c);
      sink = sink + a + static_cast<std::size_t>(c & 1);
    }
  }
  const double s = seconds_since(t0);
  return s * 1e9 / static_cast<double>(calls);
}

}  // namespace

int perf(const Args& args) {
  if (args.flag("help")) {
    std::printf("usage: chat-bench perf [--hours H=1] [--json]\n"
                "Host cost on one core: Keepaway simulated h/s (learning on), Mario ticks/s, ns per PPR decision per\n"
                "model, ns per SARSA update, sizeof agents and models.\n");
    return 0;
  }
  const double hours = args.real("hours", 1, 0.01, 100);
  const bool json = args.flag("json");
  args.reject_unused();

  // Keepaway: learning keepers, framework parameters, v19; and the cost of one SARSA update.
  using Keepers = ka::LearningKeepers<Q16_16>;
  auto game = std::make_unique<ka::Game<Q16_16>>(ka::Era::v19, 1);
  auto keepers = std::make_unique<Keepers>(Keepers::params_of(ka::ParamSet::framework), 1);
  const auto limit = static_cast<std::int64_t>(hours * static_cast<double>(ka::CYCLES_PER_HOUR));
  auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t c = 0; c < limit;) c += game->episode(*keepers).duration();
  const double ka_hps = hours / seconds_since(t0);

  using Learner = Keepers::Learner;
  auto learner = std::make_unique<Learner>(Keepers::params_of(ka::ParamSet::paper).learner);
  Keepers::Tiles tiles{};
  ka::Features<Q16_16> f{};
  Pcg32 rng(3, 3);
  const int updates = 20000;
  t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < updates; ++i) {
    for (auto& v : f) v = Q16_16::from_raw(static_cast<std::int32_t>(rng.next_u32() >> 12));
    Keepers::Coder::active_tiles(f, tiles);
    if (i == 0) {
      learner->start(tiles, 0);
    } else {
      learner->step(Q16_16::from_int(1), Learner::Unit::one(), tiles, static_cast<std::size_t>(i % 3));
    }
  }
  const double sarsa_ns = seconds_since(t0) * 1e9 / updates;

  // Mario: the engine with the scripted player, and with the Q-learner.
  auto level = std::make_unique<mario::Level>();
  mario::generate_level(*level, {0, 0, mario::MAX_LENGTH_TILES, true});
  auto env = std::make_unique<mario::Env<mario::Px>>();
  mario::ScriptedPlayer player(1);
  double ticks = 0;
  t0 = std::chrono::steady_clock::now();
  for (int e = 0; e < 200; ++e) ticks += mario::run_scripted_episode(*env, *level, player).ticks;
  const double mario_tps = ticks / seconds_since(t0);
  auto magent = std::make_unique<mario::Agent<Q16_16, std::size_t{1} << 16>>(
      mario::default_params<Q16_16>(), mario::default_selector<Q16_16>(), rng);
  ticks = 0;
  t0 = std::chrono::steady_clock::now();
  for (int e = 0; e < 200; ++e) ticks += mario::run_episode(*env, *level, *magent).ticks;
  const double mario_learn_tps = ticks / seconds_since(t0);

  // Models, fitted on a 20-episode simple-response demonstration (13 features, 3 actions).
  Demonstration demo;
  demo.domain = "keepaway";
  demo.num_actions = ka::NUM_ACTIONS;
  for (std::size_t i = 0; i < ka::NUM_STATE_VARS; ++i) demo.feature_names.push_back("v" + std::to_string(i));
  {
    ka::Demonstrator<Q16_16> d(ka::DemonstratorKind::simple_response, 5);
    struct Rec {
      ka::Demonstrator<Q16_16>& d;
      Demonstration& out;
      std::size_t keep(const ka::Features<Q16_16>& x, std::size_t a) {
        for (const auto& v : x) out.x.push_back(v.to_double());
        out.action.push_back(static_cast<int>(a));
        out.episode.push_back(0);
        return a;
      }
      std::size_t start(int k, const ka::Features<Q16_16>& x) { return keep(x, d.start(k, x)); }
      std::size_t step(int k, std::int32_t r, const ka::Features<Q16_16>& x) { return keep(x, d.step(k, r, x)); }
      void end(int, std::int32_t) {}
    } rec{d, demo};
    auto g = std::make_unique<ka::Game<Q16_16>>(ka::Era::v19, 5);
    for (int e = 0; e < 20; ++e) g->episode(rec);
  }
  const chat_train::FitData fd = fit_data(demo);
  const TreeModel tree(fd, -1, ka::NUM_STATE_VARS);
  chat_train::GaussianFitOptions go;
  go.actions = {1, 2};
  go.background_clusters = 3;
  go.diagonal_if_sparse = true;  // as chat-bench experiment fits it: a rare pass never aborts the benchmark
  go.skip_sparse_actions = true;
  const GaussianHostModel gauss(fd, go);
  const MlpHostModel mlp(fd, chat_train::MlpFitOptions{});
  const double tree_ns = ns_per_decision(tree, fd, ka::NUM_STATE_VARS, 2000000);
  const double gauss_ns = ns_per_decision(gauss, fd, ka::NUM_STATE_VARS, 200000);
  const double mlp_ns = ns_per_decision(mlp, fd, ka::NUM_STATE_VARS, 50000);

  if (json) {
    std::printf("{\"keepaway_sim_hours_per_s\": %s, \"sarsa_update_ns\": %s, \"mario_ticks_per_s\": %s, "
                "\"mario_ticks_per_s_learning\": %s, \"ppr_decision_ns\": {\"tree\": %s, \"gaussian\": %s, \"mlp\": %s}, "
                "\"tree_nodes\": %zu, \"gaussian_clusters\": %zu, \"sizeof\": {\"keepaway_learning_keepers\": %zu, "
                "\"keepaway_learner\": %zu, \"mario_agent_2p16\": %zu, \"mario_env\": %zu, \"mario_level\": %zu}}\n",
                json_number(ka_hps).c_str(), json_number(sarsa_ns).c_str(), json_number(mario_tps).c_str(),
                json_number(mario_learn_tps).c_str(), json_number(tree_ns).c_str(), json_number(gauss_ns).c_str(),
                json_number(mlp_ns).c_str(), tree.size(), gauss.clusters(), sizeof(Keepers), sizeof(Learner),
                sizeof(*magent), sizeof(*env), sizeof(*level));
    return 0;
  }
  std::printf("| measure (host, one core) | value |\n|---|---|\n");
  std::printf("| Keepaway, learning keepers (framework parameters) | %.2f simulated h/s (20 h in %.1f s) |\n", ka_hps,
              20.0 / ka_hps);
  std::printf("| SARSA update, 416 tiles, lambda 0 | %.0f ns |\n", sarsa_ns);
  std::printf("| Mario engine + features + scripted player | %.2f M ticks/s |\n", mario_tps / 1e6);
  std::printf("| Mario with the Q-learner | %.2f M ticks/s |\n", mario_learn_tps / 1e6);
  std::printf("| PPR model query: J48 tree (%zu nodes) | %.1f ns |\n", tree.size(), tree_ns);
  std::printf("| PPR model query: Gaussian (%zu clusters, 13-d %s covariance) | %.0f ns |\n", gauss.clusters(),
              gauss.fit().full_covariance ? "full" : "diagonal", gauss_ns);
  std::printf("| PPR model query: int8 MLP 13-50-50-3 (host adapter allocates 4 vectors per call) | %.0f ns |\n", mlp_ns);
  std::printf("| sizeof LearningKeepers<Q16_16> (3 learners, 2^14 weights per action) | %zu B |\n", sizeof(Keepers));
  std::printf("| sizeof Mario Agent<Q16_16, 2^16> | %zu B |\n", sizeof(*magent));
  std::printf("| sizeof Mario Env + Level | %zu + %zu B |\n", sizeof(*env), sizeof(*level));
  return 0;
}

}  // namespace chatrl::bench
