// SPDX-License-Identifier: MIT
// learned_policy.hpp: the Keepaway "learned-policy" demonstrator of CHAT's Table 1, as chat-train record and
// chat-bench eval both train it (host only): LearningKeepers with the keepaway framework's parameters learn for
// `hours` simulated hours in a game seeded training_seed(seed), then play greedily. Progress every half simulated
// hour on err.
#pragma once

#include "chatrl/domains/keepaway/agent.hpp"
#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/fixed.hpp"

#include <cstdint>
#include <cstdio>
#include <memory>
#include <ostream>

namespace chat_train::record {

/// Seed of the game a learned policy trains in (the recorded game uses the seed itself).
inline std::uint64_t training_seed(std::uint64_t seed) { return seed ^ 0x747261696e696e67ULL; }  // "training"

/// Trains LearningKeepers (framework parameters) for `hours` simulated hours; returns them greedy.
inline std::unique_ptr<chatrl::domains::keepaway::LearningKeepers<chatrl::Q16_16>> train_keepers(
    double hours, std::uint64_t seed, chatrl::domains::keepaway::Era era, std::ostream& err) {
  namespace ka = chatrl::domains::keepaway;
  using S = chatrl::Q16_16;
  using Keepers = ka::LearningKeepers<S>;
  auto keepers = std::make_unique<Keepers>(Keepers::params_of(ka::ParamSet::framework), training_seed(seed));
  auto game = std::make_unique<ka::Game<S>>(era, training_seed(seed));
  const auto limit = static_cast<std::int64_t>(hours * static_cast<double>(ka::CYCLES_PER_HOUR));
  std::int64_t elapsed = 0, next_report = ka::CYCLES_PER_HOUR / 2;
  long long episodes = 0;
  while (elapsed < limit) {
    elapsed += game->episode(*keepers).duration();
    ++episodes;
    if (elapsed >= next_report || elapsed >= limit) {
      char line[128];
      std::snprintf(line, sizeof line, "record: training learned-policy %.2f/%.2f simulated h (%lld episodes)\n",
                    static_cast<double>(elapsed) / ka::CYCLES_PER_HOUR, hours, episodes);
      err << line;
      next_report += ka::CYCLES_PER_HOUR / 2;
    }
  }
  keepers->set_learning(false);
  return keepers;
}

}  // namespace chat_train::record
