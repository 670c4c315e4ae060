// SPDX-License-Identifier: MIT
// confidence/gaussian.hpp: GPHAT (CHAT section 3, eq. (1)): one Gaussian per EM cluster of each action's
// demonstrations. g_c(x) = ln P(c) - 1/2 ln|2 pi Sigma_c| - 1/2 r_c^2, r_c = |W_c (x - mu_c)| with W_c^T W_c =
// Sigma_c^-1 (W lower triangular). Eq. (1)'s C_c = exp(2 g_c); the default confidence is the posterior over all
// clusters of all actions, exp(g_c*) / sum_c exp(g_c), computed in log space (research notes chat-method.md
// section 5.4); the action is that of the best selectable cluster c*. Fixed path: integer only; per row of W an
// exact int64 sum of int32 products and one rounding. A header's model (up to 16 features) precomputes per row
// half - W mu and the box of inputs no clamp touches: inside it a row sums W x from the inputs (unrolled, LDRD/SMLAL
// pairs, SMMULR square, 32-bit budget: about 9 instructions of overhead a row on the M4); elsewhere d = x - mu,
// clamped, once per cluster. A cluster stops early once it provably cannot change the decision or the confidence
// (exact); the posterior reads only the clusters not stopped; one 64 / 32-bit divide. Real instantiation: the same
// formulas in floating point (the reference). Cost: at most NUM_CLUSTERS * NF (NF + 1) / 2 multiply-adds and
// NUM_CLUSTERS exps; no heap; the fast path's table is 8 NF (NUM_CLUSTERS + 1) bytes (2.9 KiB for 27 x 13).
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
#include <utility>

