// SPDX-License-Identifier: MIT
// Fuzz target: arbitrary bytes as the parameters of an exported confidence model (what a corrupt or
// hand-edited chat-train header would hold), then arbitrary states through it. First byte: 0 tree, 1 Gaussian
// with W in Q16, 2 Gaussian with W in Q28, 3 MLP,
// bit 7 "repair" (the parameters are forced into validate_*'s domain, so the valid path is reached
// often). Invariants: validate_* never has UB; the tree walk and the Gaussian kernels are total for any
// parameters (action < NUM_ACTIONS, confidence in [0, 1]); the MLP is total for every validated parameter set;
// the same model answers the same state the same way twice; the PPR step with the model picks an action in
// range, the model's own where it was asked and confident. Differential: a valid tree's unchecked walk reaches
// the checked walk's leaf; the MLP's packed Cortex-M4 kernel (DspPortable) gives the generic kernel's logits.
#include "chatrl/confidence/gaussian.hpp"
#include "chatrl/confidence/mlp.hpp"
#include "chatrl/confidence/tree.hpp"
#include "chatrl/ppr.hpp"
#include "chatrl/rng.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace cf = chatrl::confidence;
using chatrl::ModelStatus;
using P = chatrl::ModelConfidence;  // = chatrl::Probability (ppr.hpp)
using chatrl::Q16_16;

