// SPDX-License-Identifier: MIT
// validate_mlp: the parameter domain the int8 MLP evaluator is proven for (chat-train headers static_assert it;
// fuzz_model checks that every validated parameter set evaluates to an action in range and a confidence in [0, 1]).
#include <array>
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>

#include "chatrl/confidence/mlp.hpp"

namespace cf = chatrl::confidence;
using chatrl::ModelStatus;

namespace {

using Params = cf::MlpParams<2, 3, 3, 2>;

Params valid_params() {
  Params p{};
  for (auto& r : p.input_scale) r = {1 << 30, 0};
  p.r1 = {1 << 30, -20};
  p.r2 = {0x7FFFFFFF, 31};
  p.logit_scale = {1 << 30, -30};
  p.zp1 = -128;
  p.zp2 = 127;
  return p;
}

}  // namespace

TEST_CASE("validate_mlp accepts normalised multipliers and in-range shifts and zero points", "[mlp]") {
  CHECK(cf::validate_mlp(valid_params()) == ModelStatus::ok);
}

TEST_CASE("validate_mlp rejects each parameter outside the proven domain", "[mlp]") {
  Params p = valid_params();
  p.logit_scale.multiplier = (1 << 30) - 1;  // not normalised: a negative one would turn logit differences positive
  CHECK(cf::validate_mlp(p) == ModelStatus::parameter_range);
  p = valid_params();
  p.input_scale[1].multiplier = -(1 << 30);
  CHECK(cf::validate_mlp(p) == ModelStatus::parameter_range);
  p = valid_params();
  p.r1.shift = 32;  // total right shift 63
  CHECK(cf::validate_mlp(p) == ModelStatus::parameter_range);
  p = valid_params();
  p.r2.shift = -31;  // total right shift 0
  CHECK(cf::validate_mlp(p) == ModelStatus::parameter_range);
  p = valid_params();
  p.zp1 = 128;
  CHECK(cf::validate_mlp(p) == ModelStatus::parameter_range);
  p = valid_params();
  p.zp2 = -129;
  CHECK(cf::validate_mlp(p) == ModelStatus::parameter_range);
  CHECK(std::string(chatrl::to_string(ModelStatus::parameter_range)) ==
        "parameter outside the evaluator's proven range");
}

TEST_CASE("validate_mlp bounds the biases so the int32 accumulators are exact", "[mlp]") {
  Params p = valid_params();
  p.b2[1] = static_cast<std::int32_t>(cf::detail::mlp_bias_limit(3));
  CHECK(cf::validate_mlp(p) == ModelStatus::ok);
  p.b2[1] += 1;
  CHECK(cf::validate_mlp(p) == ModelStatus::parameter_range);
  p = valid_params();
  p.b3[0] = -static_cast<std::int32_t>(cf::detail::mlp_bias_limit(3)) - 1;
  CHECK(cf::validate_mlp(p) == ModelStatus::parameter_range);
}

namespace {

/// xorshift64: a fixed stream of test values.
std::uint64_t next(std::uint64_t& s) {
  s ^= s << 13;
  s ^= s >> 7;
  s ^= s << 17;
  return s;
}

}  // namespace

TEST_CASE("requantize (one SMULL, high-word shift) equals shift_round of the 64-bit product", "[mlp]") {
  std::uint64_t s = 0x9E3779B97F4A7C15ULL;
  for (int i = 0; i < 200000; ++i) {
    const auto x = static_cast<std::int32_t>(next(s));
    const cf::Requant r{static_cast<std::int32_t>((next(s) >> 33) | (1U << 30)),
                        static_cast<std::int32_t>(next(s) % 62) - 30};
    const std::int64_t want =
        chatrl::detail::shift_round<chatrl::round_nearest>(std::int64_t{x} * r.multiplier, 31 + r.shift);
    CAPTURE(x, r.multiplier, r.shift);
    REQUIRE(cf::detail::requantize(x, cf::detail::requant_step(r)) == want);
  }
  for (std::int32_t x : {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX})
    for (std::int32_t sh : {-30, -1, 0, 1, 2, 31}) {
      const cf::Requant r{0x7FFFFFFF, sh};
      CHECK(cf::detail::requantize(x, cf::detail::requant_step(r)) ==
            chatrl::detail::shift_round<chatrl::round_nearest>(std::int64_t{x} * r.multiplier, 31 + sh));
    }
}