namespace chatrl::confidence {

/// How the cluster scores become a confidence (chat-method.md section 5.4 and its ablations).
enum class GaussianConfidence : std::uint8_t {
  posterior_cluster,  ///< default: posterior of the best cluster among all clusters
  posterior_action,   ///< posterior summed over the best cluster's action
  literal_softmax,    ///< C_c / sum C: eq. (1) normalised (temperature 1/2)
  literal_raw,        ///< eq. (1) itself, exp(2 g_c*), clamped to [0, 1]
};

constexpr const char* to_string(GaussianConfidence m) noexcept {
  switch (m) {
    case GaussianConfidence::posterior_cluster: return "posterior_cluster";
    case GaussianConfidence::posterior_action: return "posterior_action";
    case GaussianConfidence::literal_softmax: return "literal_softmax";
    case GaussianConfidence::literal_raw: return "literal_raw";
  }
  return "invalid mode";
}

/// The exported parameters, flat so the size-erased kernels below read them through plain pointers.
/// mean_raw[c * NF + j]; whiten_raw[c * TRI + k (k + 1) / 2 + j] holds W_c[k][j], j <= k.
template <std::size_t NumFeatures, std::size_t NumClusters>
struct GaussianParams {
  static constexpr std::size_t TRI = NumFeatures * (NumFeatures + 1) / 2;
  std::array<std::uint16_t, NumClusters> action;
  std::array<std::uint8_t, NumClusters> selectable;               ///< 0: background cluster (one-vs-all "rest")
  std::array<std::int32_t, NumClusters> log_weight_raw;           ///< ln P(c) - 1/2 ln|2 pi Sigma_c|, Q16.16
  std::array<std::int32_t, NumClusters * NumFeatures> mean_raw;   ///< Q16.16
  std::array<std::int32_t, NumClusters * TRI> whiten_raw;         ///< Q(WFrac)
};

/// Bounds the fixed path is proven for: W_FRAC in [4, 30], |log weight| <= 2^30 raw, diagonal of W > 0.
template <std::size_t NumActions, int WFrac, std::size_t NF, std::size_t NC>
constexpr ModelStatus validate_gaussian(const GaussianParams<NF, NC>& p) noexcept {
  if (WFrac < 4 || WFrac > 30) return ModelStatus::parameter_range;
  constexpr std::size_t TRI = GaussianParams<NF, NC>::TRI;
  bool any = false;
  for (std::size_t c = 0; c < NC; ++c) {
    if (p.action[c] >= NumActions) return ModelStatus::action_index;
    if (p.selectable[c] > 1) return ModelStatus::parameter_range;
    any = any || p.selectable[c] == 1;
    if (p.log_weight_raw[c] > (std::int32_t{1} << 30) || p.log_weight_raw[c] < -(std::int32_t{1} << 30))
      return ModelStatus::parameter_range;
    for (std::size_t k = 0; k < NF; ++k)
      if (p.whiten_raw[c * TRI + k * (k + 1) / 2 + k] <= 0) return ModelStatus::parameter_range;
  }
  return any ? ModelStatus::ok : ModelStatus::no_output;
}

namespace detail {

/// Size-erased view of a Gaussian model: what the kernels need, with run-time sizes (the host trainer calls
/// the same kernels, so its "fixed" numbers are the device's, bit for bit).
struct GaussianView {
  std::size_t num_features, num_actions, num_clusters;
  int w_frac;
  GaussianConfidence mode;
  const std::uint16_t* action;
  const std::uint8_t* selectable;
  const std::int32_t* log_weight_raw;
  const std::int32_t* mean_raw;
  const std::int32_t* whiten_raw;
};

constexpr std::int64_t clamp64(std::int64_t v, std::int64_t lim) noexcept {
  return v > lim ? lim : (v < -lim ? -lim : v);
}

inline constexpr int GAUSSIAN_Z_FRAC = 20;  ///< W (x - mu) in Q20; saturates at +-2^11 whitened units
inline constexpr std::int64_t GAUSSIAN_CUT = std::int64_t{24} << 16;  ///< exp(-24) = 3.8e-11: below the Q1.30 LSB
/// The pruning distance (EXP_Q26_ZERO_CUT): a cluster more than this far below the running maximum adds exactly
/// nothing to the posterior, in either scale (softmax doubles d).
inline constexpr std::int64_t GAUSSIAN_PRUNE_CUT = EXP_Q26_ZERO_CUT;
/// The score of a cluster the pruned kernel stopped early: below every use (exp underflow, never the best).
inline constexpr std::int64_t GAUSSIAN_PRUNED = INT64_MIN / 4;
/// A header's model of up to this many features has its rows unrolled (NF (NF + 1) / 2 multiply-adds of code:
/// about 2 KiB of flash at 13); larger ones take the loop.
inline constexpr std::size_t GAUSSIAN_UNROLL_MAX = 16;
/// Host kernels keep x - mu for at most this many features on the stack (more: recomputed per term, same values).
inline constexpr std::size_t GAUSSIAN_SCRATCH = 64;

/// The clamp of d = x - mu (raw Q16.16): 2^27 (2048 units) for up to 32 features, halved per doubling beyond,
/// so a row's int64 sum of nf products W d (|W| < 2^31) cannot overflow.
constexpr std::int32_t gaussian_d_limit(std::size_t nf) noexcept {
  std::int32_t lim = std::int32_t{1} << 27;
  for (std::size_t n = 32; n < nf && lim > 1; n *= 2) lim /= 2;
  return lim;
}

/// acc + sum_{j < n} w[j] d[j], exact in int64. A row of up to 16 terms jumps into an unrolled chain at its
/// length (Duff's device): per term two loads at constant offsets and one SMLAL, no loop counter, one jump a row
/// (GCC -Os compiles the loop to 6 instructions a term). Longer rows loop. The sum is exact: order is free.
constexpr std::int64_t gaussian_row_dot(const std::int32_t* w, const std::int32_t* d, std::size_t n,
                                        std::int64_t acc) noexcept {
  if (n > 16) {
    for (std::size_t j = 0; j < n; ++j) acc += std::int64_t{w[j]} * d[j];
    return acc;
  }
  switch (n) {
    case 16: acc += std::int64_t{w[15]} * d[15]; [[fallthrough]];
    case 15: acc += std::int64_t{w[14]} * d[14]; [[fallthrough]];
    case 14: acc += std::int64_t{w[13]} * d[13]; [[fallthrough]];
    case 13: acc += std::int64_t{w[12]} * d[12]; [[fallthrough]];
    case 12: acc += std::int64_t{w[11]} * d[11]; [[fallthrough]];
    case 11: acc += std::int64_t{w[10]} * d[10]; [[fallthrough]];
    case 10: acc += std::int64_t{w[9]} * d[9]; [[fallthrough]];
    case 9: acc += std::int64_t{w[8]} * d[8]; [[fallthrough]];
    case 8: acc += std::int64_t{w[7]} * d[7]; [[fallthrough]];
    case 7: acc += std::int64_t{w[6]} * d[6]; [[fallthrough]];
    case 6: acc += std::int64_t{w[5]} * d[5]; [[fallthrough]];
    case 5: acc += std::int64_t{w[4]} * d[4]; [[fallthrough]];
    case 4: acc += std::int64_t{w[3]} * d[3]; [[fallthrough]];
    case 3: acc += std::int64_t{w[2]} * d[2]; [[fallthrough]];
    case 2: acc += std::int64_t{w[1]} * d[1]; [[fallthrough]];
    case 1: acc += std::int64_t{w[0]} * d[0]; [[fallthrough]];
    default: break;
  }
  return acc;
}

template <class T>
inline constexpr bool is_size_constant_v = false;
template <std::size_t N>
inline constexpr bool is_size_constant_v<std::integral_constant<std::size_t, N>> = true;
template <class T>
inline constexpr bool is_shift_constant_v = false;
template <int S>
inline constexpr bool is_shift_constant_v<std::integral_constant<int, S>> = true;

/// One row's r2 term, raw Q16: round(z^2 / 2^24) for z = acc >> shift (acc holds the rounding half) clamped to
/// +-INT32_MAX, in int64 (each term <= 2^38).
template <class Shift>
[[gnu::always_inline]] constexpr std::int64_t gaussian_row_term(std::int64_t acc, Shift shift) noexcept {
  // z = clamp64(acc >> shift, INT32_MAX), with the in-range test as one compare of the high word
  const std::int64_t t = acc >> shift;
  auto z = static_cast<std::int32_t>(t);
  if (t != z || z == INT32_MIN) z = t < 0 ? -INT32_MAX : INT32_MAX;
  return (std::int64_t{z} * z + (std::int64_t{1} << (2 * GAUSSIAN_Z_FRAC - 17))) >> (2 * GAUSSIAN_Z_FRAC - 16);
}

/// For a compile-time shift >= 5: z16 = 16 z with z = acc >> shift, exact when |z| < 2^27 (49 rows in 50 of the
/// Keepaway model), and whether that holds, as one compare: acc's high word equals z16 >> (36 - shift) exactly
/// when z fits 28 bits. Then 256 z^2 + 2^31 = 256 (z^2 + 2^23) makes the row term round(z^2 / 2^24) the rounded
/// high word of z16^2: one SMMULR on a DSP core, three instructions on the Cortex-M3.
template <class Shift>
[[gnu::always_inline]] constexpr bool gaussian_z16(std::int64_t acc, Shift, std::int32_t& z16) noexcept {
  static_assert(Shift::value >= 5, "z16 needs a shift of at least 5");
  // opaque: else GCC tests the unshifted word with an SBFX, one instruction more than CMP's shifted operand
  z16 = chatrl::detail::opaque(
      static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(acc) >> Shift::value) << 4));
  return static_cast<std::int32_t>(static_cast<std::uint64_t>(acc) >> 32) == z16 >> (36 - Shift::value);
}

/// Row k's r2 term for a compile-time shift: gaussian_row_term, by SMMULR where gaussian_z16 allows.
template <class Shift>
[[gnu::always_inline]] constexpr std::int64_t gaussian_row_term_fast(std::int64_t acc, Shift shift) noexcept {
  if constexpr (Shift::value >= 5) {
    std::int32_t z16 = 0;
    if (gaussian_z16(acc, shift, z16)) return chatrl::detail::mul_hi_round(z16, z16);
  }
  return gaussian_row_term(acc, shift);
}

