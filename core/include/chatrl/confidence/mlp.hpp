// SPDX-License-Identifier: MIT
// confidence/mlp.hpp: NNHAT (CHAT section 3): NF -> H1 ReLU -> H2 ReLU -> NA softmax, confidence = the softmax
// maximum. Int8 with the TFLite / CMSIS-NN conventions (research notes embedded-targets.md section 2.4): the
// input is quantised per feature ((x - offset) * multiplier, standardisation folded in, zero point 0); weights
// int8 symmetric per tensor; biases int32 at scale s_in * s_w; accumulators int32; requantisation by a Q31
// multiplier and shift with one rounding (CMSIS_NN_USE_SINGLE_ROUNDING); ReLU is the clamp at the output zero
// point (-128). As in CMSIS-NN, each layer's input zero point is folded into its bias (b' = b - zp_in sum w,
// at compile time for a header's model), the accumulators are int32 and four output rows share each input load;
// the results equal the int64 formulation's bit for bit (validate_mlp bounds the biases so int32 is exact).
// Deviation from TFLite, for accuracy: the output layer is not requantised to int8; the softmax reads its int32
// accumulators (scale s_h2 * s_w3) and runs chatrl::exp in Q26, so neither near-ties nor a wide logit range
// cost the int8 logits' 1/255-of-range resolution (measured in tools/chat-train/README.md). The Real
// instantiation runs the same formulas without rounding or clamping: the float reference. Cost: NF*H1 + H1*H2 +
// H2*NA int8 MACs, NA exps, one 64 / 32-bit divide (two 32-bit divisions); activations on the stack (H1 + H2 +
// NA bytes), folded biases in the model object (4 (H1 + H2 + NA) bytes), no heap.
#pragma once

#include "chatrl/confidence/model.hpp"
#include "chatrl/detail/arm_dsp.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/fixed_math.hpp"
#include "chatrl/model_format.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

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

namespace detail {

/// |bias| bound that keeps every int32 accumulator of an n_in-input layer exact: |in|, |w|, |zp_in| <= 128, so
/// the folded bias b - zp_in sum w and each partial sum stay within |b| + 2 * 128 * 128 * n_in <= INT32_MAX.
constexpr std::int64_t mlp_bias_limit(std::size_t n_in) noexcept {
  return std::int64_t{INT32_MAX} - std::int64_t{2 * 128 * 128} * static_cast<std::int64_t>(n_in);
}

}  // namespace detail

/// Bounds the int8 path is proven for (chat-train's header static_asserts it): every Q31 multiplier normalised
/// to [2^30, 2^31) (so a requantised non-positive logit difference stays non-positive), every total shift
/// 31 + shift in [1, 62], ReLU zero points in [-128, 127], every bias within detail::mlp_bias_limit of its
/// layer (the int32 accumulators, zero point folded into the bias, then never overflow).
template <std::size_t NF, std::size_t H1, std::size_t H2, std::size_t NA>
constexpr ModelStatus validate_mlp(const MlpParams<NF, H1, H2, NA>& p) noexcept {
  auto ok = [](Requant r) { return r.multiplier >= (std::int32_t{1} << 30) && r.shift >= -30 && r.shift <= 31; };
  for (const Requant& r : p.input_scale)
    if (!ok(r)) return ModelStatus::parameter_range;
  if (!ok(p.r1) || !ok(p.r2) || !ok(p.logit_scale)) return ModelStatus::parameter_range;
  if (p.zp1 < -128 || p.zp1 > 127 || p.zp2 < -128 || p.zp2 > 127) return ModelStatus::parameter_range;
  auto biases_ok = [](const auto& b, std::size_t n_in) {
    for (const std::int32_t v : b)
      if (v > detail::mlp_bias_limit(n_in) || v < -detail::mlp_bias_limit(n_in)) return false;
    return true;
  };
  if (!biases_ok(p.b1, NF) || !biases_ok(p.b2, H1) || !biases_ok(p.b3, H2)) return ModelStatus::parameter_range;
  return ModelStatus::ok;
}

