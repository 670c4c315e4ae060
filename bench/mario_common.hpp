// SPDX-License-Identifier: MIT
// mario_common.hpp: what the Mario experiment (Figure 1) and the Mario figures (2-4) share (host only): Mario as a
// task of the one runner (MarioTask: level, learner, scripted player, score), demonstration recording, fitting a
// method's confidence model in process, and greedy evaluation episodes with or without the prior.
#pragma once

#include "experiment.hpp"
#include "models.hpp"
#include "episodic.hpp"

#include "chatrl/confidence/ensemble.hpp"
#include "chatrl/domains/mario/agent.hpp"
#include "chatrl/domains/mario/demonstrators.hpp"
#include "chatrl/domains/mario/policies.hpp"

#include <array>
#include <cmath>
#include <memory>
#include <string>

namespace chatrl::bench::mario_common {

namespace mario = chatrl::domains::mario;

constexpr std::size_t MEMORY = std::size_t{1} << 16;
using Env = mario::Env<mario::Px>;
using P = runner::P;

inline Demonstration empty_demo() {
  Demonstration d;
  d.domain = "mario";
  d.num_actions = mario::NUM_ACTIONS;
  for (std::size_t i = 0; i < mario::NUM_FEATURES; ++i) d.feature_names.push_back("f" + std::to_string(i));
  return d;
}

/// `episodes` episodes of policy(env) (reset(env) before each), kept as demonstration rows; mean score out.
template <class Reset, class Policy>
Demonstration record_with(const mario::Level& level, std::int64_t episodes, Reset reset, Policy policy,
                          double& mean_score) {
  Demonstration d = empty_demo();
  auto env = std::make_unique<Env>();
  double total = 0;
  for (std::int64_t e = 0; e < episodes; ++e) {
    env->reset(level);
    reset();
    for (std::int32_t t = 0; t < mario::TIME_LIMIT_TICKS + 1 && !env->done(); ++t) {
      const auto& f = env->features();
      const std::size_t a = policy(*env);
      for (auto v : f) d.x.push_back(static_cast<double>(v));
      d.action.push_back(static_cast<int>(a));
      d.episode.push_back(e);
      env->step(a);
    }
    total += env->score();
  }
  mean_score = total / static_cast<double>(episodes);
  return d;
}

/// The scripted player's demonstration (the paper's human).
inline Demonstration record(const mario::Level& level, std::uint64_t seed, std::int64_t episodes, double& mean_score) {
  mario::ScriptedPlayer player(seed);
  return record_with(
      level, episodes, [&] { player.reset(); }, [&](const Env& env) { return player.act(env.features()); },
      mean_score);
}

using runner::Fitted;

/// The method's model (runner::fit_method over the 27 features, diagonal Gaussians): hat1, dthat, gphat, ensemble,
/// nnhat.
inline Fitted fit_method(const std::string& name, const chat_train::FitData& f, double t_gp, double t_nn,
                         double t_dt) {
  return runner::fit_method(name, f, mario::NUM_FEATURES, t_gp, t_nn, t_dt);
}

/// Mario as an episodic task of the one runner (runner.hpp): CHAT section 5's level, learner, scripted player
/// and measure (the episode's score).
struct MarioTask {
  static constexpr const char* NAME = "mario";
  static constexpr const char* PERF = "score";
  static constexpr const char* UNIT = "points";
  static constexpr const char* DEFAULT_METHODS = "no-prior,hat1,gphat,nnhat,dthat";
  static constexpr std::int64_t DEFAULT_EPISODES = 3000;
  static constexpr std::int64_t DEFAULT_DEMO_EPISODES = 20;
  static constexpr std::int64_t DEFAULT_JUMPSTART = 20;
  static constexpr double DEFAULT_PHI_DECAY = 0.9999;
  static constexpr double DEFAULT_T_GP = 0.8, DEFAULT_T_NN = 0.6, DEFAULT_T_DT = 0.85;
  static constexpr const char* HELP =
      "usage: chat-bench experiment --domain mario [--methods LIST=no-prior,hat1,gphat,nnhat,dthat]\n"
      "         [--trials K=10] [--episodes N=3000] [--block B=100] [--seed S=1] [--level-seed L=0]\n"
      "         [--threads T=2] [--trial-range A:B] [--demo-episodes 20] [--jumpstart-episodes 20]\n"
      "         [--phi-decay 0.9999] [--threshold-gp 0.8] [--threshold-nn 0.6] [--threshold-dt 0.85]\n"
      "         [--teachers player,forward-jumper] [--json F] [--csv F] [--svg F] [--md F]\n"
      "Jumpstart: mean score of the first --jumpstart-episodes episodes minus no-prior's; total reward: area\n"
      "under score vs episodes (block means x block width).\n";