constexpr int log2_exact(std::int64_t v) noexcept {
  int b = 0;
  while ((std::int64_t{1} << b) < v) ++b;
  return b;
}

/// d = x - mu clamped to +-gaussian_d_limit(nf) (x - mu saturated to int32 first for int32 inputs: QSUB on a DSP
/// target). With a constant nf the limit is a constant 2^b: SSAT to b + 1 bits gives [-2^b, 2^b - 1], and only an
/// x - mu >= 2^b needs the one more.
template <class NF, class X>
[[gnu::always_inline]] constexpr std::int32_t gaussian_d(X x, std::int32_t mu, NF nf) noexcept {
  const std::int64_t lim = gaussian_d_limit(nf);
  if constexpr (std::is_same_v<X, std::int32_t>) {
    const std::int32_t v = chatrl::detail::sub_sat(x, mu);
    if constexpr (is_size_constant_v<NF>) {
      constexpr int B = log2_exact(gaussian_d_limit(NF::value));
      static_assert(std::int64_t{1} << B == gaussian_d_limit(NF::value), "the d limit is a power of two");
      const std::int32_t s = chatrl::detail::sat_bits<B + 1>(v);
      return v > s ? s + 1 : s;
    } else {
      const auto l = static_cast<std::int32_t>(lim);
      return v > l ? l : (v < -l ? -l : v);
    }
  } else {
    return static_cast<std::int32_t>(clamp64(std::int64_t{x} - mu, lim));
  }
}

/// Row k of a compile-time-sized kernel: d_k, the row's sum in LDRD/SMLAL pairs at constant offsets (d_k itself
/// from its register), its term off the budget.
template <std::size_t NumFeatures, class Shift, class X>
struct GaussianRows {
  Shift shift;
  const std::int32_t* mean;
  const std::int32_t* w;
  const X* xr;
  std::int32_t* d;
  std::int64_t half;
  std::int64_t& budget;
  template <std::size_t K>
  [[gnu::always_inline]] constexpr bool operator()(std::integral_constant<std::size_t, K>) const noexcept {
    const std::int32_t dk = gaussian_d(xr[K], mean[K], std::integral_constant<std::size_t, NumFeatures>{});
    d[K] = dk;  // d_k is first needed by row k: a pruned cluster skips the rest
    const std::int32_t* row = w + K * (K + 1) / 2;
    std::int64_t acc = pairs(row, half, std::make_index_sequence<K / 2>{});  // |W d| <= 2^58 a term: exact
    if constexpr (K % 2 == 1) acc += std::int64_t{row[K - 1]} * d[K - 1];
    budget -= gaussian_row_term_fast(acc + std::int64_t{row[K]} * dk, shift);
    return budget >= 0;
  }
  template <std::size_t... J>
  [[gnu::always_inline]] constexpr std::int64_t pairs(const std::int32_t* row, std::int64_t acc,
                                                      std::index_sequence<J...>) const noexcept {
    static_cast<void>(row);  // rows 0 and 1 have no pair
    ((acc = chatrl::detail::smlal_pair<2 * J>(acc, row, d)), ...);
    return acc;
  }
};

/// The rows of a compile-time size, unrolled: row(k) for k = 0, 1, ... while it returns true.
template <class Row, std::size_t... K>
[[gnu::always_inline]] constexpr bool gaussian_rows(const Row& row, std::index_sequence<K...>) noexcept {
  return (row(std::integral_constant<std::size_t, K>{}) && ...);
}

/// One cluster's g_c(x) = log_w - r2 / 2 (rounded toward -inf), raw Q16.16: d_j = x_j - mu_j once per feature
/// (clamped to gaussian_d_limit), then per row k an exact int64 sum of int32 x int32 products, ONE rounding to z_k
/// in Q20 (clamped to int32) and r2 += round(z_k^2) in Q16. Sizes are std::size_t (host tools) or
/// std::integral_constant (a header's model: the shift is a constant and, up to GAUSSIAN_UNROLL_MAX features, the
/// rows are unrolled, each in LDRD/SMLAL pairs at constant offsets): the same numbers. Since r2 only grows, log_w - r2 / 2 bounds g_c from above: once it is
/// below stop_below the kernel returns GAUSSIAN_PRUNED.
/// Cache: keep d in d_scratch[0..nf) (else recompute it per term). xr: raw Q16.16 inputs (int32 or int64).
template <bool Cache, class NF, class Shift, class X>
constexpr std::int64_t gaussian_score_core(NF nf, Shift shift, const std::int32_t* mean, const std::int32_t* w,
                                           std::int64_t log_weight, const X* xr, std::int32_t* d_scratch,
                                           std::int64_t stop_below) noexcept {
  const std::int64_t half = shift > 0 ? std::int64_t{1} << (shift - 1) : 0;
  auto d = [&](std::size_t j) { return gaussian_d(xr[j], mean[j], nf); };
  // log_w - floor(r2 / 2) < stop_below  <=>  r2 > r2_stop = 2 (log_w - stop_below) + 1; the loop counts the
  // budget r2_stop - r2 down and stops when it goes negative.
  const std::int64_t r2_stop =
      stop_below < GAUSSIAN_PRUNED - GAUSSIAN_PRUNE_CUT ? INT64_MAX : 2 * (log_weight - stop_below) + 1;
  std::int64_t budget = r2_stop;
  if (budget < 0) return GAUSSIAN_PRUNED;
  if constexpr (Cache && is_size_constant_v<NF> && is_shift_constant_v<Shift> && GAUSSIAN_UNROLL_MAX >= NF{}) {  // NF{}: the size
    const GaussianRows<NF::value, Shift, X> rows{shift, mean, w, xr, d_scratch, half, budget};
    if (!gaussian_rows(rows, std::make_index_sequence<NF::value>{})) return GAUSSIAN_PRUNED;
  } else {
    for (std::size_t k = 0; k < nf; ++k) {
      std::int64_t acc = half;  // the rounding term first, then W d: |W d| <= 2^58, exact for 32 terms
      if constexpr (Cache) {
        d_scratch[k] = d(k);
        acc = gaussian_row_dot(w, d_scratch, k + 1, acc);
      } else {
        for (std::size_t j = 0; j <= k; ++j) acc += std::int64_t{w[j]} * d(j);
      }
      w += k + 1;
      budget -= gaussian_row_term(acc, shift);
      if (budget < 0) return GAUSSIAN_PRUNED;
    }
  }
  const std::int64_t r2 = r2_stop - budget;  // each term <= 2^38
  return log_weight - (r2 >> 1) - (r2 & 1);
}