namespace detail {

/// A Requant prepared for a loop: the total right shift s = 31 + shift (clamped to [1, 62]) and 2^(s-1).
struct RequantStep {
  std::int32_t multiplier;
  int shift;
  std::int64_t half;
};

constexpr RequantStep requant_step(Requant r) noexcept {
  int s = 31 + r.shift;
  if (s < 1) s = 1;
  if (s > 62) s = 62;
  return {r.multiplier, s, std::int64_t{1} << (s - 1)};
}

/// round(x * m / 2^s), ties away from zero: exactly chatrl::detail::shift_round<round_nearest>(x * m, s), as
/// floor((p + 2^(s-1) - [p < 0]) / 2^s) with p = x * m (one SMULL). For s >= 32 (every hidden layer) the
/// floor is taken on the high word with a 32-bit shift. |result| < 3 * 2^29 when s >= 32.
constexpr std::int64_t requantize(std::int32_t x, const RequantStep& r) noexcept {
  const std::int64_t p = std::int64_t{x} * r.multiplier;  // |p| < 2^62
  const std::int64_t t = p + r.half + (p >> 63);           // p >> 63 = -[p < 0], without a branch
  if (r.shift >= 32) return static_cast<std::int32_t>(t >> 32) >> (r.shift - 32);
  return t >> r.shift;
}

/// round(x * m / 2^(31 + shift)), x clamped to int32 first: one 64-bit product, one rounding.
constexpr std::int64_t requantize(std::int64_t x, Requant r) noexcept {
  if (x > INT32_MAX) x = INT32_MAX;
  if (x < INT32_MIN) x = INT32_MIN;
  return requantize(static_cast<std::int32_t>(x), requant_step(r));
}

constexpr std::int8_t clamp_i8(std::int64_t v, std::int64_t lo) noexcept {
  return static_cast<std::int8_t>(v < lo ? lo : (v > 127 ? 127 : v));
}

/// An int8 layer's output stage: clamp(requantize(acc) + zp_out, act_min, 127), with the requantised value
/// first saturated to +-3 * 2^29 (no change to the result: int8 clamps it anyway) so the rest is int32.
struct Int8Output {
  RequantStep r;
  std::int32_t zp_out;   ///< clamped to [-128, 127]
  std::int32_t act_min;  ///< clamped to [-128, 127]
  constexpr std::int8_t operator()(std::int32_t acc) const noexcept {
    constexpr std::int64_t LIM = std::int64_t{3} << 29;
    std::int64_t v = requantize(acc, r);
    if (r.shift < 32) v = v > LIM ? LIM : (v < -LIM ? -LIM : v);  // s >= 32: already inside
    const std::int32_t y = static_cast<std::int32_t>(v) + zp_out;
    return static_cast<std::int8_t>(y < act_min ? act_min : (y > 127 ? 127 : y));
  }
};

constexpr std::int32_t clamp_zp(std::int32_t v) noexcept { return v < -128 ? -128 : (v > 127 ? 127 : v); }

constexpr Int8Output int8_output(Requant r, std::int32_t zp_out, std::int32_t act_min) noexcept {
  return {requant_step(r), clamp_zp(zp_out), clamp_zp(act_min)};
}

/// The input zero point folded into the bias (as CMSIS-NN does): b'[o] = b[o] - zp_in sum_i w[o][i], clamped
/// to +-(INT32_MAX - 128 * 128 * n_in), which changes nothing for validated biases and keeps every int32
/// accumulator of fully_connected exact for any. Computed once (at compile time for a header's model).
constexpr void fold_bias(const std::int8_t* w, const std::int32_t* b, std::size_t n_in, std::size_t n_out,
                         std::int32_t zp_in, std::int32_t* out) noexcept {
  const std::int64_t lim = std::int64_t{INT32_MAX} - std::int64_t{128 * 128} * static_cast<std::int64_t>(n_in);
  const std::int64_t zp = clamp_zp(zp_in);
  for (std::size_t o = 0; o < n_out; ++o) {
    std::int64_t sum = 0;
    for (std::size_t i = 0; i < n_in; ++i) sum += w[o * n_in + i];
    std::int64_t v = std::int64_t{b[o]} - zp * sum;
    v = v > lim ? lim : (v < -lim ? -lim : v);
    out[o] = static_cast<std::int32_t>(v);
  }
}

/// The generic loop of fully_connected (below): four output rows per pass, so each input load serves four
/// multiply-adds, and the last n_out % 4 rows one at a time.
template <class NIn, class NOut, class Sink>
constexpr void fully_connected_generic(const std::int8_t* in, NIn n_in, const std::int8_t* w, const std::int32_t* bias,
                                       NOut n_out, const Sink& sink) noexcept {
  const std::size_t full = n_out - n_out % 4;
  for (std::size_t o = 0; o < full; o += 4) {
    const std::int8_t* w0 = w + o * n_in;
    const std::int8_t* w1 = w0 + n_in;
    const std::int8_t* w2 = w1 + n_in;
    const std::int8_t* w3 = w2 + n_in;
    std::int32_t a0 = bias[o], a1 = bias[o + 1], a2 = bias[o + 2], a3 = bias[o + 3];
    for (std::size_t i = 0; i < n_in; ++i) {
      const std::int32_t v = in[i];
      a0 += v * w0[i];
      a1 += v * w1[i];
      a2 += v * w2[i];
      a3 += v * w3[i];
    }
    sink(o, a0);
    sink(o + 1, a1);
    sink(o + 2, a2);
    sink(o + 3, a3);
  }
  if (full == n_out) return;
  for (std::size_t o = full; o < n_out; ++o) {
    const std::int8_t* w0 = w + o * n_in;
    std::int32_t a0 = bias[o];
    for (std::size_t i = 0; i < n_in; ++i) a0 += std::int32_t{in[i]} * w0[i];
    sink(o, a0);
  }
}

/// The layer of fully_connected (below) on the Armv7E-M DSP: SMLAD does two int8 MACs, so each group of four
/// inputs is one word load and two SXTB16s (lanes 0, 2 and 1, 3), shared by four output rows, each of which adds
/// one word load, two SXTB16s and two SMLADs (CMSIS-NN's arm_nn_vec_mat_mult_t_s8 scheme); the last n_out % 4
/// rows one at a time. The last t = n_in % 4 inputs are one more group, the word at n_in - 4 (inside the row,
/// no padding): its input word has the 4 - t low lanes zeroed (once per block of rows), so each row's word at the same
/// offset adds exactly its last t products (the zero lanes cancel the row's other weights). Layers of fewer than
/// four inputs take the generic loop. Dsp is DspNative (the instructions) or DspPortable (their C++ model, for
/// host tests). Same numbers as the generic loop: every partial sum of a validated layer fits int32 (fold_bias),
/// so the order of the additions cannot change the int32 result.
template <class Dsp, class NIn, class NOut, class Sink>
void fully_connected_packed(const std::int8_t* in, NIn n_in, const std::int8_t* w, const std::int32_t* bias,
                            NOut n_out, const Sink& sink) noexcept {
  if (n_in < 4) {
    fully_connected_generic(in, n_in, w, bias, n_out, sink);
    return;
  }
  const std::size_t n4 = n_in - n_in % 4, t = n_in % 4, at = n_in - 4;
  auto mac4 = [](const std::int8_t* row, std::uint32_t x02, std::uint32_t x13, std::int32_t acc) {
    const std::uint32_t v = Dsp::read_s8x4(row);
    return Dsp::smlad(x13, Dsp::sxtb16_ror8(v), Dsp::smlad(x02, Dsp::sxtb16(v), acc));
  };
  // The tail's input word is read again per block of rows: kept across the group loop it spills the
  // accumulators (measured). No captures: with constant sizes t and at are constants, and Clang flags them.
  auto tail_x = [](const std::int8_t* x, std::size_t tn) { return Dsp::read_s8x4(x) & (~0U << ((32 - 8 * tn) & 31)); };
  auto tail = [](std::size_t tn, const std::int8_t* row, std::uint32_t t02, std::uint32_t t13, std::int32_t acc) {
    const std::uint32_t v = Dsp::read_s8x4(row);
    if (tn == 1) return Dsp::smlad(t13, Dsp::sxtb16_ror8(v), acc);  // only lane 3: t02 = 0
    return Dsp::smlad(t13, Dsp::sxtb16_ror8(v), Dsp::smlad(t02, Dsp::sxtb16(v), acc));
  };
  const std::size_t full = n_out - n_out % 4;
  for (std::size_t o = 0; o < full; o += 4) {
    const std::int8_t* w0 = w + o * n_in;
    std::int32_t a0 = bias[o], a1 = bias[o + 1], a2 = bias[o + 2], a3 = bias[o + 3];
    for (std::size_t i = 0; i < n4; i += 4) {
      const std::uint32_t x = Dsp::read_s8x4(in + i);
      const std::uint32_t x02 = Dsp::sxtb16(x), x13 = Dsp::sxtb16_ror8(x);
      a0 = mac4(w0 + i, x02, x13, a0);
      a1 = mac4(w0 + n_in + i, x02, x13, a1);
      a2 = mac4(w0 + 2 * n_in + i, x02, x13, a2);
      a3 = mac4(w0 + 3 * n_in + i, x02, x13, a3);
    }
    if (t != 0) {
      const std::uint32_t xt = tail_x(in + at, t), t02 = Dsp::sxtb16(xt), t13 = Dsp::sxtb16_ror8(xt);
      a0 = tail(t, w0 + at, t02, t13, a0);
      a1 = tail(t, w0 + n_in + at, t02, t13, a1);
      a2 = tail(t, w0 + 2 * n_in + at, t02, t13, a2);
      a3 = tail(t, w0 + 3 * n_in + at, t02, t13, a3);
    }
    sink(o, a0);
    sink(o + 1, a1);
    sink(o + 2, a2);
    sink(o + 3, a3);
  }
  for (std::size_t o = full; o < n_out; ++o) {
    const std::int8_t* w0 = w + o * n_in;
    std::int32_t a0 = bias[o];
    for (std::size_t i = 0; i < n4; i += 4) {
      const std::uint32_t x = Dsp::read_s8x4(in + i);
      a0 = mac4(w0 + i, Dsp::sxtb16(x), Dsp::sxtb16_ror8(x), a0);
    }
    if (t != 0) {
      const std::uint32_t xt = tail_x(in + at, t);
      a0 = tail(t, w0 + at, Dsp::sxtb16(xt), Dsp::sxtb16_ror8(xt), a0);
    }
    sink(o, a0);
  }
}

/// Size-erased int8 fully connected layer on folded biases: sink(o, acc[o]) with acc[o] = bias[o] + sum_i in[i]
/// w[o][i] in int32 (= b[o] + sum (in[i] - zp_in) w[o][i], exactly). On a DSP target (HAS_ARM_DSP) the packed
/// kernel above; elsewhere, and in constant evaluation, four output rows per pass, so each input load serves four
/// multiply-adds, and the last n_out % 4 rows one at a time. Sizes are std::size_t (host tools) or
/// std::integral_constant (a header's model: the row offsets become constants): one body, the same numbers.
template <class NIn, class NOut, class Sink>
constexpr void fully_connected(const std::int8_t* in, NIn n_in, const std::int8_t* w, const std::int32_t* bias,
                               NOut n_out, const Sink& sink) noexcept {
  if constexpr (chatrl::detail::HAS_ARM_DSP) {
    if (!__builtin_is_constant_evaluated()) {
      fully_connected_packed<chatrl::detail::DspNative>(in, n_in, w, bias, n_out, sink);
      return;
    }
  }
  fully_connected_generic(in, n_in, w, bias, n_out, sink);
}

/// out[o] = stage(acc[o]) for o < n, Int8Output's numbers: when the total shift is >= 32 (every hidden layer), the
/// test is taken once for the layer and requantize's high-word form inlined into the loop (one SMULL, the rounding
/// add, two shifts, zero point and clamp per output) instead of a call per output.
constexpr void int8_outputs(const std::int32_t* acc, std::size_t n, const Int8Output& stage, std::int8_t* out) noexcept {
  if (stage.r.shift < 32) {
    for (std::size_t o = 0; o < n; ++o) out[o] = stage(acc[o]);
    return;
  }
  // locals: the int8 stores below may alias anything, so fields read in the loop would be reloaded per output
  const int s = stage.r.shift - 32;
  const std::int32_t m = stage.r.multiplier, zp = stage.zp_out, lo = stage.act_min;
  const std::int64_t half = stage.r.half;
  for (std::size_t o = 0; o < n; ++o) {
    const std::int64_t p = std::int64_t{acc[o]} * m;  // as requantize, s >= 32: + 2^(s-1) - [p < 0], then floor
    const std::int32_t y = (static_cast<std::int32_t>((p + half + (p >> 63)) >> 32) >> s) + zp;
    out[o] = static_cast<std::int8_t>(y < lo ? lo : (y > 127 ? 127 : y));
  }
}

/// Hidden layer: out[o] = clamp(requant(b'[o] + sum in[i] w[o][i]) + zp_out, act_min, 127).
constexpr void fully_connected_s8(const std::int8_t* in, std::size_t n_in, const std::int8_t* w,
                                  const std::int32_t* bias, std::size_t n_out, Int8Output stage,
                                  std::int8_t* out) noexcept {
  fully_connected(in, n_in, w, bias, n_out, [out, stage](std::size_t o, std::int32_t acc) { out[o] = stage(acc); });
}

/// Output layer: the int32 accumulators acc[o] = b'[o] + sum in[i] w[o][i] (the logits at scale s_in s_w).
constexpr void fully_connected_s32(const std::int8_t* in, std::size_t n_in, const std::int8_t* w,
                                   const std::int32_t* bias, std::size_t n_out, std::int32_t* acc) noexcept {
  fully_connected(in, n_in, w, bias, n_out, [acc](std::size_t o, std::int32_t a) { acc[o] = a; });
}

/// Softmax maximum over accumulators acc[0..n): action = first argmax, confidence raw Q1.30.
constexpr void softmax_max_s32(const std::int32_t* acc, std::size_t n, Requant scale, std::size_t& action,
                               std::int32_t& confidence_raw) noexcept {
  using E = Fixed<std::int32_t, 26>;
  constexpr std::int64_t CUT = EXP_Q26_ZERO_CUT;  // beyond it a term's exp is 0 raw: skipping it changes nothing
  const RequantStep step = requant_step(scale);
  action = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (acc[i] > acc[action]) action = i;
  std::int64_t sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t diff = std::int64_t{acc[i]} - acc[action];  // <= 0
    if (diff <= INT32_MIN) continue;                 // beyond requantize's input range: negligible
    const std::int64_t d = requantize(static_cast<std::int32_t>(diff), step);  // logit difference, Q16
    if (d < -CUT) continue;
    sum += exp(E::from_wide_raw(d * 1024)).raw();
  }
  // exp(0) = 2^26 (the argmax term) over the sum: floor(2^56 / sum), sum in [2^26, n 2^26].
  std::int64_t c = sum > 0 ? static_cast<std::int64_t>(chatrl::detail::div_u64((std::uint64_t{1} << 56),
                                                                                 static_cast<std::uint64_t>(sum)))
                           : 0;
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

