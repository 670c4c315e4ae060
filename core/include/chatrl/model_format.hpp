// SPDX-License-Identifier: MIT
// model_format.hpp: the layout contract between chat-train's generated model headers and the core evaluators.
// MODEL_FORMAT_VERSION bumps whenever a layout below changes; every generated header static_asserts that its
// FORMAT_VERSION equals it, so a stale header fails to compile instead of mis-evaluating.
// Format 1 (all values integers; floats appear in comments only):
//   inputs       raw Q16.16 (int32): every model converts its state vector with convert<Q16_16>, and the
//                trainer fits on the demonstration already rounded to Q16.16, so host and device see one grid.
//   confidence   raw Q1.30 (int32) in [0, 2^30], read as chatrl::Probability (Q1.30, truncating).
//   tree         confidence::TreeNode[NUM_NODES] (8 bytes each) in pre-order: a decision node sends
//                x[feature] <= threshold (raw Q16.16) to node i + 1 and otherwise to node `next`, with next > i;
//                a leaf (feature == TREE_LEAF) holds its action in `next` and its confidence in `value`.
//   gaussian     per cluster: action, selectable flag, mean (raw Q16.16), lower-triangular whitening factor W
//                with W^T W = Sigma^-1 (raw Q(W_FRAC_BITS), row-major packed), log weight
//                ln P(cluster) - 1/2 ln|2 pi Sigma| (raw Q16.16); see confidence/gaussian.hpp.
//   mlp          TFLite/CMSIS-NN int8: per-feature input quantisation (standardisation folded in), int8
//                weights (symmetric, per tensor), int32 biases, Q31 multiplier + shift per layer, ReLU as a
//                clamp at the output zero point; see confidence/mlp.hpp.
// Each header also carries ModelInfo (below), a sha256 of the training input and check vectors.
#pragma once

#include "chatrl/fixed.hpp"

#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace chatrl {

inline constexpr std::uint32_t MODEL_FORMAT_VERSION = 1;

/// Fixed-point formats of format 1 (input Q16.16, confidence Q1.30).
inline constexpr int MODEL_INPUT_FRAC_BITS = 16;
inline constexpr int MODEL_CONFIDENCE_FRAC_BITS = 30;
inline constexpr std::int32_t MODEL_CONFIDENCE_ONE_RAW = std::int32_t{1} << MODEL_CONFIDENCE_FRAC_BITS;
/// The confidence type of generated models: Q1.30, truncating; the same type as chatrl::Probability (ppr.hpp),
/// so a model plugs into Ppr<Probability, Probability> with no conversion.
using ModelConfidence = Fixed<std::int32_t, MODEL_CONFIDENCE_FRAC_BITS, saturate, truncate>;

enum class ModelKind : std::uint8_t { tree, gaussian, mlp };

constexpr const char* to_string(ModelKind k) noexcept {
  switch (k) {
    case ModelKind::tree: return "tree";
    case ModelKind::gaussian: return "gaussian";
    case ModelKind::mlp: return "mlp";
  }
  return "invalid model kind";
}

/// What a generated model header's constexpr parameters failed on (static_assert reports to_string of it).
enum class ModelStatus : std::uint8_t {
  ok,
  shape_mismatch,     ///< an array's size disagrees with the model's shape constants
  feature_index,      ///< a feature index >= NUM_FEATURES
  action_index,       ///< an action id >= NUM_ACTIONS
  child_index,        ///< a tree child outside the node array or not after its parent (would loop)
  confidence_range,   ///< a confidence outside [0, 1]
  parameter_range,    ///< a parameter outside the range the evaluator's arithmetic is proven for
  no_output,          ///< no selectable cluster/leaf: the model could never answer
};