namespace {

/// Reads little pieces off the input; past the end it yields zeros.
struct Bytes {
  const std::uint8_t* p;
  std::size_t n;
  template <class T>
  T take() {
    T v{};
    const std::size_t k = n < sizeof(T) ? n : sizeof(T);
    std::memcpy(&v, p, k);
    p += k;
    n -= k;
    return v;
  }
  template <class T, std::size_t N>
  void fill(std::array<T, N>& a) {
    for (auto& v : a) v = take<T>();
  }
};

/// Eight fuzzed states through m (and `also(x)`, a differential check of the caller's), then the PPR step.
template <class Model, std::size_t NF, class Also = void (*)(const std::array<Q16_16, NF>&)>
void check_states(const Model& m, Bytes& in, Also also = [](const std::array<Q16_16, NF>&) {}) {
  for (int s = 0; s < 8; ++s) {
    std::array<Q16_16, NF> x{};
    for (auto& v : x) {
      const auto kind = in.take<std::uint8_t>();
      if (kind & 1) {
        v = Q16_16::from_raw(in.take<std::int32_t>());
      } else {
        float f = in.take<float>();  // NaN, +-Inf and huge values are converted like any other
        v = Q16_16::from_double(static_cast<double>(f));
      }
    }
    const auto a = m.predict(x);
    if (a.action >= Model::NUM_ACTIONS || a.confidence < P{} || a.confidence > P::one()) __builtin_trap();
    const auto b = m.predict(x);
    if (b.action != a.action || b.confidence != a.confidence) __builtin_trap();
    also(x);
    // The PPR step (Algorithm 1) with this model, fuzzed parameters and Q-values: always an action in range,
    // the model's own action exactly when it is asked and confident.
    std::array<Q16_16, Model::NUM_ACTIONS> q{};
    for (auto& v : q) v = Q16_16::from_raw(in.take<std::int32_t>());
    const auto raw_p = [&] { return P::from_raw(static_cast<std::int32_t>(in.take<std::uint32_t>() % (P::one().raw() + 1U))); };
    const std::uint8_t mode = in.take<std::uint8_t>();
    chatrl::PprParams<P, P> params{raw_p(), raw_p(), raw_p(), in.take<std::uint8_t>() % (Model::NUM_ACTIONS + 2), raw_p(),
                                   (mode & 1) ? chatrl::PhiDecay::per_episode : chatrl::PhiDecay::per_step,
                                   (mode & 2) ? chatrl::LowConfidence::own_policy : chatrl::LowConfidence::default_action};
    chatrl::Ppr<P, P> ppr(params);
    chatrl::Pcg32 rng(in.take<std::uint64_t>(), 0);
    for (int k = 0; k < 4; ++k) {
      chatrl::PprBranch branch{};
      const std::size_t act = ppr.select(m, x, q, rng, branch);
      if (act >= Model::NUM_ACTIONS) __builtin_trap();
      if (branch == chatrl::PprBranch::model && (act != a.action || a.confidence < params.threshold)) __builtin_trap();
    }
    if (ppr.phi() < P{} || ppr.phi() > P::one()) __builtin_trap();
  }
}

void fuzz_tree(Bytes& in, bool repair) {
  constexpr std::size_t NF = 4, NA = 3, NN = 15;
  std::array<cf::TreeNode, NN> nodes{};
  for (std::size_t i = 0; i < NN; ++i) {
    nodes[i].value = in.take<std::int32_t>();
    nodes[i].feature = in.take<std::uint16_t>();
    nodes[i].next = in.take<std::uint16_t>();
    if (repair) {
      const bool leaf = (nodes[i].feature & 1) != 0 || i + 2 >= NN;
      if (leaf) {
        nodes[i].feature = cf::TREE_LEAF;
        nodes[i].next = static_cast<std::uint16_t>(nodes[i].next % NA);
        nodes[i].value = static_cast<std::int32_t>(static_cast<std::uint32_t>(nodes[i].value) %
                                                   (chatrl::MODEL_CONFIDENCE_ONE_RAW + 1U));
      } else {
        nodes[i].feature = static_cast<std::uint16_t>(nodes[i].feature % NF);
        nodes[i].next = static_cast<std::uint16_t>(i + 2 + nodes[i].next % (NN - i - 2));
      }
    }
  }
  const ModelStatus st = cf::validate_tree<NF, NA>(nodes);
  if (repair && st != ModelStatus::ok) __builtin_trap();
  const cf::Tree<P, NF, NA, NN> tree(nodes);
  if (tree.valid() != (st == ModelStatus::ok)) __builtin_trap();
  // Differential: the unchecked walk of a valid tree reaches the checked walk's leaf.
  check_states<decltype(tree), NF>(tree, in, [&](const std::array<Q16_16, NF>& x) {  // total even when invalid
    std::array<std::int32_t, NF> xr{};
    for (std::size_t j = 0; j < NF; ++j) xr[j] = x[j].raw();
    if (tree.leaf_index(x) != cf::detail::tree_leaf_raw(nodes.data(), NN, NF, xr.data())) __builtin_trap();
  });
}

template <int WFrac>
void fuzz_gaussian(Bytes& in, bool repair) {
  constexpr std::size_t NF = 3, NA = 3, NC = 4;
  using Params = cf::GaussianParams<NF, NC>;
  Params p{};
  in.fill(p.action);
  in.fill(p.selectable);
  in.fill(p.log_weight_raw);
  in.fill(p.mean_raw);
  in.fill(p.whiten_raw);
  const auto mode = static_cast<cf::GaussianConfidence>(in.take<std::uint8_t>() % 4);
  if (repair) {
    for (std::size_t c = 0; c < NC; ++c) {
      p.action[c] = static_cast<std::uint16_t>(p.action[c] % NA);
      p.selectable[c] = static_cast<std::uint8_t>(c == 0 ? 1 : p.selectable[c] & 1);
      p.log_weight_raw[c] %= (std::int32_t{1} << 30);
      for (std::size_t k = 0; k < NF; ++k) {
        std::int32_t& d = p.whiten_raw[c * Params::TRI + k * (k + 1) / 2 + k];
        d = static_cast<std::int32_t>(1 + static_cast<std::uint32_t>(d) % 0x7FFFFFFFU);
      }
    }
  }
  const ModelStatus st = cf::validate_gaussian<NA, WFrac>(p);
  if (repair && st != ModelStatus::ok) __builtin_trap();
  const cf::Gaussian<P, NF, NA, NC, WFrac> model(p, mode);
  check_states<decltype(model), NF>(model, in);  // the kernels clamp every intermediate: total for any params
}

void fuzz_mlp(Bytes& in, bool repair) {
  constexpr std::size_t NF = 4, H1 = 5, H2 = 4, NA = 3;
  using Params = cf::MlpParams<NF, H1, H2, NA>;
  Params p{};
  in.fill(p.input_offset_raw);
  for (auto& r : p.input_scale) r = {in.take<std::int32_t>(), in.take<std::int32_t>()};
  in.fill(p.w1);
  in.fill(p.b1);
  p.r1 = {in.take<std::int32_t>(), in.take<std::int32_t>()};
  p.zp1 = in.take<std::int32_t>();
  in.fill(p.w2);
  in.fill(p.b2);
  p.r2 = {in.take<std::int32_t>(), in.take<std::int32_t>()};
  p.zp2 = in.take<std::int32_t>();
  in.fill(p.w3);
  in.fill(p.b3);
  p.logit_scale = {in.take<std::int32_t>(), in.take<std::int32_t>()};
  auto fix = [](cf::Requant& r) {
    r.multiplier = static_cast<std::int32_t>((std::uint32_t{1} << 30) | (static_cast<std::uint32_t>(r.multiplier) >> 2));
    r.shift = -30 + static_cast<std::int32_t>(static_cast<std::uint32_t>(r.shift) % 62U);
  };
  if (repair) {
    for (auto& r : p.input_scale) fix(r);
    fix(p.r1);
    fix(p.r2);
    fix(p.logit_scale);
    p.zp1 = -128 + static_cast<std::int32_t>(static_cast<std::uint32_t>(p.zp1) % 256U);
    p.zp2 = -128 + static_cast<std::int32_t>(static_cast<std::uint32_t>(p.zp2) % 256U);
    auto bias = [](auto& b) {  // inside validate_mlp's bias bound (int32 accumulators stay exact)
      for (std::int32_t& v : b) v %= std::int32_t{1} << 30;
    };
    bias(p.b1);
    bias(p.b2);
    bias(p.b3);
  }
  const ModelStatus st = cf::validate_mlp(p);
  if (repair && st != ModelStatus::ok) __builtin_trap();
  if (st != ModelStatus::ok) return;  // the header static_asserts validate_mlp: no device runs such a model
  const cf::Mlp<P, NF, H1, H2, NA> model(p);
  // Differential: the Cortex-M4 SMLAD kernel (run here through its bit-exact C++ model; H1 = 5 has a one-input
  // tail) gives the generic kernel's accumulators exactly.
  check_states<decltype(model), NF>(model, in, [&](const std::array<Q16_16, NF>& x) {
    if (model.template logits_packed<chatrl::detail::DspPortable>(x) != model.logits_s32(x)) __builtin_trap();
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  Bytes in{data + 1, size - 1};
  const bool repair = (data[0] & 0x80) != 0;
  switch (data[0] & 0x7F) {
    case 0: fuzz_tree(in, repair); break;
    case 1: fuzz_gaussian<16>(in, repair); break;
    case 2: fuzz_gaussian<28>(in, repair); break;
    case 3: fuzz_mlp(in, repair); break;
    default: break;
  }
  return 0;
}
