// SPDX-License-Identifier: MIT
// confidence/gaussian.hpp's score kernel (a header's rows unrolled into LDRD/SMLAL pairs, x - mu clamped by SSAT,
// the high-word range test and the SMMULR square; the size-erased chain and loop) against the plain formulation it
// replaced: d_j = clamp64(x_j - mu_j, gaussian_d_limit), per row an int64 sum, one rounding, z clamped to
// +-INT32_MAX, r2 += round(z^2 / 2^24). Random parameters over the whole int32 range and inputs at the extremes,
// for 1 to 20 features and every shift regime, on both entries: the header's fixed-size path (int32 inputs) and the
// size-erased one the host tools call (int64 inputs); the pruned decisions of both equal the full scores' decision.
#include <array>
#include <catch2/catch.hpp>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "chatrl/confidence/gaussian.hpp"
#include "support/splitmix.hpp"

namespace cf = chatrl::confidence;

namespace {

std::uint64_t next(std::uint64_t& s) { return chatrl::test::splitmix64(s); }

std::int32_t any_int32(std::uint64_t& s) {
  const std::uint64_t r = next(s);
  switch (r % 8) {
    case 0: return INT32_MIN;
    case 1: return INT32_MAX;
    case 2: return static_cast<std::int32_t>(static_cast<std::uint32_t>(r >> 32)) >> 12;  // a few units
    default: return static_cast<std::int32_t>(static_cast<std::uint32_t>(r >> 32));
  }
}

/// The reference: the unpruned score as gaussian_score_core computed it before the unrolled rows.
std::int64_t reference_score(std::size_t nf, int w_frac, const std::int32_t* mean, const std::int32_t* w,
                             std::int64_t log_weight, const std::int64_t* xr) {
  const int shift = cf::detail::gaussian_shift(w_frac);
  const std::int64_t lim = cf::detail::gaussian_d_limit(nf);
  const std::int64_t half = shift > 0 ? std::int64_t{1} << (shift - 1) : 0;
  std::int64_t r2 = 0;
  for (std::size_t k = 0; k < nf; ++k) {
    std::int64_t acc = 0;
    for (std::size_t j = 0; j <= k; ++j) acc += std::int64_t{w[j]} * cf::detail::clamp64(xr[j] - mean[j], lim);
    w += k + 1;
    const std::int64_t z = cf::detail::clamp64((acc + half) >> shift, INT32_MAX);
    r2 += (z * z + (std::int64_t{1} << 23)) >> 24;
  }
  return log_weight - (r2 >> 1) - (r2 & 1);
}

template <std::size_t NF, int W_FRAC = 25>
void check_kernel(std::uint64_t seed) {
  constexpr std::size_t NC = 3, NA = 2, TRI = NF * (NF + 1) / 2;
  std::uint64_t s = seed;
  cf::GaussianParams<NF, NC> p{};
  for (int round = 0; round < 400; ++round) {
    for (std::size_t c = 0; c < NC; ++c) {
      p.action[c] = static_cast<std::uint16_t>(c % NA);
      p.selectable[c] = 1;
      p.log_weight_raw[c] = static_cast<std::int32_t>(next(s) % (1U << 24)) - (1 << 23);
    }
    for (auto& m : p.mean_raw) m = any_int32(s);
    for (auto& v : p.whiten_raw) v = any_int32(s) >> (next(s) % 8);
    const cf::Gaussian<chatrl::ModelConfidence, NF, NA, NC, W_FRAC> model(p, cf::GaussianConfidence::posterior_cluster);
    std::array<chatrl::Q16_16, NF> x{};
    std::array<std::int64_t, NF> xr{};
    for (std::size_t j = 0; j < NF; ++j) {
      x[j] = chatrl::Q16_16::from_raw(any_int32(s));
      xr[j] = x[j].raw();
    }
    const auto fixed_size = model.log_scores_raw(x);
    for (std::size_t c = 0; c < NC; ++c) {
      const std::int64_t ref = reference_score(NF, W_FRAC, p.mean_raw.data() + c * NF, p.whiten_raw.data() + c * TRI,
                                               p.log_weight_raw[c], xr.data());
      CAPTURE(NF, W_FRAC, round, c);
      REQUIRE(fixed_size[c] == ref);
      REQUIRE(cf::detail::gaussian_score_raw(model.view(), c, xr.data()) == ref);
    }
    // the pruned scores: the header's unrolled predict, the size-erased kernel and the full scores decide alike
    std::array<std::int64_t, NC> pruned{};
    cf::detail::gaussian_scores_raw(model.view(), xr.data(), pruned.data());
    std::size_t a_full = 0, a_pruned = 0;
    std::int32_t c_full = 0, c_pruned = 0;
    cf::detail::gaussian_decide_raw(model.view(), fixed_size.data(), a_full, c_full);
    cf::detail::gaussian_decide_raw(model.view(), pruned.data(), a_pruned, c_pruned);
    const auto pred = model.predict(x);
    CAPTURE(NF, W_FRAC, round);
    REQUIRE(a_pruned == a_full);
    REQUIRE(c_pruned == c_full);
    REQUIRE(pred.action == a_full);
    REQUIRE(pred.confidence.raw() == c_full);
  }
}

/// The fast path (inputs inside the box: W x - W mu from precomputed offsets, a 32-bit budget window) against the
/// plain formulation: means and inputs that keep every x - mu within the clamp, log weights up to the 2^30 bound
/// (r2 budgets past 2^31: the bank), rows with |z| >= 2^27, and inputs on the box's edges and one step outside.
template <std::size_t NF, int W_FRAC = 25>
void check_fast(std::uint64_t seed) {
  constexpr std::size_t NC = 5, NA = 3, TRI = NF * (NF + 1) / 2;
  constexpr std::int32_t LIM = cf::detail::gaussian_d_limit(NF);
  std::uint64_t s = seed;
  cf::GaussianParams<NF, NC> p{};
  std::size_t fast_inputs = 0;
  for (int round = 0; round < 300; ++round) {
    const int spread = 8 + static_cast<int>(next(s) % 22);  // means within +-2^(spread-1) raw (from 2^28: an empty box)
    const auto centre = static_cast<std::int32_t>(static_cast<std::uint32_t>(next(s))) / 2;
    for (std::size_t c = 0; c < NC; ++c) {
      p.action[c] = static_cast<std::uint16_t>(next(s) % NA);
      p.selectable[c] = static_cast<std::uint8_t>(c == 0 || next(s) % 3 != 0);
      const int lw_bits = static_cast<int>(next(s) % 31);  // up to validate_gaussian's 2^30
      p.log_weight_raw[c] = static_cast<std::int32_t>(next(s) % (std::uint64_t{1} << lw_bits)) -
                            static_cast<std::int32_t>((std::uint64_t{1} << lw_bits) / 2);
    }
    for (auto& m : p.mean_raw)
      m = centre + static_cast<std::int32_t>(next(s) % (std::uint64_t{1} << spread)) - (1 << (spread - 1));
    for (auto& v : p.whiten_raw) v = any_int32(s) >> (next(s) % 24);
    const auto mode = static_cast<cf::GaussianConfidence>(next(s) % 4);
    const cf::Gaussian<chatrl::ModelConfidence, NF, NA, NC, W_FRAC> model(p, mode);
    const auto& fast = model.fast();
    for (int t = 0; t < 8; ++t) {
      std::array<chatrl::Q16_16, NF> x{};
      std::array<std::int32_t, NF> xi{};
      std::array<std::int64_t, NF> xr{};
      for (std::size_t j = 0; j < NF; ++j) {
        const std::int64_t lo = fast.x_lo[j], hi = lo + fast.x_span[j];
        std::int64_t v = 0;
        switch (next(s) % 6) {
          case 0: v = lo; break;
          case 1: v = hi; break;
          case 2: v = p.mean_raw[j] + static_cast<std::int32_t>(next(s) % 4096) - 2048; break;  // near a mean
          default: v = lo + static_cast<std::int64_t>(next(s) % (static_cast<std::uint64_t>(hi - lo) + 1)); break;
        }
        if (t % 4 == 3 && j == static_cast<std::size_t>(round) % NF) v = next(s) % 2 == 0 ? lo - 1 : hi + 1;  // outside
        if (v < INT32_MIN) v = INT32_MIN;
        if (v > INT32_MAX) v = INT32_MAX;
        xi[j] = static_cast<std::int32_t>(v);
        x[j] = chatrl::Q16_16::from_raw(xi[j]);
        xr[j] = v;
      }
      bool inside = fast.usable;
      for (std::size_t j = 0; j < NF; ++j)
        for (std::size_t c = 0; c < NC; ++c)
          inside = inside && xr[j] - p.mean_raw[c * NF + j] >= -LIM && xr[j] - p.mean_raw[c * NF + j] <= LIM;
      CAPTURE(NF, W_FRAC, round, t, inside);
      REQUIRE(cf::detail::gaussian_fast_inputs(fast, xi.data()) == inside);
      fast_inputs += inside;
      std::array<std::int64_t, NC> full{};
      for (std::size_t c = 0; c < NC; ++c) {
        full[c] = reference_score(NF, W_FRAC, p.mean_raw.data() + c * NF, p.whiten_raw.data() + c * TRI,
                                  p.log_weight_raw[c], xr.data());
        if (inside) {
          CAPTURE(c);
          REQUIRE(cf::detail::gaussian_score_fast<NF>(std::integral_constant<int, cf::detail::gaussian_shift(W_FRAC)>{},
                                                      fast.offset.data() + c * NF, p.whiten_raw.data() + c * TRI,
                                                      p.log_weight_raw[c], xi.data(), INT64_MIN) == full[c]);
        }
      }
      std::size_t a_full = 0;
      std::int32_t c_full = 0;
      cf::detail::gaussian_decide_raw(model.view(), full.data(), a_full, c_full);
      const auto pred = model.predict(x);
      REQUIRE(pred.action == a_full);
      REQUIRE(pred.confidence.raw() == c_full);
    }
  }
  CHECK(fast_inputs > 1000);  // the fast path ran (300 rounds x 8 inputs, a quarter of them pushed outside)
}

}  // namespace

