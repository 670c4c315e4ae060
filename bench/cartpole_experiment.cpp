// SPDX-License-Identifier: MIT
// cartpole_experiment.cpp: `chat-bench experiment --domain cartpole`, every CHAT method on Cartpole through the one
// runner (runner.hpp). Each trial records --demo-episodes episodes of a scripted demonstrator (--source pd, the
// well-tuned PD controller, or mediocre) on the fixed-point cart, fits every method's model in process, and learns
// --episodes episodes with the Cartpole agent (SARSA(lambda) over the 16-tiling CMAC, domains/cartpole/spec.hpp)
// whose decisions go through PPR: phi0 = PhiD = --phi-decay per step, the method's threshold; below it the agent's
// own epsilon-greedy action (Cartpole has no neutral action to serve as a0: both push the cart). Performance is
// the episode's steps (at most 500). Same seeds for every method of a trial.
// This file is the whole of what a domain adds to the runner: its environment, agent, demonstrator and measure.
#include "commands.hpp"
#include "episodic.hpp"

#include "chatrl/agent.hpp"
#include "chatrl/domains/cartpole/cartpole.hpp"
#include "chatrl/domains/cartpole/demonstrators.hpp"
#include "chatrl/domains/cartpole/spec.hpp"
#include "chatrl/episode.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace chatrl::bench {
namespace {

namespace cp = chatrl::domains::cartpole;

struct CartpoleTask {
  static constexpr const char* NAME = "cartpole";
  static constexpr const char* PERF = "steps";
  static constexpr const char* UNIT = "steps";
  static constexpr const char* DEFAULT_METHODS = "no-prior,hat1,gphat,nnhat,dthat";
  static constexpr std::int64_t DEFAULT_EPISODES = 1000;
  static constexpr std::int64_t DEFAULT_JUMPSTART = 20;
  /// 5 episodes of the PD controller are 2,500 rows: the Gaussian EM fit takes about 10 s per trial on them.
  static constexpr std::int64_t DEFAULT_DEMO_EPISODES = 5;
  static constexpr double DEFAULT_PHI_DECAY = 0.9999;
  static constexpr double DEFAULT_T_GP = 0.8, DEFAULT_T_NN = 0.6, DEFAULT_T_DT = 0.85;
  static constexpr const char* HELP =
      "usage: chat-bench experiment --domain cartpole [--methods LIST=no-prior,hat1,gphat,nnhat,dthat]\n"
      "         [--source pd|mediocre=pd] [--trials K=10] [--episodes N=1000] [--block B=100] [--seed S=1]\n"
      "         [--threads T=2] [--trial-range A:B] [--demo-episodes 5] [--jumpstart-episodes 20]\n"
      "         [--phi-decay 0.9999] [--threshold-gp 0.8] [--threshold-nn 0.6] [--threshold-dt 0.85]\n"
      "         [--teachers pd,mediocre] [--json F] [--csv F] [--svg F] [--md F]\n"
      "Each trial records the demonstrator, fits every method's model and learns with PPR (phi per step; below\n"
      "the threshold the agent's own epsilon-greedy action). Jumpstart: mean steps of the first\n"
      "--jumpstart-episodes episodes minus no-prior's; total reward: area under steps vs episodes.\n";

  static constexpr std::size_t NUM_FEATURES = cp::NUM_FEATURES;
  static constexpr std::size_t NUM_ACTIONS = cp::NUM_ACTIONS;
  /// PPR's a0, never taken: below the threshold Cartpole's PPR takes the agent's own action (LOW_CONFIDENCE), and
  /// the threshold ensemble, which would vote for a0, is refused (Episodic::parse_options).
  static constexpr std::size_t DEFAULT_ACTION = 0;
  static constexpr LowConfidence LOW_CONFIDENCE = LowConfidence::own_policy;
  /// DRoP's prior (drop-* methods): the 2x50 network, chosen on held-out seeds (bench/README.md).
  static constexpr const char* DROP_MODEL = "nnhat";
  using W = Q16_16;
  using Unit = unit_t<W>;
  using NoPrior = EpsilonGreedy<Unit>;
  template <class Sel>
  using Agent = chatrl::Agent<cp::AgentSpec<W>, Sel>;
  using Env = cp::CartPole<cp::State>;

  struct Extra {
    cp::Demonstrator source = cp::Demonstrator::pd;
  };
  static void parse_extra(const Args& args, Extra& e) {
    e.source = args.choice("source", "pd", {"pd", "mediocre"}) == "pd" ? cp::Demonstrator::pd : cp::Demonstrator::mediocre;
  }
  static std::vector<std::pair<std::string, std::string>> extra_settings(const Extra& e) {
    return {{"source", cp::to_string(e.source)}};
  }
  static std::string extra_json(const Extra& e) { return std::string(", \"source\": \"") + cp::to_string(e.source) + "\""; }
  static std::unique_ptr<const Extra> context(const Extra& e) { return std::make_unique<const Extra>(e); }