/// What a header's model precomputes (in its constexpr constructor) for the fast path: while every x_j is within
/// gaussian_d_limit of every cluster's mu_j, no clamp acts and W (x - mu) = W x - W mu exactly, so a row starts
/// from offset = half - W mu (int64, modulo 2^64) and sums W x straight from the inputs: no d = x - mu per row.
/// The sum is exact modulo 2^64 and its final value is the clamped kernel's (|acc| < 2^62), so it is that value.
/// offset[c * NF + k] for row k of cluster c; x_j is inside the box when (uint32)(x_j - x_lo[j]) <= x_span[j].
template <std::size_t NF, std::size_t NC>
struct GaussianFast {
  static constexpr bool ON = NF <= GAUSSIAN_UNROLL_MAX;  // a looped model keeps no table
  std::array<std::int64_t, ON ? NC * NF : 0> offset{};
  std::array<std::int32_t, ON ? NF : 0> x_lo{};
  std::array<std::uint32_t, ON ? NF : 0> x_span{};
  bool usable = false;  ///< false: some feature's means spread over more than 2 limits (no input is in the box)
};

template <int WFrac, std::size_t NF, std::size_t NC>
constexpr GaussianFast<NF, NC> gaussian_fast(const GaussianParams<NF, NC>& p) noexcept {
  GaussianFast<NF, NC> f{};
  if constexpr (GaussianFast<NF, NC>::ON) {
    constexpr int SHIFT = WFrac + 16 - GAUSSIAN_Z_FRAC;
    constexpr std::int64_t HALF = SHIFT > 0 ? std::int64_t{1} << (SHIFT - 1) : 0;
    constexpr std::int64_t LIM = gaussian_d_limit(NF);
    constexpr std::size_t TRI = GaussianParams<NF, NC>::TRI;
    f.usable = true;
    for (std::size_t j = 0; j < NF; ++j) {
      std::int64_t lo = INT32_MIN, hi = INT32_MAX;  // x_j - mu_cj in [-LIM, LIM] for every c
      for (std::size_t c = 0; c < NC; ++c) {
        const std::int64_t mu = p.mean_raw[c * NF + j];
        if (mu - LIM > lo) lo = mu - LIM;
        if (mu + LIM < hi) hi = mu + LIM;
      }
      if (lo > hi) f.usable = false;
      f.x_lo[j] = static_cast<std::int32_t>(lo);
      f.x_span[j] = lo > hi ? 0 : static_cast<std::uint32_t>(hi - lo);
    }
    for (std::size_t c = 0; c < NC; ++c)
      for (std::size_t k = 0; k < NF; ++k) {
        std::int64_t o = HALF;
        for (std::size_t j = 0; j <= k; ++j)
          o = chatrl::detail::add_wrap(o, -(std::int64_t{p.whiten_raw[c * TRI + k * (k + 1) / 2 + j]} *
                                            p.mean_raw[c * NF + j]));  // |W mu| < 2^62
        f.offset[c * NF + k] = o;
      }
  }
  return f;
}

/// Every x_j inside the fast path's box (unrolled: two loads, a subtract and a compare a feature).
template <std::size_t NF, std::size_t NC, std::size_t... J>
constexpr bool gaussian_fast_inputs(const GaussianFast<NF, NC>& f, const std::int32_t* xr,
                                    std::index_sequence<J...>) noexcept {
  return f.usable && ((static_cast<std::uint32_t>(xr[J]) - static_cast<std::uint32_t>(f.x_lo[J]) <= f.x_span[J]) && ...);
}
template <std::size_t NF, std::size_t NC>
constexpr bool gaussian_fast_inputs(const GaussianFast<NF, NC>& f, const std::int32_t* xr) noexcept {
  return gaussian_fast_inputs(f, xr, std::make_index_sequence<GaussianFast<NF, NC>::ON ? NF : 0>{});
}

/// b went negative: move bank into the window (b stays negative, the cluster stopped, when the bank is empty too).
[[gnu::noinline]] constexpr std::int32_t gaussian_budget_refill(std::int64_t total, std::int64_t& bank) noexcept {
  const std::int32_t b = total > INT32_MAX ? INT32_MAX : (total < -1 ? -1 : static_cast<std::int32_t>(total));
  bank = total < 0 ? 0 : total - b;
  return b;
}

/// A row with |z| >= 2^27 (or a shift < 5): its int64 term off bank + b.
template <class Shift>
[[gnu::noinline]] constexpr std::int32_t gaussian_budget_slow(std::int64_t acc, std::int32_t b, std::int64_t& bank,
                                                              Shift shift) noexcept {
  return gaussian_budget_refill(bank + b - gaussian_row_term(acc, shift), bank);
}

/// The window after one row's term: SMMULR's z16^2 (<= 2^30) where gaussian_z16 allows (b >= 0 before, so
/// b - term cannot overflow), else the int64 term.
template <class Shift>
[[gnu::always_inline]] constexpr std::int32_t gaussian_budget_after(std::int64_t acc, std::int32_t b,
                                                                    std::int64_t& bank, Shift shift) noexcept {
  if constexpr (Shift::value >= 5) {
    std::int32_t z16 = 0;
    if (gaussian_z16(acc, shift, z16)) {
      b -= chatrl::detail::mul_hi_round(z16, z16);
      return b < 0 ? gaussian_budget_refill(bank + b, bank) : b;
    }
  }
  return gaussian_budget_slow(acc, b, bank, shift);
}