TEST_CASE("gaussian: the unrolled score kernel equals the plain formulation, 1 to 20 features", "[gaussian]") {
  check_kernel<1>(1);
  check_kernel<2>(2);
  check_kernel<5>(5);
  check_kernel<13>(13);
  check_kernel<16>(16);
  check_kernel<17>(17);
  check_kernel<20>(20);
}

TEST_CASE("gaussian: the unrolled kernel equals the plain formulation for every shift regime", "[gaussian]") {
  // shift = W_FRAC - 4: 0 (no rounding half), 4 (no high-word test), 5 (the first with it), 26 (the largest)
  check_kernel<13, 4>(41);
  check_kernel<13, 8>(42);
  check_kernel<13, 9>(43);
  check_kernel<7, 30>(44);
  check_kernel<16, 17>(45);
}

TEST_CASE("gaussian: gaussian_row_dot sums any length exactly", "[gaussian]") {
  std::uint64_t s = 7;
  std::vector<std::int32_t> w(32), d(32);  // 32 terms of |w d| < 2^58: inside int64
  for (std::size_t n = 0; n <= 32; ++n) {
    for (auto& v : w) v = static_cast<std::int32_t>(static_cast<std::uint32_t>(next(s)));
    for (auto& v : d) v = static_cast<std::int32_t>(static_cast<std::uint32_t>(next(s))) >> 4;  // |d| <= 2^27
    std::int64_t ref = 12345;
    for (std::size_t j = 0; j < n; ++j) ref += std::int64_t{w[j]} * d[j];
    CAPTURE(n);
    REQUIRE(cf::detail::gaussian_row_dot(w.data(), d.data(), n, 12345) == ref);
  }
}