TEST_CASE("div_u64 (two 32-bit divisions) equals the 64-bit quotient", "[mlp]") {
  std::uint64_t s = 12345;
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t d = (next(s) >> (next(s) % 64)) | 1;
    const std::uint64_t n = next(s) >> (next(s) % 64);
    CAPTURE(n, d);
    REQUIRE(chatrl::detail::div_u64(n, d) == n / d);
  }
  for (std::uint64_t sum = std::uint64_t{1} << 26; sum < (std::uint64_t{12} << 26); sum += 7919)  // the softmax's
    REQUIRE(chatrl::detail::div_u64(std::uint64_t{1} << 56, sum) == (std::uint64_t{1} << 56) / sum);
  CHECK(chatrl::detail::div_u64(~std::uint64_t{0}, 0xFFFFFFFFULL) == ~std::uint64_t{0} / 0xFFFFFFFFULL);
  CHECK(chatrl::detail::div_u64(0xFFFFFFFEFFFFFFFFULL, 0xFFFFFFFFULL) == 0xFFFFFFFEFFFFFFFFULL / 0xFFFFFFFFULL);
}

TEST_CASE("folded-bias int32 layers equal the int64 formulation with the zero point per MAC", "[mlp]") {
  std::uint64_t s = 777;
  constexpr std::size_t N_IN = 37, N_OUT = 11;  // 11 = two passes of four rows + three single rows
  std::array<std::int8_t, N_IN> in{};
  std::array<std::int8_t, N_IN * N_OUT> w{};
  std::array<std::int32_t, N_OUT> b{}, bf{}, acc{};
  std::array<std::int8_t, N_OUT> out{};
  for (int round = 0; round < 2000; ++round) {
    const auto zp_in = static_cast<std::int32_t>(next(s) % 256) - 128;
    const auto zp_out = static_cast<std::int32_t>(next(s) % 256) - 128;
    const cf::Requant r{static_cast<std::int32_t>((next(s) >> 33) | (1U << 30)),
                        static_cast<std::int32_t>(next(s) % 32)};
    for (auto& v : in) v = static_cast<std::int8_t>(next(s));
    for (auto& v : w) v = static_cast<std::int8_t>(next(s));
    const std::int64_t lim = cf::detail::mlp_bias_limit(N_IN);
    for (auto& v : b)
      v = static_cast<std::int32_t>(static_cast<std::int64_t>(next(s) % static_cast<std::uint64_t>(2 * lim + 1)) - lim);
    cf::detail::fold_bias(w.data(), b.data(), N_IN, N_OUT, zp_in, bf.data());
    cf::detail::fully_connected_s32(in.data(), N_IN, w.data(), bf.data(), N_OUT, acc.data());
    cf::detail::fully_connected_s8(in.data(), N_IN, w.data(), bf.data(), N_OUT,
                                   cf::detail::int8_output(r, zp_out, zp_out), out.data());
    for (std::size_t o = 0; o < N_OUT; ++o) {
      std::int64_t a = b[o];
      for (std::size_t i = 0; i < N_IN; ++i) a += (std::int64_t{in[i]} - zp_in) * w[o * N_IN + i];
      REQUIRE(acc[o] == a);
      const std::int64_t q =
          chatrl::detail::shift_round<chatrl::round_nearest>(a * r.multiplier, 31 + r.shift) + zp_out;
      REQUIRE(out[o] == static_cast<std::int8_t>(q < zp_out ? zp_out : (q > 127 ? 127 : q)));
    }
  }
}
