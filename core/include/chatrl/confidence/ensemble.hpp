// SPDX-License-Identifier: MIT
// confidence/ensemble.hpp: CHAT's ensemble of confidence thresholds (Wang & Taylor 2017, section 6.2). K
// members share one confidence model and differ in their threshold T_k; member k votes, with weight T_k, for
// the model's action when the confidence C >= T_k and for the default action a0 otherwise; the action with
// the most votes wins. So the model's action a* wins iff sum_{T_k <= C} T_k > sum_{T_k > C} T_k: for the
// paper's {0.5, 0.6, 0.7, 0.8, 0.9} that is C >= 0.7 (1.8 against 1.7), and the ensemble acts like one
// threshold that sits at the weighted median. (When a* == a0 all votes agree.) It is itself a confidence
// model: predict returns the winner and its vote share, so PPR uses it with threshold 0. Cost: one model
// query and K comparisons; no heap.
#pragma once

#include "chatrl/confidence/model.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::confidence {

template <class Model, std::size_t K>
class ThresholdEnsemble {
  static_assert(K >= 1, "an ensemble needs at least one threshold");

 public:
  using Confidence = typename Model::Confidence;
  static constexpr std::size_t NUM_FEATURES = Model::NUM_FEATURES;
  static constexpr std::size_t NUM_ACTIONS = Model::NUM_ACTIONS;

  constexpr ThresholdEnsemble(const Model& model, std::array<Confidence, K> thresholds,
                              std::size_t default_action) noexcept
      : model_(model),
        thresholds_(thresholds),
        default_action_(default_action < NUM_ACTIONS ? default_action : 0) {}

  template <class S>
  constexpr Prediction<Confidence> predict(const std::array<S, NUM_FEATURES>& x) const noexcept {
    const auto p = model_.predict(x);
    const std::size_t best = p.action < NUM_ACTIONS ? p.action : NUM_ACTIONS - 1;
    Confidence for_best{}, for_default{}, total{};
    for (const auto& t : thresholds_) {
      const Confidence w = t / static_cast<std::int32_t>(K);  // weights summed as a mean: 5 x 0.9 overflows Q1.30
      total += w;
      if (!(p.confidence < t)) {
        for_best += w;
      } else {
        for_default += w;
      }
    }
    if (best == default_action_ || for_default < for_best) return {best, share(for_best, total)};
    return {default_action_, share(for_default, total)};
  }

  constexpr const std::array<Confidence, K>& thresholds() const noexcept { return thresholds_; }

 private:
  static constexpr Confidence share(Confidence votes, Confidence total) noexcept {
    return total > Confidence{} ? votes / total : Confidence{};
  }

  Model model_;
  std::array<Confidence, K> thresholds_;
  std::size_t default_action_;
};

}  // namespace chatrl::confidence