  static constexpr std::size_t NUM_FEATURES = mario::NUM_FEATURES;
  static constexpr std::size_t NUM_ACTIONS = mario::NUM_ACTIONS;
  static constexpr std::size_t DEFAULT_ACTION = mario::ACTION_NONE;  // a0 = no keys
  static constexpr LowConfidence LOW_CONFIDENCE = LowConfidence::default_action;
  /// DRoP's prior (drop-* methods), chosen on held-out seeds (bench/README.md).
  static constexpr const char* DROP_MODEL = "gphat";
  using Unit = unit_t<Q16_16>;
  using NoPrior = EpsilonGreedy<Unit>;
  template <class Sel>
  using Agent = mario::Agent<Q16_16, MEMORY, Sel>;
  using Env = mario_common::Env;

  struct Extra {
    std::uint64_t level_seed = 0;
  };
  static void parse_extra(const Args& args, Extra& e) {
    e.level_seed = static_cast<std::uint64_t>(args.integer("level-seed", 0, 0, INT64_MAX));
  }
  static std::vector<std::pair<std::string, std::string>> extra_settings(const Extra& e) {
    return {{"level-seed", std::to_string(e.level_seed)}};
  }
  static std::string extra_json(const Extra& e) { return ", \"level_seed\": " + std::to_string(e.level_seed); }
  static std::unique_ptr<const mario::Level> context(const Extra& e) {
    auto level = std::make_unique<mario::Level>();
    mario::generate_level(*level, {e.level_seed, 0, mario::MAX_LENGTH_TILES, true});
    return level;
  }

  static LearnerParams<Unit> default_params() { return mario::default_params<Q16_16>(); }
  static NoPrior default_selector() { return mario::default_selector<Q16_16>(); }
  static P ppr_epsilon() { return P::from_ratio(1, 10); }

  static Demonstration record(const mario::Level& level, std::uint64_t seed, std::int64_t episodes,
                              double& mean_score) {
    return mario_common::record(level, seed, episodes, mean_score);
  }
  static chat_train::FitData fit_data(const Demonstration& d) { return bench::fit_data(d); }
  /// --teachers (drop-* methods with several priors): the scripted player and the forward jumper.
  static constexpr const char* TEACHERS = "player,forward-jumper";
  static bool is_teacher(const std::string& t) { return t == "player" || t == "forward-jumper"; }
  static Demonstration record_teacher(const mario::Level& level, const std::string& t, std::uint64_t seed,
                                      std::int64_t episodes, double& mean_score) {
    if (t == "player") return record(level, seed, episodes, mean_score);
    Pcg32 rng(seed, 0x6a756d70ULL);  // unused by the forward jumper's policy, which draws nothing
    return mario_common::record_with(
        level, episodes, [] {},
        [&](const Env& env) { return mario::policy_action(mario::Policy::forward_jumper, env.features(), rng); },
        mean_score);
  }
  /// -ask methods: the scripted player answers a state as it plays (slips and its fire timing included).
  struct Persona {
    mario::ScriptedPlayer player;
    std::size_t answer(const std::array<Q16_16, NUM_FEATURES>& x) {  // the model's view: the features as Q16.16
      mario::Features f{};
      for (std::size_t i = 0; i < NUM_FEATURES; ++i) f[i] = static_cast<std::uint8_t>(x[i].to_int());
      return player.act(f);
    }
  };
  static Persona make_persona(const mario::Level&, std::uint64_t seed) {
    return {mario::ScriptedPlayer(seed ^ 0x61736b73ULL)};  // "asks"
  }
  static void row(const std::array<Q16_16, NUM_FEATURES>& x, std::vector<double>& out) {
    for (const auto& v : x) out.push_back(v.to_double());
  }
  template <class A>
  static mario::EpisodeResult episode(Env& env, const mario::Level& level, A& agent, Pcg32&) {
    return mario::run_episode(env, level, agent);
  }
  static double performance(const mario::EpisodeResult& r) { return r.score; }

