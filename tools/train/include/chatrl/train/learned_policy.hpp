// SPDX-License-Identifier: MIT
// learned_policy.hpp: the Keepaway "learned-policy" demonstrator of CHAT's Table 1 (a trained agent, 10.1 s in
// the paper), as chat-train record, chat-bench eval and chat-bench experiment all train it (host only).
//
// LearningKeepers with the keepaway framework's parameters (alpha 0.125, epsilon 0.01) learn for `hours`
// simulated hours in a game seeded training_seed(seed). Every `check_hours` the learning stops for
// `check_episodes` greedy episodes in a validation game of its own (validation_seed(seed): neither the training
// game nor the game a demonstration is recorded in), and the weights of the best validation mean so far are
// kept. The returned keepers play those weights greedily. Why a checkpoint and not the last weights: with a
// constant step size the learner's greedy duration wanders by +/- 1 s from hour to hour once it has learned
// (bench/README.md, "learned-policy teacher"), and a demonstrator is a policy somebody chose to show; the
// validation episodes are the choice, made on games the demonstration never sees.
#pragma once

#include "chatrl/domains/keepaway/agent.hpp"
#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/fixed.hpp"

#include <cstdint>
#include <cstdio>
#include <memory>
#include <ostream>
#include <utility>
#include <vector>

namespace chat_train::record {

/// Seed of the game a learned policy trains in (the recorded game uses the seed itself).
inline std::uint64_t training_seed(std::uint64_t seed) { return seed ^ 0x747261696e696e67ULL; }  // "training"
/// Seed of the game the checkpoints are compared in.
inline std::uint64_t validation_seed(std::uint64_t seed) { return seed ^ 0x76616c6964617465ULL; }  // "validate"

/// How the learned-policy demonstrator is trained.
struct LearnedSpec {
  double hours = 40;               ///< simulated hours of learning
  double check_hours = 1;          ///< learning time between checkpoints
  long long check_episodes = 300;  ///< greedy validation episodes per checkpoint
};

/// What the training found: the kept checkpoint's time and its greedy validation mean.
struct LearnedReport {
  double best_hour = 0;
  double best_validation_s = 0;
  long long episodes = 0;  ///< training episodes in all
  std::vector<double> validation_s;  ///< every checkpoint's greedy validation mean, in order
};

using LearnedKeepers = chatrl::domains::keepaway::LearningKeepers<chatrl::Q16_16>;

/// Trains LearningKeepers (framework parameters) as LearnedSpec says; returns the best checkpoint, greedy.
/// Progress on *err at every checkpoint when err is not null.
inline std::unique_ptr<LearnedKeepers> train_keepers(const LearnedSpec& spec, std::uint64_t seed,
                                                     chatrl::domains::keepaway::Era era, std::ostream* err,
                                                     LearnedReport* report = nullptr) {
  namespace ka = chatrl::domains::keepaway;
  using S = chatrl::Q16_16;
  const auto params = LearnedKeepers::params_of(ka::ParamSet::framework);
  auto keepers = std::make_unique<LearnedKeepers>(params, training_seed(seed));
  auto best = std::make_unique<LearnedKeepers>(params, validation_seed(seed));
  auto probe = std::make_unique<LearnedKeepers>(params, validation_seed(seed));
  best->set_learning(false);
  probe->set_learning(false);
  auto game = std::make_unique<ka::Game<S>>(era, training_seed(seed));
  auto check_game = std::make_unique<ka::Game<S>>(era, validation_seed(seed));
  const auto hour = static_cast<double>(ka::CYCLES_PER_HOUR);
  const auto limit = static_cast<std::int64_t>(spec.hours * hour);
  const auto every = static_cast<std::int64_t>(spec.check_hours * hour);
  LearnedReport r;
  r.best_validation_s = -1;
  std::int64_t elapsed = 0, next_check = every > 0 ? every : limit;
  while (elapsed < limit) {
    elapsed += game->episode(*keepers).duration();
    ++r.episodes;
    if (elapsed < next_check && elapsed < limit) continue;
    next_check += every > 0 ? every : limit;
    probe->copy_values_from(*keepers);  // its own generator: validating does not move the training run
    std::int64_t cycles = 0;
    for (long long e = 0; e < spec.check_episodes; ++e) cycles += check_game->episode(*probe).duration();
    const double mean_s = spec.check_episodes > 0 ? static_cast<double>(cycles) /
                                                        static_cast<double>(ka::CYCLES_PER_SECOND * spec.check_episodes)
                                                  : 0.0;
    r.validation_s.push_back(mean_s);
    if (mean_s > r.best_validation_s) {
      r.best_validation_s = mean_s;
      r.best_hour = static_cast<double>(elapsed) / hour;
      std::swap(best, probe);
    }
    if (err) {
      char line[160];
      std::snprintf(line, sizeof line,
                    "learned-policy: %.2f/%.2f simulated h (%lld episodes), greedy %.2f s, best %.2f s at %.2f h\n",
                    static_cast<double>(elapsed) / hour, spec.hours, r.episodes, mean_s, r.best_validation_s,
                    r.best_hour);
      *err << line;
    }
  }
  if (report) *report = r;
  return best;
}

}  // namespace chat_train::record