TEST_CASE("gaussian: the pruning distance is exactly where the posterior's exp becomes 0", "[gaussian]") {
  // EXP_Q26_ZERO_CUT (= GAUSSIAN_PRUNE_CUT) is also where the MLP's softmax stops adding terms (mlp.hpp).
  STATIC_REQUIRE(cf::EXP_Q26_ZERO_CUT == cf::detail::GAUSSIAN_PRUNE_CUT);
  // gaussian_scores_core stops a cluster whose score is below the running maximum - GAUSSIAN_PRUNE_CUT; that is
  // exact only if gaussian_decide_raw's exp (Q26, of d = g - g_max in Q16, for d >= -GAUSSIAN_CUT) is 0 for every
  // such d, in both scales (softmax doubles d). Every raw d from -24 up to the cut, and the first one past it.
  using E = chatrl::Fixed<std::int32_t, 26>;
  auto e = [](std::int64_t d) { return chatrl::exp(E::from_wide_raw(d * 1024)).raw(); };
  std::int64_t nonzero = 0;
  for (std::int64_t d = -cf::detail::GAUSSIAN_CUT; d < -cf::detail::GAUSSIAN_PRUNE_CUT; ++d) nonzero += e(d) != 0;
  CHECK(nonzero == 0);
  CHECK(e(-cf::detail::GAUSSIAN_PRUNE_CUT) != 0);  // the cut is tight: one step closer to the maximum counts
  CHECK(cf::detail::GAUSSIAN_PRUNE_CUT < cf::detail::GAUSSIAN_CUT);
}

TEST_CASE("gaussian: the fast path (offsets, 32-bit budget) equals the plain formulation", "[gaussian]") {
  check_fast<1>(101);
  check_fast<2>(102);
  check_fast<5>(105);
  check_fast<13>(113);
  check_fast<16>(116);
  check_fast<13, 4>(141);   // shift 0: no rounding half, every row through the int64 term
  check_fast<13, 9>(143);   // shift 5: the first with the one-compare range test
  check_fast<7, 30>(144);   // shift 26
}

TEST_CASE("gaussian: the posterior's exp equals fixed_math's exp at every raw d from -24 to 0", "[gaussian]") {
  using E = chatrl::Fixed<std::int32_t, 26>;
  std::int64_t differ = 0;
  for (std::int64_t d = -cf::detail::GAUSSIAN_CUT; d <= 0; ++d)
    differ += cf::detail::gaussian_exp_q26(d) != chatrl::exp(E::from_wide_raw(d * 1024)).raw();
  CHECK(differ == 0);
  static_assert(cf::detail::gaussian_exp_q26(0) == (1 << 26) && cf::detail::gaussian_exp_q26(-(1 << 16)) != 0,
                "exp(0) = 1 in Q26; the constexpr path is the same code");
}

TEST_CASE("gaussian kernel: a model with no cluster decides action 0 at confidence 0 without reading a score",
          "[confidence][gaussian]") {
  const cf::detail::GaussianView empty{13, 3, 0, 28, cf::GaussianConfidence::posterior_cluster,
                                       nullptr, nullptr, nullptr, nullptr, nullptr};
  std::size_t action = 7;
  std::int32_t confidence = 123;
  cf::detail::gaussian_decide_raw(empty, nullptr, action, confidence);  // no score array at all
  CHECK(action == 0);
  CHECK(confidence == 0);
}
