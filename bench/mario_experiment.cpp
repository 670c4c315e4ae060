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
#include "runner.hpp"

#include <vector>

namespace chatrl::bench {

using MarioExperiment = runner::Episodic<mario_common::MarioTask>;

int mario_experiment(const Args& args) { return runner::experiment<MarioExperiment>(args); }

int mario_merge(const std::vector<MergeSlice>& slices, const MergeOutputs& paths) {
  return runner::merge<MarioExperiment>(slices, paths);
}

}  // namespace chatrl::bench
