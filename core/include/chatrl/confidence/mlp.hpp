// SPDX-License-Identifier: MIT
// confidence/mlp.hpp: NNHAT (CHAT section 3): NF -> H1 ReLU -> H2 ReLU -> NA softmax, confidence = the softmax
// maximum. Int8 with the TFLite / CMSIS-NN conventions (research notes embedded-targets.md section 2.4): the
// input is quantised per feature ((x - offset) * multiplier, standardisation folded in, zero point 0); weights
// int8 symmetric per tensor; biases int32 at scale s_in * s_w; accumulators int32; requantisation by a Q31
// multiplier and shift with one rounding (CMSIS_NN_USE_SINGLE_ROUNDING); ReLU is the clamp at the output zero
// point (-128). Deviation from TFLite, for accuracy: the output layer is not requantised to int8; the softmax
// reads its int32 accumulators (scale s_h2 * s_w3) and runs chatrl::exp in Q26, so neither near-ties nor a
// wide logit range cost the int8 logits' 1/255-of-range resolution (measured in tools/chat-train/README.md). The Real instantiation runs
// the same formulas without rounding or clamping: the float reference. Cost: NF*H1 + H1*H2 + H2*NA int8 MACs,
// NA exps, one 64-bit divide; activations on the stack (H1 + H2 + NA bytes), no heap.
#pragma once

#include "chatrl/confidence/model.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/fixed_math.hpp"
#include "chatrl/model_format.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::confidence {

/// A requantisation: real multiplier = multiplier * 2^-(31 + shift), multiplier in [2^30, 2^31).
struct Requant {
  std::int32_t multiplier;
  std::int32_t shift;  ///< total right shift is 31 + shift, in [1, 62]
};

template <std::size_t NumFeatures, std::size_t H1, std::size_t H2, std::size_t NumActions>
struct MlpParams {
  std::array<std::int32_t, NumFeatures> input_offset_raw;  ///< Q16.16: the training mean of each feature
  std::array<Requant, NumFeatures> input_scale;            ///< (x - offset) raw -> int8 input, zero point 0
  std::array<std::int8_t, H1 * NumFeatures> w1;            ///< row-major [out][in]
  std::array<std::int32_t, H1> b1;
  Requant r1;
  std::int32_t zp1;  ///< output zero point of layer 1 (ReLU: -128)
  std::array<std::int8_t, H2 * H1> w2;
  std::array<std::int32_t, H2> b2;
  Requant r2;
  std::int32_t zp2;
  std::array<std::int8_t, NumActions * H2> w3;
  std::array<std::int32_t, NumActions> b3;
  Requant logit_scale;  ///< int32 accumulator difference -> logit difference in raw Q16.16
};

/// Bounds the int8 path is proven for (chat-train's header static_asserts it): every Q31 multiplier normalised
/// to [2^30, 2^31) (so a requantised non-positive logit difference stays non-positive), every total shift
/// 31 + shift in [1, 62], ReLU zero points in [-128, 127]. Weights and biases need no check: the int64
/// accumulators hold any int8 x int32 sum of these sizes.
template <std::size_t NF, std::size_t H1, std::size_t H2, std::size_t NA>
constexpr ModelStatus validate_mlp(const MlpParams<NF, H1, H2, NA>& p) noexcept {
  auto ok = [](Requant r) { return r.multiplier >= (std::int32_t{1} << 30) && r.shift >= -30 && r.shift <= 31; };
  for (const Requant& r : p.input_scale)
    if (!ok(r)) return ModelStatus::parameter_range;
  if (!ok(p.r1) || !ok(p.r2) || !ok(p.logit_scale)) return ModelStatus::parameter_range;
  if (p.zp1 < -128 || p.zp1 > 127 || p.zp2 < -128 || p.zp2 > 127) return ModelStatus::parameter_range;
  return ModelStatus::ok;
}