  static std::string plot_title(std::int64_t trials) {
    return "Mario: CHAT methods (scripted player demonstration, " + std::to_string(trials) + " trials, 95 % CI)";
  }
  static std::string head(const Extra& e, std::int64_t demo_episodes, double demo_mean, std::int64_t trials,
                          std::int64_t episodes, double wall) {
    char b[1024];
    std::snprintf(b, sizeof b,
                  "Mario, CHAT (scripted player, %lld demonstration episodes, mean %.0f points), level seed %llu, "
                  "%lld trials x %lld episodes, %.1f s wall\n\n",
                  static_cast<long long>(demo_episodes), demo_mean, static_cast<unsigned long long>(e.level_seed),
                  static_cast<long long>(trials), static_cast<long long>(episodes), wall);
    return b;
  }
};

/// The learner of one method (runner::MethodAgent): no-prior, PPR over the model, or over its ensemble.
using MethodAgent = runner::MethodAgent<MarioTask>;

/// PPR as section 5 runs it: phi0 = PhiD = phi_decay per tick, threshold, default action a0 = no keys, epsilon 0.1.
inline PprParams<P, P> make_ppr(double phi_decay, double threshold) {
  return runner::Episodic<MarioTask>::ppr_params(phi_decay, threshold);
}

/// The model's action and Q1.30 confidence for the current features (the device's integer kernels).
inline void predict(const HostModel& model, const Env& env, std::size_t& action, std::int32_t& conf_q30) {
  std::array<std::int32_t, mario::NUM_FEATURES> xr{};
  const auto& f = env.features();
  for (std::size_t i = 0; i < mario::NUM_FEATURES; ++i) xr[i] = Q16_16::from_int(f[i]).raw();
  model.predict_raw(xr.data(), action, conf_q30);
}

/// A greedy evaluation episode that learns nothing: with a model, its action wherever its confidence is at
/// least `threshold` and the greedy action on Q elsewhere (the prior always consulted, phi = 1); without one,
/// the greedy action on Q (mario::run_greedy_episode). Counts the ticks the prior decided.
inline mario::EpisodeResult eval_episode(const MethodAgent& agent, Env& env, const mario::Level& level,
                                         const HostModel* model, double threshold, std::int64_t& prior_ticks) {
  if (model == nullptr) return mario::run_greedy_episode(env, level, agent);
  const std::int32_t t_raw = P::from_double(threshold).raw();
  env.reset(level);
  for (std::int32_t t = 0; t < mario::TIME_LIMIT_TICKS + 1 && !env.done(); ++t) {
    std::size_t a = 0;
    std::int32_t c = 0;
    predict(*model, env, a, c);
    if (c >= t_raw && a < mario::NUM_ACTIONS) {
      ++prior_ticks;
    } else {
      a = agent.greedy_action(env.state());
    }
    env.step(a);
  }
  return mario::episode_result(env);
}

}  // namespace chatrl::bench::mario_common