/// Row k of the fast path: offset_k + W_k x in LDRD/SMLAL pairs at constant offsets from the cluster's W and x,
/// its term off the budget.
template <std::size_t NumFeatures, class Shift>
struct GaussianRowsFast {
  Shift shift;
  const std::int64_t* offset;
  const std::int32_t* w;
  const std::int32_t* x;
  std::int32_t& budget;  // the window b: in a register (the bank, whose address the cold calls take, is apart)
  std::int64_t& bank;
  template <std::size_t K>
  [[gnu::always_inline]] constexpr bool operator()(std::integral_constant<std::size_t, K>) const noexcept {
    constexpr std::size_t ROW = K * (K + 1) / 2;
    std::int64_t acc = pairs<ROW>(offset[K], std::make_index_sequence<(K + 1) / 2>{});
    if constexpr (K % 2 == 0) acc = chatrl::detail::add_wrap(acc, std::int64_t{w[ROW + K]} * x[K]);
    budget = gaussian_budget_after(acc, budget, bank, shift);
    return budget >= 0;
  }
  template <std::size_t ROW, std::size_t... J>
  [[gnu::always_inline]] constexpr std::int64_t pairs(std::int64_t acc, std::index_sequence<J...>) const noexcept {
    ((acc = chatrl::detail::smlal_pair<ROW + 2 * J, 2 * J>(acc, w, x)), ...);
    return acc;
  }
};

/// One cluster's rows on the fast path from the budget r2_stop >= 0: false once r2 > r2_stop (stopped), else true
/// with rem = r2_stop - r2. r2_stop - r2 = bank + budget: the rows count the 32-bit window down, bank >= 0 holds
/// the rest (0 unless r2_stop > INT32_MAX: a first cluster with no bound, or a large log weight).
template <std::size_t NF, class Shift>
[[gnu::always_inline]] constexpr bool gaussian_rows_fast(Shift shift, const std::int64_t* offset,
                                                         const std::int32_t* w, const std::int32_t* xr,
                                                         std::int64_t r2_stop, std::int64_t& rem) noexcept {
  std::int32_t budget = r2_stop > INT32_MAX ? INT32_MAX : static_cast<std::int32_t>(r2_stop);
  std::int64_t bank = r2_stop - budget;
  const GaussianRowsFast<NF, Shift> rows{shift, offset, w, xr, budget, bank};
  if (!gaussian_rows(rows, std::make_index_sequence<NF>{})) return false;
  rem = bank + budget;
  return true;
}

/// One cluster's g_c(x) on the fast path (inputs inside the box): gaussian_score_core's value, bit for bit.
template <std::size_t NF, class Shift>
constexpr std::int64_t gaussian_score_fast(Shift shift, const std::int64_t* offset, const std::int32_t* w,
                                           std::int64_t log_weight, const std::int32_t* xr,
                                           std::int64_t stop_below) noexcept {
  const std::int64_t r2_stop =
      stop_below < GAUSSIAN_PRUNED - GAUSSIAN_PRUNE_CUT ? INT64_MAX : 2 * (log_weight - stop_below) + 1;
  std::int64_t rem = 0;
  if (r2_stop < 0 || !gaussian_rows_fast<NF>(shift, offset, w, xr, r2_stop, rem)) return GAUSSIAN_PRUNED;
  const std::int64_t r2 = r2_stop - rem;
  return log_weight - (r2 >> 1) - (r2 & 1);
}

/// What gaussian_decide_raw's first pass finds: the largest score and the first selectable cluster with the
/// largest selectable score (num_clusters: none).
struct GaussianTop {
  std::int64_t g_max;
  std::size_t best;
};

/// The clusters a decision reads: all of them, or the list the fast path kept (every other one has exp 0).
struct GaussianLive {
  const std::uint16_t* index;  ///< nullptr: every cluster
  std::size_t count;
};

/// gaussian_scores_core on the fast path: the same pruning, the same scores g[c] for the clusters not stopped, the
/// list of those (live[0..n_live), in order: a stopped one adds exactly 0 to the posterior) and their GaussianTop
/// (a stopped cluster is never the maximum nor the best). It tracks
/// s = 2 stop for both kinds of cluster (r2_stop = 2 log_w + 1 - s) and returns an unpruned score as
/// (s + rem - 1) >> 1 = log_w - ceil((r2_stop - rem) / 2).
template <std::size_t NF, std::size_t NC, class Shift>
constexpr GaussianTop gaussian_scores_fast(const GaussianView& v, const GaussianFast<NF, NC>& f, Shift shift,
                                           const std::int32_t* xr, std::int64_t* g, std::uint16_t* live,
                                           std::size_t& n_live) noexcept {
  static_assert(NC <= 65536, "the live list holds 16-bit cluster indices");
  constexpr std::size_t TRI = NF * (NF + 1) / 2;
  n_live = 0;
  std::int64_t g_max = GAUSSIAN_PRUNED, g_best = GAUSSIAN_PRUNED;
  std::int64_t s_all = 2 * (GAUSSIAN_PRUNED - GAUSSIAN_PRUNE_CUT), s_sel = s_all;
  std::size_t best = NC;
  for (std::size_t c = 0; c < NC; ++c) {
    const std::int64_t s = v.selectable[c] != 0 ? s_sel : s_all;
    const std::int64_t r2_stop = 2 * std::int64_t{v.log_weight_raw[c]} + 1 - s;
    std::int64_t rem = 0;
    if (r2_stop < 0 ||
        !gaussian_rows_fast<NF>(shift, f.offset.data() + c * NF, v.whiten_raw + c * TRI, xr, r2_stop, rem))
      continue;  // stopped: g[c] stays unwritten, the decision reads only the live ones
    const std::int64_t gc = (s + rem - 1) >> 1;
    g[c] = gc;
    live[n_live++] = static_cast<std::uint16_t>(c);
    if (gc > g_max) {
      g_max = gc;
      s_all = 2 * (gc - GAUSSIAN_PRUNE_CUT);
    }
    if (v.selectable[c] != 0 && gc > g_best) {
      g_best = gc;
      best = c;
    }
    s_sel = 2 * g_best < s_all ? 2 * g_best : s_all;
  }
  return {g_max, best};
}