namespace detail {

/// round(x * m / 2^(31 + shift)), x clamped to int32 first: one 64-bit product, one rounding.
constexpr std::int64_t requantize(std::int64_t x, Requant r) noexcept {
  if (x > INT32_MAX) x = INT32_MAX;
  if (x < INT32_MIN) x = INT32_MIN;
  int s = 31 + r.shift;
  if (s < 1) s = 1;
  if (s > 62) s = 62;
  return chatrl::detail::shift_round<round_nearest>(x * std::int64_t{r.multiplier}, s);
}

constexpr std::int8_t clamp_i8(std::int64_t v, std::int64_t lo) noexcept {
  return static_cast<std::int8_t>(v < lo ? lo : (v > 127 ? 127 : v));
}

/// Size-erased int8 fully connected layer: out[o] = clamp(requant(b[o] + sum (in[i] - zp_in) w[o][i]) + zp_out).
constexpr void fully_connected_s8(const std::int8_t* in, std::size_t n_in, std::int32_t zp_in, const std::int8_t* w,
                                  const std::int32_t* b, std::size_t n_out, Requant r, std::int32_t zp_out,
                                  std::int32_t act_min, std::int8_t* out) noexcept {
  for (std::size_t o = 0; o < n_out; ++o) {
    std::int64_t acc = b[o];  // |acc| <= 255 * 128 * n_in + |b|: int32 for n_in <= 65k (bias checked at export)
    for (std::size_t i = 0; i < n_in; ++i) acc += (std::int64_t{in[i]} - zp_in) * std::int64_t{w[o * n_in + i]};
    out[o] = clamp_i8(requantize(acc, r) + zp_out, act_min);
  }
}

/// Output layer: int32 accumulators acc[o] = b[o] + sum (in[i] - zp_in) w[o][i] (the logits at scale s_in s_w).
constexpr void fully_connected_s32(const std::int8_t* in, std::size_t n_in, std::int32_t zp_in, const std::int8_t* w,
                                   const std::int32_t* b, std::size_t n_out, std::int64_t* acc) noexcept {
  for (std::size_t o = 0; o < n_out; ++o) {
    std::int64_t a = b[o];
    for (std::size_t i = 0; i < n_in; ++i) a += (std::int64_t{in[i]} - zp_in) * std::int64_t{w[o * n_in + i]};
    acc[o] = a;
  }
}

/// Softmax maximum over accumulators acc[0..n): action = first argmax, confidence raw Q1.30.
constexpr void softmax_max_s32(const std::int64_t* acc, std::size_t n, Requant scale, std::size_t& action,
                               std::int32_t& confidence_raw) noexcept {
  using E = Fixed<std::int32_t, 26>;
  constexpr std::int64_t CUT = std::int64_t{24} << 16;
  action = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (acc[i] > acc[action]) action = i;
  std::int64_t sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t diff = acc[i] - acc[action];  // <= 0
    if (diff <= INT32_MIN) continue;                 // beyond requantize's input range: negligible
    const std::int64_t d = requantize(diff, scale);  // logit difference, Q16
    if (d < -CUT) continue;
    sum += exp(E::from_wide_raw(d * 1024)).raw();
  }
  const std::int64_t one = std::int64_t{1} << 26;  // the argmax term, exp(0)
  std::int64_t c = sum > 0 ? chatrl::detail::div_round<truncate>(one * (std::int64_t{1} << 30), sum) : 0;
  if (c > MODEL_CONFIDENCE_ONE_RAW) c = MODEL_CONFIDENCE_ONE_RAW;
  confidence_raw = static_cast<std::int32_t>(c);
}

}  // namespace detail

template <class Conf, std::size_t NumFeatures, std::size_t H1, std::size_t H2, std::size_t NumActions>
class Mlp {
  static_assert(NumFeatures >= 1 && H1 >= 1 && H2 >= 1 && NumActions >= 2, "an MLP classifier needs shapes >= 1, 2 actions");
  static_assert(NumFeatures <= 65535 && H1 <= 65535 && H2 <= 65535, "int32 accumulators: at most 65535 inputs a layer");

 public:
  using Confidence = Conf;
  using Params = MlpParams<NumFeatures, H1, H2, NumActions>;
  static constexpr std::size_t NUM_FEATURES = NumFeatures;
  static constexpr std::size_t NUM_ACTIONS = NumActions;

  constexpr explicit Mlp(const Params& p) noexcept : p_(p) {}

