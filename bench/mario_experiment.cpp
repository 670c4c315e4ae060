// SPDX-License-Identifier: MIT
// mario_experiment.cpp: `chat-bench experiment --domain mario`, CHAT section 5 (Figure 1), through the one runner
// (runner.hpp; the task is mario_common.hpp's MarioTask). Each trial records 20 episodes of the scripted player
// (the paper's human, demonstrators.hpp) on the learning level, fits every method's model in process (chat-train's
// trainers; core's integer evaluators), and learns --episodes episodes of Q-learning (alpha 1/320, epsilon 0.1,
// gamma 0.9) on that level with PPR (phi0 = PhiD = 0.9999 per tick, default action a0 = no keys): no-prior, hat1
// (J48, always followed), dthat (leaf accuracy >= 0.85), gphat (all 12 actions' diagonal Gaussians, posterior
// >= 0.8), nnhat (softmax >= 0.6), ensemble (gphat voting over 0.5..0.9). Same level and agent seed for every
// method of a trial. Performance is the episode's score; the jumpstart window (20 episodes) is about phi's
// half-life (6,931 ticks = 14 episodes of ~500 ticks).
#include "commands.hpp"
#include "mario_common.hpp"
#include "merge.hpp"
#include "episodic.hpp"

#include <string>
#include <utility>
#include <vector>

namespace chatrl::bench {

using MarioExperiment = runner::Episodic<mario_common::MarioTask>;

int mario_experiment(const Args& args) { return runner::experiment<MarioExperiment>(args); }

int mario_merge(const std::vector<MergeSlice>& slices, const MergeOutputs& paths) {
  return runner::merge<MarioExperiment>(slices, paths);
}

/// Section 5 for `chat-bench paper`: Figure 1 (every method), then Figures 2-4. Full: 10 trials x 3,000 episodes,
/// 20 demonstration episodes, Figure 3 at 2,000 episodes and three PhiD values (each value is a learning run);
/// --quick: 2 trials, 5 demonstration episodes (the model fits dominate), 200 and 100 episodes.
std::vector<runner::PaperRun> mario_paper_runs(const runner::PaperScale& scale, const std::string& out) {
  const bool quick = scale.quick;
  const std::string demo = quick ? "5" : "20";
  std::vector<runner::PaperRun> runs;
  std::vector<std::string> words = {"chat-bench", "experiment", "--methods", "no-prior,hat1,dthat,gphat,nnhat,ensemble",
                                    "--trials", scale.trials(), "--episodes", quick ? "200" : "3000", "--block",
                                    quick ? "20" : "100", "--demo-episodes", demo, "--threads", scale.threads};
  for (auto& w : runner::paper_outputs(out, "mario")) words.push_back(w);
  runs.push_back({"mario", "mario", mario_experiment, words});
  const std::vector<std::pair<std::string, std::vector<std::string>>> figures = {
      {"2", quick ? std::vector<std::string>{"--episodes", "100", "--every", "50"}
                  : std::vector<std::string>{"--episodes", "3000", "--every", "500"}},
      {"3", quick ? std::vector<std::string>{"--episodes", "100", "--block", "20", "--phi-values", "0.9991,0.9999"}
                  : std::vector<std::string>{"--episodes", "2000", "--block", "100", "--phi-values",
                                             "0.9991,0.9995,0.9999"}},
      {"4", quick ? std::vector<std::string>{"--train-episodes", "100"}
                  : std::vector<std::string>{"--train-episodes", "3000"}}};
  for (const auto& [fig, extra] : figures) {
    std::vector<std::string> fw = {"chat-bench", "figure", "--fig", fig, "--trials", scale.trials(), "--demo-episodes",
                                   demo, "--threads", scale.threads};
    for (auto& w : runner::paper_outputs(out, "mario_figure" + fig)) fw.push_back(w);
    fw.insert(fw.end(), extra.begin(), extra.end());
    runs.push_back({"mario figure " + fig, "mario_figure" + fig, mario_figure, fw});
  }
  return runs;
}

}  // namespace chatrl::bench