/// All clusters' scores g[0..nc), stopping a cluster early once it can affect neither the decision nor the
/// confidence: its bound is below the running maximum - 18.715 (GAUSSIAN_PRUNE_CUT: exp is 0 there) and, for a
/// selectable cluster, below the running best selectable score. gaussian_decide_raw of these scores equals its
/// result on the full scores exactly.
template <bool Cache, class NF, class NC, class Shift, class X>
constexpr void gaussian_scores_core(const GaussianView& v, NF nf, NC nc, Shift shift, const X* xr,
                                    std::int32_t* d_scratch, std::int64_t* g) noexcept {
  const std::size_t tri = nf * (nf + 1) / 2;
  std::int64_t g_max = GAUSSIAN_PRUNED, g_best = GAUSSIAN_PRUNED;
  for (std::size_t c = 0; c < nc; ++c) {
    const bool selectable = v.selectable[c] != 0;
    std::int64_t stop = g_max - GAUSSIAN_PRUNE_CUT;
    if (selectable && g_best < stop) stop = g_best;
    g[c] = gaussian_score_core<Cache>(nf, shift, v.mean_raw + c * nf, v.whiten_raw + c * tri, v.log_weight_raw[c], xr,
                                      d_scratch, stop);
    if (g[c] > g_max) g_max = g[c];
    if (selectable && g[c] > g_best) g_best = g[c];
  }
}

constexpr int gaussian_shift(int w_frac) noexcept { return w_frac + 16 - GAUSSIAN_Z_FRAC; }  // W d -> Q20

/// g_c(x), raw Q16.16 in int64, for raw Q16.16 inputs xr[0..NF): the full (never pruned) score, size-erased.
constexpr std::int64_t gaussian_score_raw(const GaussianView& v, std::size_t c, const std::int64_t* xr) noexcept {
  const std::size_t nf = v.num_features, tri = nf * (nf + 1) / 2;
  std::array<std::int32_t, GAUSSIAN_SCRATCH> d{};
  const std::int32_t* mean = v.mean_raw + c * nf;
  const std::int32_t* w = v.whiten_raw + c * tri;
  if (nf <= GAUSSIAN_SCRATCH)
    return gaussian_score_core<true>(nf, gaussian_shift(v.w_frac), mean, w, v.log_weight_raw[c], xr, d.data(), INT64_MIN);
  return gaussian_score_core<false>(nf, gaussian_shift(v.w_frac), mean, w, v.log_weight_raw[c], xr, d.data(), INT64_MIN);
}

/// Every cluster's score as the device's predict computes it (pruned; see gaussian_scores_core), size-erased.
constexpr void gaussian_scores_raw(const GaussianView& v, const std::int64_t* xr, std::int64_t* g) noexcept {
  std::array<std::int32_t, GAUSSIAN_SCRATCH> d{};
  if (v.num_features <= GAUSSIAN_SCRATCH)
    gaussian_scores_core<true>(v, v.num_features, v.num_clusters, gaussian_shift(v.w_frac), xr, d.data(), g);
  else
    gaussian_scores_core<false>(v, v.num_features, v.num_clusters, gaussian_shift(v.w_frac), xr, d.data(), g);
}

/// exp(Fixed<int32_t, 26>::from_wide_raw(d * 1024)).raw(), the posterior's Q26 exp of d <= 0 (raw Q16), in
/// fixed_math's exp's own steps (k = round(x log2 e), r = x - k ln 2 rounded to Q30, 8 Horner steps of
/// round(p r / 2^30), then p 2^k rounded, every rounding half away from 0) with its int64 products narrowed to the
/// 32 x 32-bit ones they are (x <= 0, |r| < 2^29, 0 < p < 2^31, r's sign fixed for the whole polynomial) and 0
/// returned early where that exp's k < -28 or d < -GAUSSIAN_PRUNE_CUT gives it anyway. Equal to fixed_math's exp
/// for every d in [-GAUSSIAN_CUT, 0] (tests/core/test_gaussian_kernel.cpp checks each).
constexpr std::int32_t gaussian_exp_q26(std::int64_t d) noexcept {
  constexpr std::uint64_t LOG2E_Q30 = 1549082005, LN2_Q32 = 2977044472;  // fixed_math.hpp's constants
  constexpr std::uint32_t INV_FACTORIAL_Q30[9] = {1073741824, 1073741824, 536870912, 178956971, 44739243,
                                                  8947849,    1491308,    213044,    26631};
  if (d < -GAUSSIAN_PRUNE_CUT || d > 0) return d > 0 ? INT32_MAX : 0;  // callers pass d <= 0
  const auto nx = static_cast<std::uint32_t>(-d * 1024);  // -x, x in Q26: <= 1.26e9
  const auto nk = static_cast<std::uint32_t>((nx * LOG2E_Q30 + (std::uint64_t{1} << 55)) >> 56);  // -k
  if (nk > 28) return 0;
  // r32 = x 2^6 + nk ln2 in Q32, |r32| <= ln2/2 2^32 + 2^6: exact modulo 2^32
  const auto r32 = static_cast<std::int32_t>(static_cast<std::uint32_t>(nk * LN2_Q32) - (nx << 6));
  const bool neg = r32 < 0;
  const std::uint32_t ar = ((neg ? 0U - static_cast<std::uint32_t>(r32) : static_cast<std::uint32_t>(r32)) + 2) >> 2;
  std::uint32_t p = INV_FACTORIAL_Q30[8];
  for (int n = 7; n >= 0; --n) {
    const auto m = static_cast<std::uint32_t>((std::uint64_t{p} * ar + (std::uint64_t{1} << 29)) >> 30);
    p = neg ? INV_FACTORIAL_Q30[n] - m : INV_FACTORIAL_Q30[n] + m;
  }
  const std::uint32_t shift = 4 + nk;  // p 2^(k - 4): Q30 to Q26
  return static_cast<std::int32_t>((std::uint64_t{p} + (std::uint64_t{1} << (shift - 1))) >> shift);
}

