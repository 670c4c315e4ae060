// SPDX-License-Identifier: MIT
// detail/arm_dsp.hpp and the packed int8 kernel of confidence/mlp.hpp on the host: DspPortable (the C++ model of
// SXTB16 / SMLAD / QSUB / SMMULR), sat_bits and smlal_pair against the instructions' definitions, and
// fully_connected_packed<DspPortable> (the same lanes and accumulation order the Cortex-M4 build runs with
// DspNative) against the generic layer, on random layers with biases anywhere in validate_mlp's range, and
// Mlp::logits_packed<DspPortable> (the M4's whole int8 path: tail words, uninitialised buffers) against logits_s32
// on random models and on the committed Mario model. The M4 and M3 runs under QEMU (mcu:<cpu>:model-bench) check
// the instructions themselves.
#include <array>
#include <catch2/catch.hpp>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "chatrl/confidence/mlp.hpp"
#include "chatrl/detail/arm_dsp.hpp"
#include "chatrl/fixed.hpp"
#include "support/splitmix.hpp"

#include "../../port/demos/models/mario_mlp.hpp"  // the committed model the M4 benchmark runs

namespace cf = chatrl::confidence;
using chatrl::detail::DspPortable;

namespace {

std::uint64_t next(std::uint64_t& s) { return chatrl::test::splitmix64(s); }

std::int32_t lane16(std::uint32_t v, int half) { return static_cast<std::int16_t>((v >> (16 * half)) & 0xFFFFU); }

}  // namespace

TEST_CASE("arm_dsp: sxtb16 takes bytes 0 and 2, sxtb16_ror8 bytes 1 and 3, sign-extended", "[arm_dsp]") {
  std::uint64_t s = 11;
  for (int i = 0; i < 10000; ++i) {
    const auto v = static_cast<std::uint32_t>(next(s));
    CAPTURE(v);
    const auto byte = [v](int b) { return std::int32_t{static_cast<std::int8_t>((v >> (8 * b)) & 0xFFU)}; };
    REQUIRE(lane16(DspPortable::sxtb16(v), 0) == byte(0));
    REQUIRE(lane16(DspPortable::sxtb16(v), 1) == byte(2));
    REQUIRE(lane16(DspPortable::sxtb16_ror8(v), 0) == byte(1));
    REQUIRE(lane16(DspPortable::sxtb16_ror8(v), 1) == byte(3));
  }
  const std::array<std::int8_t, 4> bytes = {-128, 127, -1, 5};
  CHECK(DspPortable::read_s8x4(bytes.data()) == 0x05FF7F80U);  // little-endian, byte 0 lowest
}

TEST_CASE("arm_dsp: smlad adds both halfword products modulo 2^32, qsub saturates", "[arm_dsp]") {
  std::uint64_t s = 12;
  for (int i = 0; i < 10000; ++i) {
    const auto a = static_cast<std::uint32_t>(next(s)), b = static_cast<std::uint32_t>(next(s));
    const auto acc = static_cast<std::int32_t>(static_cast<std::uint32_t>(next(s)));
    CAPTURE(a, b, acc);
    const std::int64_t exact = std::int64_t{acc} + lane16(a, 0) * lane16(b, 0) + lane16(a, 1) * lane16(b, 1);
    const std::int64_t wrapped = ((exact % 0x100000000LL) + 0x100000000LL + 0x80000000LL) % 0x100000000LL - 0x80000000LL;
    REQUIRE(DspPortable::smlad(a, b, acc) == wrapped);
    const auto x = static_cast<std::int32_t>(static_cast<std::uint32_t>(next(s)));
    const std::int64_t d = std::int64_t{x} - acc;
    REQUIRE(DspPortable::qsub(x, acc) == (d > INT32_MAX ? INT32_MAX : (d < INT32_MIN ? INT32_MIN : d)));
    REQUIRE(chatrl::detail::sub_sat(x, acc) == DspPortable::qsub(x, acc));
  }
  CHECK(DspPortable::qsub(INT32_MIN, 1) == INT32_MIN);
  CHECK(DspPortable::qsub(INT32_MAX, -1) == INT32_MAX);
}

