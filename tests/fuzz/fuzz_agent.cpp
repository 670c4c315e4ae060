// SPDX-License-Identifier: MIT
// Fuzz target: arbitrary bytes as states (raw words and doubles, NaN/Inf/huge converted to fixed point) and
// rewards fed to the tile coder, the SARSA learner, the PPR step with a confidence model and the threshold
// ensemble. Invariants: tile indices < MEMORY, actions < NUM_ACTIONS, confidences in [0, 1], no UB.
#include "chatrl/confidence/ensemble.hpp"
#include "chatrl/domains/mountain_car/spec.hpp"
#include "chatrl/ppr.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

namespace mc = chatrl::domains::mountain_car;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using S = chatrl::Fixed<std::int32_t, 24>;
  using P = chatrl::Probability;
  using Agent = mc::FixedAgent;
  // One learner across inputs: weights accumulate, as in a soak. The fuzzer drives the learner and PPR itself
  // (two models, arbitrary rewards and terminal flags), below the Agent that would choose for it.
  static auto learner = std::make_unique<Agent::Learner>(mc::default_params<chatrl::Q16_16>());
  const chatrl::confidence::StumpModel<P, 2, 3, 0> stump(chatrl::Q16_16{}, 2, P::from_double(0.9), 0,
                                                          P::from_double(0.4));
  const chatrl::confidence::ThresholdEnsemble<decltype(stump), 5> ensemble(
      stump, {P::from_double(0.5), P::from_double(0.6), P::from_double(0.7), P::from_double(0.8), P::from_double(0.9)},
      1);
  chatrl::Ppr<P, P> ppr({P::from_double(0.999), P::from_double(0.999), P::from_double(0.9), 1, P::from_double(0.1)});
  chatrl::Pcg32 rng(size, 0);
  Agent::Coder::Tiles tiles{};
  Agent::Learner::Values q{};
  bool started = false;
  for (std::size_t off = 0; off + 12 <= size; off += 12) {
    std::int32_t raw = 0, reward = 0;
    float f = 0;
    std::memcpy(&raw, data + off, 4);
    std::memcpy(&f, data + off + 4, 4);
    std::memcpy(&reward, data + off + 8, 4);
    const std::array<S, 2> state = {S::from_raw(raw), S::from_double(static_cast<double>(f))};
    Agent::Coder::active_tiles(state, tiles);
    for (auto t : tiles)
      if (t >= Agent::Coder::MEMORY) __builtin_trap();
    learner->values(tiles, q);
    chatrl::PprBranch branch{};
    const std::size_t a = (reward & 1) ? ppr.select(ensemble, state, q, rng, branch) : ppr.select(stump, state, q, rng, branch);
    if (a >= mc::NUM_ACTIONS) __builtin_trap();
    const auto pred = ensemble.predict(state);
    if (pred.action >= mc::NUM_ACTIONS || pred.confidence < P{} || pred.confidence > P::one()) __builtin_trap();
    const auto r = chatrl::Q16_16::from_raw(reward);
    if (!started) {
      learner->start(tiles, a);
      started = true;
    } else if ((reward & 6) == 6) {
      learner->end(r);
      started = false;
    } else {
      learner->step(r, Agent::Unit::one(), tiles, a, (reward & 8) != 0);
    }
  }
  return 0;
}