/// The decision from the scores g[0..NC): best selectable cluster's action and the confidence (raw Q1.30).
constexpr void gaussian_decide_top(const GaussianView& v, const std::int64_t* g, GaussianTop top, GaussianLive live,
                                   std::size_t& action, std::int32_t& confidence_raw) noexcept;
constexpr void gaussian_decide_raw(const GaussianView& v, const std::int64_t* g, std::size_t& action,
                                   std::int32_t& confidence_raw) noexcept {
  std::size_t best = v.num_clusters;
  std::int64_t g_max = v.num_clusters > 0 ? g[0] : 0;  // no cluster: no score to read (action 0, confidence 0)
  for (std::size_t c = 0; c < v.num_clusters; ++c) {
    if (g[c] > g_max) g_max = g[c];
    if (v.selectable[c] != 0 && (best == v.num_clusters || g[c] > g[best])) best = c;
  }
  gaussian_decide_top(v, g, {g_max, best}, {nullptr, v.num_clusters}, action, confidence_raw);
}

/// gaussian_decide_raw after its first pass (top: the scores' GaussianTop), over the live clusters (every other
/// one's exp is 0: the sums are the same integers).
constexpr void gaussian_decide_top(const GaussianView& v, const std::int64_t* g, GaussianTop top, GaussianLive live,
                                   std::size_t& action, std::int32_t& confidence_raw) noexcept {
  using E = Fixed<std::int32_t, 26>;  // exp of d in [-24, 0]; Q26 keeps 1.5e-8 resolution
  constexpr std::int64_t CUT = GAUSSIAN_CUT;
  const std::size_t best = top.best;
  const std::int64_t g_max = top.g_max;
  action = 0;
  confidence_raw = 0;
  if (best == v.num_clusters) return;
  action = v.action[best] < v.num_actions ? std::size_t{v.action[best]} : 0;
  if (v.mode == GaussianConfidence::literal_raw) {  // exp(2 g*), clamped to [0, 1]
    const std::int64_t two_g = 2 * g[best];
    if (two_g >= 0) {
      confidence_raw = MODEL_CONFIDENCE_ONE_RAW;
    } else if (two_g >= -CUT) {
      confidence_raw = static_cast<std::int32_t>(std::int64_t{exp(E::from_wide_raw(two_g * 1024)).raw()} << 4);
    }
    return;
  }
  const bool twice = v.mode == GaussianConfidence::literal_softmax;  // the softmax of C_c = exp(2 g_c)
  std::int64_t sum = 0, num = 0;
  for (std::size_t i = 0; i < live.count; ++i) {
    const std::size_t c = live.index != nullptr ? std::size_t{live.index[i]} : i;
    std::int64_t dlt = g[c] - g_max;  // <= 0, Q16
    if (twice) dlt += dlt;
    if (dlt < -GAUSSIAN_PRUNE_CUT) continue;  // exp(dlt) is exactly 0 there
    const std::int64_t e = gaussian_exp_q26(dlt);
    sum += e;
    const bool mine = v.mode == GaussianConfidence::posterior_action ? v.action[c] == v.action[best] : c == best;
    if (mine) num += e;
  }
  if (sum <= 0 || num <= 0) return;
  // num <= sum: q <= 2^30, and two 32-bit divisions when sum < 2^32 (up to 64 clusters)
  auto q = static_cast<std::int64_t>(chatrl::detail::div_u64(static_cast<std::uint64_t>(num) << 30,
                                                             static_cast<std::uint64_t>(sum)));
  if (q > MODEL_CONFIDENCE_ONE_RAW) q = MODEL_CONFIDENCE_ONE_RAW;
  confidence_raw = static_cast<std::int32_t>(q);
}

}  // namespace detail

template <class Conf, std::size_t NumFeatures, std::size_t NumActions, std::size_t NumClusters, int WFrac>
class Gaussian {
  static_assert(NumFeatures >= 1 && NumActions >= 1 && NumClusters >= 1, "a model needs features, actions, clusters");
  static_assert(WFrac >= 4 && WFrac <= 30, "W is raw Q(WFrac), 4 <= WFrac <= 30 keeps W (x - mu) inside int64");

 public:
  using Confidence = Conf;
  using Params = GaussianParams<NumFeatures, NumClusters>;
  static constexpr std::size_t NUM_FEATURES = NumFeatures;
  static constexpr std::size_t NUM_ACTIONS = NumActions;
  static constexpr std::size_t NUM_CLUSTERS = NumClusters;
  static constexpr int W_FRAC_BITS = WFrac;

  constexpr Gaussian(const Params& p, GaussianConfidence mode) noexcept
      : p_(p), mode_(mode), fast_(detail::gaussian_fast<WFrac>(p)) {}

  /// Total: any input gives an action < NUM_ACTIONS and a confidence in [0, 1].
  template <class S>
  constexpr Prediction<Conf> predict(const std::array<S, NumFeatures>& x) const noexcept {
    if constexpr (is_fixed_v<Conf>) {
      if (!__builtin_is_constant_evaluated()) return predict_fixed(x);
      std::array<std::int32_t, NumFeatures> xr{};
      for (std::size_t j = 0; j < NumFeatures; ++j) xr[j] = chatrl::detail::model_input_raw(x[j]);
      std::array<std::int64_t, NumClusters> g{};
      std::array<std::uint16_t, NumClusters> live{};
      return predict_fixed(xr, g, live);
    } else {
      return predict_real(x);
    }
  }