TEST_CASE("arm_dsp: smmulr is the rounded high word, sat_bits saturates, smlal_pair sums exactly modulo 2^64",
          "[arm_dsp]") {
  std::uint64_t s = 13;
  for (int i = 0; i < 10000; ++i) {
    const auto a = static_cast<std::int32_t>(static_cast<std::uint32_t>(next(s)));
    const auto b = static_cast<std::int32_t>(static_cast<std::uint32_t>(next(s)));
    CAPTURE(a, b);
    // SMMULR (Arm ARM): (a b + 0x80000000)[63:32]; the int64 sum cannot overflow for |a b| <= 2^62
    const std::int64_t p = std::int64_t{a} * b;
    const std::int64_t hi = p >= 0 ? (p + 0x80000000LL) / 0x100000000LL : -((-p + 0x7FFFFFFFLL) / 0x100000000LL);
    REQUIRE(DspPortable::smmulr(a, b) == hi);
    REQUIRE(chatrl::detail::mul_hi_round(a, b) == DspPortable::smmulr(a, b));
    const auto sat28 = [](std::int64_t v) {
      return v > (1 << 27) - 1 ? (1 << 27) - 1 : (v < -(1 << 27) ? -(1 << 27) : v);
    };
    REQUIRE(chatrl::detail::sat_bits<28>(a) == sat28(a));
    const std::array<std::int32_t, 4> w = {0, 0, a, b};
    const std::array<std::int32_t, 4> d = {0, 0, b >> 4, a >> 4};  // |w d| <= 2^58 per term
    const std::int64_t sum = -12345 + std::int64_t{a} * d[2] + std::int64_t{b} * d[3];
    REQUIRE(chatrl::detail::smlal_pair<2>(-12345, w.data(), d.data()) == sum);
    // two offsets, and a sum modulo 2^64 (the fast GPHAT rows: partial sums may leave int64, the final one not)
    const std::array<std::int32_t, 2> x = {a >> 1, b >> 1};  // |a x0 + b x1| <= 2^62
    const std::int64_t exact = std::int64_t{a} * x[0] + std::int64_t{b} * x[1];
    const std::int64_t big = INT64_MAX - 5;
    const std::int64_t wrapped = static_cast<std::int64_t>(static_cast<std::uint64_t>(big) +
                                                           static_cast<std::uint64_t>(exact));
    REQUIRE(chatrl::detail::smlal_pair<2, 0>(big, w.data(), x.data()) == wrapped);
    REQUIRE(chatrl::detail::add_wrap(chatrl::detail::smlal_pair<2, 0>(big, w.data(), x.data()), -big) == exact);
    REQUIRE(chatrl::detail::opaque(a) == a);
  }
  CHECK(DspPortable::smmulr(INT32_MIN, INT32_MIN) == 1 << 30);
  CHECK(DspPortable::smmulr(1 << 15, 1 << 16) == 1);  // exactly half rounds up
  CHECK(DspPortable::smmulr(-(1 << 15), 1 << 16) == 0);
  CHECK(chatrl::detail::sat_bits<28>(INT32_MIN) == -(1 << 27));
  CHECK(chatrl::detail::sat_bits<28>(1 << 27) == (1 << 27) - 1);
  CHECK(chatrl::detail::sat_bits<32>(INT32_MAX) == INT32_MAX);
  static_assert(chatrl::detail::sat_bits<2>(5) == 1 && chatrl::detail::mul_hi_round(1 << 16, 1 << 16) == 1,
                "the constexpr paths (no instruction) give the same numbers");
}