  static LearnerParams<Unit> default_params() { return cp::default_params<W>(); }
  static NoPrior default_selector() { return NoPrior(cp::default_epsilon<W>()); }
  /// PPR's own-policy exploration: the no-prior learner's epsilon, so the methods differ only by the prior.
  static runner::P ppr_epsilon() { return convert<runner::P>(cp::default_epsilon<W>()); }

  /// The demonstrator's episodes on the fixed-point cart (the device's numbers), its mean steps out.
  static Demonstration record(const Extra& e, std::uint64_t seed, std::int64_t episodes, double& mean_steps) {
    Demonstration d;
    d.domain = NAME;
    d.num_actions = NUM_ACTIONS;
    d.feature_names = {"x", "x_dot", "theta", "theta_dot"};
    const cp::LinearController<cp::State> teacher(e.source);
    Pcg32 rng(seed ^ 0x64656d6fULL, cp::STREAM);  // "demo": its own stream, apart from the learner's
    Env env;
    double total = 0;
    for (std::int64_t ep = 0; ep < episodes; ++ep) {
      env.reset(rng);
      while (env.steps() < cp::MAX_EPISODE_STEPS) {
        const auto s = env.observation();
        const std::size_t a = teacher.act(s, rng);
        for (const auto& v : s) d.x.push_back(v.to_double());
        d.action.push_back(static_cast<int>(a));
        d.episode.push_back(ep);
        if (env.step(a)) break;
      }
      total += env.steps();
    }
    mean_steps = total / static_cast<double>(episodes);
    return d;
  }
  static chat_train::FitData fit_data(const Demonstration& d) { return bench::fit_data(d); }
  /// --teachers (drop-* methods with several priors): the PD and the mediocre controller.
  static constexpr const char* TEACHERS = "pd,mediocre";
  static bool is_teacher(const std::string& t) { return t == "pd" || t == "mediocre"; }
  static Demonstration record_teacher(const Extra&, const std::string& t, std::uint64_t seed, std::int64_t episodes,
                                      double& mean_steps) {
    return record(Extra{t == "pd" ? cp::Demonstrator::pd : cp::Demonstrator::mediocre}, seed, episodes, mean_steps);
  }

  /// -ask methods: the demonstrator answers a state as it demonstrates, slips included (its own stream).
  struct Persona {
    cp::LinearController<cp::State> teacher;
    Pcg32 rng;
    std::size_t answer(const std::array<cp::State, NUM_FEATURES>& s) { return teacher.act(s, rng); }
  };
  static Persona make_persona(const Extra& e, std::uint64_t seed) {
    return {cp::LinearController<cp::State>(e.source), Pcg32(seed ^ 0x61736b73ULL, cp::STREAM)};  // "asks"
  }
  static void row(const std::array<cp::State, NUM_FEATURES>& s, std::vector<double>& out) {
    for (const auto& v : s) out.push_back(v.to_double());
  }

  template <class A>
  static std::uint32_t episode(Env& env, const Extra&, A& agent, Pcg32& rng) {
    env.reset(rng);
    return run_episode(env, agent, cp::MAX_EPISODE_STEPS).decisions;
  }
  static double performance(std::uint32_t steps) { return steps; }

  static std::string plot_title(std::int64_t trials) {
    return "Cartpole: CHAT methods (" + std::to_string(trials) + " trials, 95 % CI)";
  }
  static std::string head(const Extra& e, std::int64_t demo_episodes, double demo_mean, std::int64_t trials,
                          std::int64_t episodes, double wall) {
    char b[512];
    std::snprintf(b, sizeof b,
                  "Cartpole, CHAT (%s demonstrator, %lld demonstration episodes, mean %.0f steps), %lld trials x "
                  "%lld episodes, %.1f s wall\n\n",
                  cp::to_string(e.source), static_cast<long long>(demo_episodes), demo_mean,
                  static_cast<long long>(trials), static_cast<long long>(episodes), wall);
    return b;
  }
};

using Experiment = runner::Episodic<CartpoleTask>;

}  // namespace

int cartpole_experiment(const Args& args) { return runner::experiment<Experiment>(args); }
int cartpole_merge(const std::vector<MergeSlice>& slices, const MergeOutputs& paths) {
  return runner::merge<Experiment>(slices, paths);
}

/// Cartpole for `chat-bench paper`: the CHAT table with the default methods and PD demonstrator. Full: 10 trials x
/// 1,000 episodes, 5 demonstration episodes; --quick: 2 trials x 200 episodes, 1 demonstration episode.
std::vector<runner::PaperRun> cartpole_paper_runs(const runner::PaperScale& scale, const std::string& out) {
  std::vector<std::string> words = {"chat-bench", "experiment", "--trials", scale.trials(), "--episodes",
                                    scale.quick ? "200" : "1000", "--block", scale.quick ? "20" : "100",
                                    "--demo-episodes", scale.quick ? "1" : "5", "--threads", scale.threads};
  for (auto& w : runner::paper_outputs(out, "cartpole")) words.push_back(w);
  return {{"cartpole", "cartpole", cartpole_experiment, words}};
}

}  // namespace chatrl::bench