  /// g_c(x) for every cluster, raw Q16.16 in int64 (the fixed path's log scores, none pruned).
  template <class S>
  constexpr std::array<std::int64_t, NumClusters> log_scores_raw(const std::array<S, NumFeatures>& x) const noexcept {
    std::array<std::int32_t, NumFeatures> xr{};
    for (std::size_t j = 0; j < NumFeatures; ++j) xr[j] = chatrl::detail::model_input_raw(x[j]);
    std::array<std::int32_t, NumFeatures> d{};
    std::array<std::int64_t, NumClusters> g{};
    for (std::size_t c = 0; c < NumClusters; ++c)
      g[c] = detail::gaussian_score_core<true>(std::integral_constant<std::size_t, NumFeatures>{},
                                               std::integral_constant<int, detail::gaussian_shift(WFrac)>{},
                                               p_.mean_raw.data() + c * NumFeatures, p_.whiten_raw.data() + c * Params::TRI,
                                               p_.log_weight_raw[c], xr.data(), d.data(), INT64_MIN);
    return g;
  }

  constexpr detail::GaussianView view() const noexcept {
    return {NumFeatures,          NumActions,           NumClusters,          WFrac,
            mode_,                p_.action.data(),     p_.selectable.data(), p_.log_weight_raw.data(),
            p_.mean_raw.data(),   p_.whiten_raw.data()};
  }
  constexpr GaussianConfidence mode() const noexcept { return mode_; }
  /// The fast path's precomputed offsets and input box (tests).
  constexpr const detail::GaussianFast<NumFeatures, NumClusters>& fast() const noexcept { return fast_; }
  constexpr const Params& params() const noexcept { return p_; }

 private:
  /// The fixed path at run time: the same numbers, its buffers left uninitialised (each entry read is written
  /// first; constant evaluation takes the initialised ones), which saves zeroing 10 NUM_CLUSTERS bytes a call.
  template <class S>
  Prediction<Conf> predict_fixed(const std::array<S, NumFeatures>& x) const noexcept {
    std::array<std::int32_t, NumFeatures> xr;
    for (std::size_t j = 0; j < NumFeatures; ++j) xr[j] = chatrl::detail::model_input_raw(x[j]);
    std::array<std::int64_t, NumClusters> g;
    std::array<std::uint16_t, NumClusters> live;
    return predict_fixed(xr, g, live);
  }

  /// Scores (the fast path when the inputs are in its box, else gaussian_scores_core) and the decision.
  constexpr Prediction<Conf> predict_fixed(const std::array<std::int32_t, NumFeatures>& xr,
                                           std::array<std::int64_t, NumClusters>& g,
                                           std::array<std::uint16_t, NumClusters>& live) const noexcept {
    constexpr auto SHIFT = std::integral_constant<int, detail::gaussian_shift(WFrac)>{};
    std::size_t action = 0;
    std::int32_t c = 0;
    const auto result = [&] {
      return Prediction<Conf>{action, convert<Conf>(Fixed<std::int32_t, MODEL_CONFIDENCE_FRAC_BITS>::from_raw(c))};
    };
    if constexpr (detail::GaussianFast<NumFeatures, NumClusters>::ON) {
      if (detail::gaussian_fast_inputs(fast_, xr.data())) {
        std::size_t n_live = 0;
        const detail::GaussianTop top =
            detail::gaussian_scores_fast(view(), fast_, SHIFT, xr.data(), g.data(), live.data(), n_live);
        detail::gaussian_decide_top(view(), g.data(), top, {live.data(), n_live}, action, c);
        return result();
      }
    }
    static_cast<void>(live);  // only the fast path keeps a list
    std::array<std::int32_t, NumFeatures> d{};
    detail::gaussian_scores_core<true>(view(), std::integral_constant<std::size_t, NumFeatures>{},
                                       std::integral_constant<std::size_t, NumClusters>{}, SHIFT, xr.data(), d.data(),
                                       g.data());
    detail::gaussian_decide_raw(view(), g.data(), action, c);
    return result();
  }

  /// The reference: the same quantised parameters and formulas in Conf = Real<T>.
  template <class S>
  Prediction<Conf> predict_real(const std::array<S, NumFeatures>& x) const noexcept {
    using R = Conf;
    constexpr std::size_t TRI = Params::TRI;
    std::array<R, NumClusters> g{};
    for (std::size_t c = 0; c < NumClusters; ++c) {
      R r2{};
      for (std::size_t k = 0; k < NumFeatures; ++k) {
        R z{};
        for (std::size_t j = 0; j <= k; ++j) {
          const R w = convert<R>(Fixed<std::int32_t, WFrac>::from_raw(p_.whiten_raw[c * TRI + k * (k + 1) / 2 + j]));
          z += w * (convert<R>(x[j]) - convert<R>(Q16_16::from_raw(p_.mean_raw[c * NumFeatures + j])));
        }
        r2 += z * z;
      }
      g[c] = convert<R>(Q16_16::from_raw(p_.log_weight_raw[c])) - r2 / 2;
    }
    std::size_t best = NumClusters;
    R g_max = g[0];
    for (std::size_t c = 0; c < NumClusters; ++c) {
      if (g_max < g[c]) g_max = g[c];
      if (p_.selectable[c] != 0 && (best == NumClusters || g[best] < g[c])) best = c;
    }
    if (best == NumClusters) return {0, R{}};
    const std::size_t action = p_.action[best] < NumActions ? std::size_t{p_.action[best]} : 0;
    if (mode_ == GaussianConfidence::literal_raw) {
      const R two_g = g[best] * 2;
      return {action, R::zero() < two_g ? R::one() : exp(two_g)};
    }
    const std::int32_t scale = mode_ == GaussianConfidence::literal_softmax ? 2 : 1;
    R sum{}, num{};
    for (std::size_t c = 0; c < NumClusters; ++c) {
      const R e = exp((g[c] - g_max) * scale);
      sum += e;
      const bool mine = mode_ == GaussianConfidence::posterior_action ? p_.action[c] == p_.action[best] : c == best;
      if (mine) num += e;
    }
    return {action, num / sum};
  }

  const Params& p_;
  GaussianConfidence mode_;
  detail::GaussianFast<NumFeatures, NumClusters> fast_;
};

}  // namespace chatrl::confidence