TEST_CASE("arm_dsp: the packed layer equals the generic layer on every shape and any validated bias", "[arm_dsp][mlp]") {
  const std::size_t n_in = GENERATE(as<std::size_t>{}, 1, 2, 3, 4, 5, 6, 7, 8, 9, 27, 50);
  const std::size_t n_out = GENERATE(as<std::size_t>{}, 1, 2, 3, 4, 5, 12, 50);
  std::uint64_t s = 1000 + n_in * 64 + n_out;
  std::vector<std::int8_t> in(n_in), w(n_in * n_out);
  std::vector<std::int32_t> b(n_out), bf(n_out), generic(n_out), packed(n_out);
  const std::int64_t lim = cf::detail::mlp_bias_limit(n_in);
  for (int round = 0; round < 300; ++round) {
    CAPTURE(n_in, n_out, round);
    const bool extreme = round % 3 == 0;  // every input and weight at -128: the largest products
    for (auto& v : in) v = extreme ? std::int8_t{-128} : static_cast<std::int8_t>(next(s));
    for (auto& v : w) v = extreme ? std::int8_t{-128} : static_cast<std::int8_t>(next(s));
    for (auto& v : b)
      v = static_cast<std::int32_t>(static_cast<std::int64_t>(next(s) % static_cast<std::uint64_t>(2 * lim + 1)) - lim);
    const auto zp_in = static_cast<std::int32_t>(next(s) % 256) - 128;
    cf::detail::fold_bias(w.data(), b.data(), n_in, n_out, zp_in, bf.data());
    cf::detail::fully_connected(in.data(), n_in, w.data(), bf.data(), n_out,
                                [&generic](std::size_t o, std::int32_t a) { generic[o] = a; });
    cf::detail::fully_connected_packed<DspPortable>(in.data(), n_in, w.data(), bf.data(), n_out,
                                                    [&packed](std::size_t o, std::int32_t a) { packed[o] = a; });
    REQUIRE(packed == generic);
  }
}

TEST_CASE("arm_dsp: int8_outputs equals Int8Output per element for every total shift", "[arm_dsp][mlp]") {
  std::uint64_t s = 99;
  std::array<std::int32_t, 64> acc{};
  std::array<std::int8_t, 64> fast{};
  for (int round = 0; round < 4000; ++round) {
    const cf::Requant r{static_cast<std::int32_t>((next(s) >> 34) | (1U << 30)),
                        static_cast<std::int32_t>(next(s) % 62) - 30};  // total shift 1..62
    const auto zp = static_cast<std::int32_t>(next(s) % 256) - 128;
    const cf::detail::Int8Output stage = cf::detail::int8_output(r, zp, zp);
    for (auto& a : acc) a = static_cast<std::int32_t>(static_cast<std::uint32_t>(next(s)) >> (next(s) % 32));
    for (std::size_t i = 0; i < acc.size(); i += 2) acc[i] = -acc[i];
    acc[0] = INT32_MIN;
    acc[1] = INT32_MAX;
    cf::detail::int8_outputs(acc.data(), acc.size(), stage, fast.data());
    for (std::size_t o = 0; o < acc.size(); ++o) {
      CAPTURE(r.multiplier, r.shift, zp, acc[o]);
      REQUIRE(fast[o] == stage(acc[o]));
    }
  }
}