  template <class S>
  constexpr Prediction<Conf> predict(const std::array<S, NumFeatures>& x) const noexcept {
    if constexpr (is_fixed_v<Conf>) {
      const auto acc = logits_s32(x);
      std::size_t a = 0;
      std::int32_t c = 0;
      detail::softmax_max_s32(acc.data(), NumActions, p_.logit_scale, a, c);
      return {a, convert<Conf>(Fixed<std::int32_t, MODEL_CONFIDENCE_FRAC_BITS>::from_raw(c))};
    } else {
      return predict_real(x);
    }
  }

  /// The output accumulators (logits at scale s_h2 s_w3).
  template <class S>
  constexpr std::array<std::int64_t, NumActions> logits_s32(const std::array<S, NumFeatures>& x) const noexcept {
    std::array<std::int8_t, NumFeatures> in{};
    for (std::size_t j = 0; j < NumFeatures; ++j)
      in[j] = detail::clamp_i8(
          detail::requantize(std::int64_t{convert<Q16_16>(x[j]).raw()} - p_.input_offset_raw[j], p_.input_scale[j]),
          -128);
    std::array<std::int8_t, H1> h1{};
    std::array<std::int8_t, H2> h2{};
    std::array<std::int64_t, NumActions> out{};
    detail::fully_connected_s8(in.data(), NumFeatures, 0, p_.w1.data(), p_.b1.data(), H1, p_.r1, p_.zp1, p_.zp1, h1.data());
    detail::fully_connected_s8(h1.data(), H1, p_.zp1, p_.w2.data(), p_.b2.data(), H2, p_.r2, p_.zp2, p_.zp2, h2.data());
    detail::fully_connected_s32(h2.data(), H2, p_.zp2, p_.w3.data(), p_.b3.data(), NumActions, out.data());
    return out;
  }

  constexpr const Params& params() const noexcept { return p_; }

 private:
  template <class S>
  Prediction<Conf> predict_real(const std::array<S, NumFeatures>& x) const noexcept {
    using R = Conf;
    auto mult = [](Requant r) {
      R m = R::from_int(r.multiplier);
      for (int i = 0; i < 31 + r.shift; ++i) m = m / 2;
      return m;
    };
    std::array<R, NumFeatures> in{};
    for (std::size_t j = 0; j < NumFeatures; ++j)
      in[j] = (convert<R>(x[j]) - convert<R>(Q16_16::from_raw(p_.input_offset_raw[j]))) * R::from_int(65536) *
              mult(p_.input_scale[j]);
    auto layer = [&](const auto& a, std::size_t n_in, std::int32_t zp_in, const std::int8_t* w, const std::int32_t* b,
                     auto& out, std::size_t n_out, Requant r, std::int32_t zp_out, bool relu) {
      for (std::size_t o = 0; o < n_out; ++o) {
        R acc = R::from_int(b[o]);
        for (std::size_t i = 0; i < n_in; ++i) acc += (a[i] - R::from_int(zp_in)) * R::from_int(w[o * n_in + i]);
        R v = relu ? acc * mult(r) + R::from_int(zp_out) : acc * mult(r);
        if (relu && v < R::from_int(zp_out)) v = R::from_int(zp_out);
        out[o] = v;
      }
    };
    std::array<R, H1> h1{};
    std::array<R, H2> h2{};
    std::array<R, NumActions> z{};
    layer(in, NumFeatures, 0, p_.w1.data(), p_.b1.data(), h1, H1, p_.r1, p_.zp1, true);
    layer(h1, H1, p_.zp1, p_.w2.data(), p_.b2.data(), h2, H2, p_.r2, p_.zp2, true);
    layer(h2, H2, p_.zp2, p_.w3.data(), p_.b3.data(), z, NumActions, p_.logit_scale, 0, false);  // z in Q16 units
    std::size_t a = 0;
    for (std::size_t i = 1; i < NumActions; ++i)
      if (z[a] < z[i]) a = i;
    R sum{};
    for (std::size_t i = 0; i < NumActions; ++i) sum += exp((z[i] - z[a]) / 65536);
    return {a, R::one() / sum};
  }

  const Params& p_;
};

}  // namespace chatrl::confidence