constexpr const char* to_string(ModelStatus s) noexcept {
  switch (s) {
    case ModelStatus::ok: return "ok";
    case ModelStatus::shape_mismatch: return "shape mismatch";
    case ModelStatus::feature_index: return "feature index out of range";
    case ModelStatus::action_index: return "action id out of range";
    case ModelStatus::child_index: return "tree child index out of range or not after its parent";
    case ModelStatus::confidence_range: return "confidence outside [0, 1]";
    case ModelStatus::parameter_range: return "parameter outside the evaluator's proven range";
    case ModelStatus::no_output: return "model has no selectable output";
  }
  return "invalid model status";
}

/// The constexpr description every generated header carries as `info`.
struct ModelInfo {
  ModelKind kind;
  std::uint32_t format_version;
  std::size_t num_features;
  std::size_t num_actions;
  int input_frac_bits;            ///< MODEL_INPUT_FRAC_BITS
  int confidence_frac_bits;       ///< MODEL_CONFIDENCE_FRAC_BITS
  std::int32_t threshold_raw;     ///< default confidence threshold T (raw Q1.30): the paper's value for the kind
  const char* name;               ///< the namespace name chat-train was given
  const char* input_sha256;       ///< sha256 of the training file's bytes, lower-case hex
  const char* options;            ///< the fit options that matter for reproducing the model
};

namespace detail {

/// A state variable as the models read it: raw Q16.16 (format 1's inputs), i.e. convert<Q16_16>(v).raw(), with
/// the identity spelled out so that no build leaves a call per feature for it.
template <class S>
constexpr std::int32_t model_input_raw(const S& v) noexcept {
  if constexpr (std::is_same_v<S, Q16_16>) {
    return v.raw();
  } else {
    return convert<Q16_16>(v).raw();
  }
}

/// floor(n / d), d > 0, exact. When d < 2^32 and the quotient fits 32 bits (every model's softmax
/// normalisation) by two 32-bit divisions on 16-bit digits (Hacker's Delight, divlu), which Cortex-M3/M4 run
/// in hardware; otherwise the 64-bit divide. The evaluators' one shared piece of integer arithmetic.
constexpr std::uint64_t div_u64(std::uint64_t n, std::uint64_t d) noexcept {
  constexpr std::uint32_t B = 65536;
  if (d == 0) return 0;
  const auto u1 = static_cast<std::uint32_t>(n >> 32), u0 = static_cast<std::uint32_t>(n);
  if ((d >> 32) != 0 || u1 >= d) return n / d;
  auto v = static_cast<std::uint32_t>(d);
  int s = 0;  // leading zeros of v, by halving
  if (v <= 0xFFFFU) { s += 16; v <<= 16; }
  if (v <= 0xFFFFFFU) { s += 8; v <<= 8; }
  if (v <= 0xFFFFFFFU) { s += 4; v <<= 4; }
  if (v <= 0x3FFFFFFFU) { s += 2; v <<= 2; }
  if (v <= 0x7FFFFFFFU) { s += 1; v <<= 1; }
  const std::uint32_t vn1 = v >> 16, vn0 = v & 0xFFFFU;
  const std::uint32_t un32 = s == 0 ? u1 : (u1 << s) | (u0 >> (32 - s));
  const std::uint32_t un10 = u0 << s, un1 = un10 >> 16, un0 = un10 & 0xFFFFU;
  std::uint32_t q1 = un32 / vn1, rhat = un32 - q1 * vn1;
  while (q1 >= B || q1 * vn0 > (rhat << 16) + un1) {  // at most twice
    --q1;
    rhat += vn1;
    if (rhat >= B) break;
  }
  const std::uint32_t un21 = (un32 << 16) + un1 - q1 * v;
  std::uint32_t q0 = un21 / vn1;
  rhat = un21 - q0 * vn1;
  while (q0 >= B || q0 * vn0 > (rhat << 16) + un0) {
    --q0;
    rhat += vn1;
    if (rhat >= B) break;
  }
  return (std::uint64_t{q1} << 16) + q0;
}

}  // namespace detail

}  // namespace chatrl