namespace {

/// A random model validate_mlp accepts, with shifts that keep most activations off the clamps.
template <std::size_t NF, std::size_t H1, std::size_t H2, std::size_t NA>
void random_mlp(cf::MlpParams<NF, H1, H2, NA>& p, std::uint64_t& s) {
  auto req = [&s](int lo, int hi) {
    return cf::Requant{static_cast<std::int32_t>((1U << 30) | (next(s) >> 34)),
                       lo + static_cast<std::int32_t>(next(s) % static_cast<std::uint64_t>(hi - lo + 1))};
  };
  auto bias = [&s](std::size_t n_in, bool wide) {
    const std::int64_t lim = wide ? cf::detail::mlp_bias_limit(n_in) : 1 << 14;
    return static_cast<std::int32_t>(static_cast<std::int64_t>(next(s) % static_cast<std::uint64_t>(2 * lim + 1)) - lim);
  };
  const bool wide = next(s) % 8 == 0;
  for (auto& v : p.input_offset_raw) v = static_cast<std::int32_t>(next(s) % (1U << 22)) - (1 << 21);
  for (auto& r : p.input_scale) r = req(-16, -8);
  for (auto& v : p.w1) v = static_cast<std::int8_t>(next(s));
  for (auto& v : p.b1) v = bias(NF, wide);
  p.r1 = req(4, 14);
  p.zp1 = next(s) % 2 == 0 ? -128 : static_cast<std::int32_t>(next(s) % 256) - 128;
  for (auto& v : p.w2) v = static_cast<std::int8_t>(next(s));
  for (auto& v : p.b2) v = bias(H1, wide);
  p.r2 = req(4, 14);
  p.zp2 = next(s) % 2 == 0 ? -128 : static_cast<std::int32_t>(next(s) % 256) - 128;
  for (auto& v : p.w3) v = static_cast<std::int8_t>(next(s));
  for (auto& v : p.b3) v = bias(H2, wide);
  p.logit_scale = req(-30, 31);
}

template <std::size_t NF, std::size_t H1, std::size_t H2, std::size_t NA>
void check_packed_model(std::uint64_t seed) {
  std::uint64_t s = seed;
  auto p = std::make_unique<cf::MlpParams<NF, H1, H2, NA>>();
  for (int m = 0; m < 20; ++m) {
    random_mlp(*p, s);
    REQUIRE(cf::validate_mlp(*p) == chatrl::ModelStatus::ok);
    const cf::Mlp<chatrl::ModelConfidence, NF, H1, H2, NA> model{*p};
    for (int round = 0; round < 50; ++round) {
      std::array<chatrl::Q16_16, NF> x{};
      for (auto& v : x)  // mostly near the offsets, sometimes anywhere (saturated inputs)
        v = chatrl::Q16_16::from_raw(round % 10 == 0 ? static_cast<std::int32_t>(static_cast<std::uint32_t>(next(s)))
                                                     : static_cast<std::int32_t>(next(s) % (1U << 23)) - (1 << 22));
      CAPTURE(NF, H1, H2, NA, m, round);
      REQUIRE(model.template logits_packed<DspPortable>(x) == model.logits_s32(x));
    }
  }
}

}  // namespace

TEST_CASE("arm_dsp: the packed MLP path equals the generic one on random models of every tail", "[arm_dsp][mlp]") {
  check_packed_model<27, 50, 50, 12>(1);  // the Mario shape: tails 3, 2, 2 inputs; 2, 2, 0 rows past a block of 4
  check_packed_model<4, 8, 4, 2>(2);      // no tails
  check_packed_model<5, 9, 6, 3>(3);      // tails 1, 1, 2
  check_packed_model<3, 2, 7, 5>(4);      // fewer than 4 inputs (generic loop), tail 3
}

TEST_CASE("arm_dsp: the packed MLP path equals the generic one on the committed Mario model", "[arm_dsp][mlp]") {
  namespace mm = chatrl::models::mario_mlp;
  for (std::size_t t = 0; t < mm::NUM_CHECKS; ++t) {
    std::array<chatrl::Q16_16, mm::NUM_FEATURES> x{};
    for (std::size_t j = 0; j < mm::NUM_FEATURES; ++j) x[j] = chatrl::Q16_16::from_raw(mm::check_input_raw[t][j]);
    CAPTURE(t);
    REQUIRE(mm::model.logits_packed<DspPortable>(x) == mm::model.logits_s32(x));
    REQUIRE(mm::model.predict(x).action == mm::check_action[t]);
  }
}