  /// Folds each layer's input zero point into its bias (detail::fold_bias) and prepares the input scales: at
  /// compile time for a header's constexpr model, so the device reads them from flash.
  constexpr explicit Mlp(const Params& p) noexcept : p_(p) {
    detail::fold_bias(p.w1.data(), p.b1.data(), NumFeatures, H1, 0, b1_.data());
    detail::fold_bias(p.w2.data(), p.b2.data(), H1, H2, p.zp1, b2_.data());
    detail::fold_bias(p.w3.data(), p.b3.data(), H2, NumActions, p.zp2, b3_.data());
    for (std::size_t j = 0; j < NumFeatures; ++j) in_step_[j] = detail::requant_step(p.input_scale[j]);
  }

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
  constexpr std::array<std::int32_t, NumActions> logits_s32(const std::array<S, NumFeatures>& x) const noexcept {
    if constexpr (chatrl::detail::HAS_ARM_DSP) {
      if (!__builtin_is_constant_evaluated()) return logits_packed<chatrl::detail::DspNative>(x);
    }
    std::array<std::int8_t, NumFeatures> in{};
    quantize_input(x, in);
    std::array<std::int8_t, H1> h1{};
    std::array<std::int8_t, H2> h2{};
    std::array<std::int32_t, NumActions> out{};
    using NF = std::integral_constant<std::size_t, NumFeatures>;
    using N1 = std::integral_constant<std::size_t, H1>;
    using N2 = std::integral_constant<std::size_t, H2>;
    using NA = std::integral_constant<std::size_t, NumActions>;
    const detail::Int8Output s1 = detail::int8_output(p_.r1, p_.zp1, p_.zp1);
    const detail::Int8Output s2 = detail::int8_output(p_.r2, p_.zp2, p_.zp2);
    std::array<std::int32_t, (H1 > H2 ? H1 : H2)> acc{};  // a layer's accumulators, then its requantisation loop
    auto to_acc = [&acc](std::size_t o, std::int32_t a) { acc[o] = a; };
    detail::fully_connected(in.data(), NF{}, p_.w1.data(), b1_.data(), N1{}, to_acc);
    detail::int8_outputs(acc.data(), H1, s1, h1.data());
    detail::fully_connected(h1.data(), N1{}, p_.w2.data(), b2_.data(), N2{}, to_acc);
    detail::int8_outputs(acc.data(), H2, s2, h2.data());
    detail::fully_connected(h2.data(), N2{}, p_.w3.data(), b3_.data(), NA{},
                            [&out](std::size_t o, std::int32_t a) { out[o] = a; });
    return out;
  }

