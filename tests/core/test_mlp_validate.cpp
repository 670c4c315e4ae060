// SPDX-License-Identifier: MIT
// validate_mlp: the parameter domain the int8 MLP evaluator is proven for (chat-train headers static_assert it;
// fuzz_model checks that every validated parameter set evaluates to an action in range and a confidence in [0, 1]).
#include "chatrl/confidence/mlp.hpp"

#include <catch2/catch.hpp>

#include <string>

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
  CHECK(std::string(chatrl::to_string(ModelStatus::parameter_range)) == "parameter outside the evaluator's proven range");
}
