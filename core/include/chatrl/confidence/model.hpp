// SPDX-License-Identifier: MIT
// confidence/model.hpp: the confidence-model interface that PPR queries (CHAT section 3). A model maps a
// state to its best action and a confidence in [0, 1]: the Gaussian posterior (GPHAT), the softmax
// maximum (NNHAT) or the leaf accuracy (DTHAT). Static interface, no virtual calls:
//   using Confidence = ...;                        // a Fixed or Real type holding [0, 1]
//   static constexpr std::size_t NUM_FEATURES, NUM_ACTIONS;
//   template <class S> Prediction<Confidence> predict(const std::array<S, NUM_FEATURES>& x) const noexcept;
// predict is total: any input (huge, saturated) yields an action < NUM_ACTIONS and a confidence in [0, 1].
// StumpModel below is the smallest model that satisfies it, for tests and examples.
#pragma once

#include "chatrl/fixed.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

namespace chatrl::confidence {

/// Softmax and posterior terms are exp(d) in Q26 (fixed_math's exp on Fixed<int32, 26>) of a Q16 difference d <= 0
/// to the maximum: for every d <= -1226505 / 2^16 = -18.71498 that exp is exactly 0 raw, and for every d above it
/// it is not (tests/core/test_gaussian_kernel.cpp checks every raw value from -24 up). A term further than this
/// below the maximum adds exactly nothing, so kernels may skip it.
inline constexpr std::int64_t EXP_Q26_ZERO_CUT = 1226504;

template <class Confidence>
struct Prediction {
  std::size_t action = 0;
  Confidence confidence{};
};

/// A one-split rule: x[FEATURE] < cut gives (below_action, below_confidence), else the other pair.
template <class Conf, std::size_t NumFeatures, std::size_t NumActions, std::size_t Feature>
class StumpModel {
  static_assert(Feature < NumFeatures, "the split feature must be one of the model's features");

 public:
  using Confidence = Conf;
  static constexpr std::size_t NUM_FEATURES = NumFeatures;
  static constexpr std::size_t NUM_ACTIONS = NumActions;

  constexpr StumpModel(Q16_16 cut, std::size_t below_action, Conf below_conf, std::size_t above_action,
                       Conf above_conf) noexcept
      : cut_(cut),
        below_{below_action < NumActions ? below_action : 0, below_conf},
        above_{above_action < NumActions ? above_action : 0, above_conf} {}

  template <class S>
  constexpr Prediction<Conf> predict(const std::array<S, NumFeatures>& x) const noexcept {
    return convert<Q16_16>(x[Feature]) < cut_ ? below_ : above_;
  }

 private:
  Q16_16 cut_;
  Prediction<Conf> below_;
  Prediction<Conf> above_;
};

}  // namespace chatrl::confidence