  /// logits_s32 on the packed DSP kernel (detail::fully_connected_packed<Dsp>), the same numbers: not constexpr,
  /// so the activation and accumulator buffers are left uninitialised (each is written before it is read),
  /// which saves zeroing 4 max(H1, H2) + NF + H1 + H2 bytes a call. Dsp: DspNative on a DSP target, DspPortable
  /// on the host (tests).
  template <class Dsp, class S>
  std::array<std::int32_t, NumActions> logits_packed(const std::array<S, NumFeatures>& x) const noexcept {
    std::array<std::int8_t, NumFeatures> in;
    quantize_input(x, in);
    std::array<std::int8_t, H1> h1;
    std::array<std::int8_t, H2> h2;
    std::array<std::int32_t, NumActions> out;
    std::array<std::int32_t, (H1 > H2 ? H1 : H2)> acc;
    using NF = std::integral_constant<std::size_t, NumFeatures>;
    using N1 = std::integral_constant<std::size_t, H1>;
    using N2 = std::integral_constant<std::size_t, H2>;
    using NA = std::integral_constant<std::size_t, NumActions>;
    const detail::Int8Output s1 = detail::int8_output(p_.r1, p_.zp1, p_.zp1);
    const detail::Int8Output s2 = detail::int8_output(p_.r2, p_.zp2, p_.zp2);
    auto to_acc = [&acc](std::size_t o, std::int32_t a) { acc[o] = a; };
    detail::fully_connected_packed<Dsp>(in.data(), NF{}, p_.w1.data(), b1_.data(), N1{}, to_acc);
    detail::int8_outputs(acc.data(), H1, s1, h1.data());
    detail::fully_connected_packed<Dsp>(h1.data(), N1{}, p_.w2.data(), b2_.data(), N2{}, to_acc);
    detail::int8_outputs(acc.data(), H2, s2, h2.data());
    detail::fully_connected_packed<Dsp>(h2.data(), N2{}, p_.w3.data(), b3_.data(), NA{},
                                        [&out](std::size_t o, std::int32_t a) { out[o] = a; });
    return out;
  }

  constexpr const Params& params() const noexcept { return p_; }

 private:
  /// in[j] = the int8 input: requantize(x_j - offset_j, scale_j), the difference saturated to int32 first.
  template <class S>
  constexpr void quantize_input(const std::array<S, NumFeatures>& x, std::array<std::int8_t, NumFeatures>& in) const noexcept {
    for (std::size_t j = 0; j < NumFeatures; ++j)
      in[j] = detail::clamp_i8(
          detail::requantize(chatrl::detail::sub_sat(chatrl::detail::model_input_raw(x[j]), p_.input_offset_raw[j]),
                             in_step_[j]),
          -128);
  }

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
  std::array<std::int32_t, H1> b1_{};  ///< the biases with the input zero point folded in (fold_bias)
  std::array<std::int32_t, H2> b2_{};
  std::array<std::int32_t, NumActions> b3_{};
  std::array<detail::RequantStep, NumFeatures> in_step_{};  ///< input_scale prepared once (requant_step)
};

}  // namespace chatrl::confidence
