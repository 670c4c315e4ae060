// SPDX-License-Identifier: MIT
// cartpole_chat_demo.cpp: CHAT on Cartpole on the MCU (issue 18): cartpole-demo's agent and seed with
// chatrl::PprSelector over the int8 MLP (4-50-50-2) that `chat-train fit --model mlp` exported from a recorded PD
// demonstration (models/cartpole_mlp.hpp; ctest chat-train.committed.cartpole_mlp regenerates and diffs it). It checks
// the header's check vectors, then learns NUM_EPISODES episodes, one line each: episode, steps, PPR branch counts so
// far (model, default action, explore, exploit), phi (raw Q1.30), weight checksum; then a final line. PPR: phi0 =
// PhiD = 0.999 per step (Algorithm 1, as on Keepaway), the header's threshold 0.6, epsilon 0.05; below it the learner
// decides (LowConfidence::own_policy): of two opposite pushes neither is a neutral a0. Host = M4 = M3 byte for byte
// (mcu:<cpu>:cartpole-chat-demo). RAM: the agent, 53 KiB static; the model stays in flash (held by pointer).
// QEMU: 0.35 s per run on either CPU (40 episodes, 19,635 steps).
#include "models/cartpole_mlp.hpp"

#include <chatrl/agent.hpp>
#include <chatrl/domains/cartpole/spec.hpp>
#include <chatrl/episode.hpp>
#include <chatrl/port/io.hpp>
#include <chatrl/ppr.hpp>
#include <chatrl/rng.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace {

namespace cp = chatrl::domains::cartpole;
namespace gm = chatrl::models::cartpole_mlp;

constexpr std::uint64_t SEED = 20170519;  // cartpole-demo's: the first decisions differ only by PPR
constexpr std::uint32_t NUM_EPISODES = 40;

using W = chatrl::Q16_16;
using Model = std::remove_cv_t<decltype(gm::model)>;
using Selector = chatrl::PprSelector<Model>;
using ChatAgent = chatrl::Agent<cp::AgentSpec<W>, Selector>;
using P = chatrl::Probability;

static_assert(gm::NUM_FEATURES == cp::NUM_FEATURES && gm::NUM_ACTIONS == cp::NUM_ACTIONS,
              "a Cartpole model: x, x_dot, theta, theta_dot; left / right");

constexpr Selector::Params ppr_params() noexcept {
  Selector::Params p{P::from_ratio(999, 1000), P::from_ratio(999, 1000),
                     Model::Confidence::from_raw(gm::info.threshold_raw), 0,
                     chatrl::convert<P>(cp::default_epsilon<W>())};
  p.low_confidence = chatrl::LowConfidence::own_policy;
  return p;
}

chatrl::Pcg32 rng(SEED, cp::STREAM);  // the starts, PPR's draws and the agent's choices
// Static storage: 53 KiB would not fit on a small MCU stack.
ChatAgent agent(cp::default_params<W>(), Selector(ppr_params(), gm::model), rng);

}  // namespace

int main() {
  std::uint32_t agree = 0;
  std::int64_t max_err = 0;
  for (std::size_t i = 0; i < gm::NUM_CHECKS; ++i) {
    std::array<W, gm::NUM_FEATURES> x{};
    for (std::size_t j = 0; j < gm::NUM_FEATURES; ++j) x[j] = W::from_raw(gm::check_input_raw[i][j]);
    const auto pred = gm::model.predict(x);
    if (pred.action == gm::check_action[i]) ++agree;
    std::int64_t err = static_cast<std::int64_t>(pred.confidence.raw()) - gm::check_confidence_raw[i];
    if (err < 0) err = -err;
    if (err > max_err) max_err = err;
  }
  chatrl::port::Line{}
      .text("model hidden ")
      .uint(gm::HIDDEN1)
      .text(" ")
      .uint(gm::HIDDEN2)
      .text(" threshold_raw ")
      .sint(gm::info.threshold_raw)
      .text(" checks ")
      .uint(gm::NUM_CHECKS)
      .text(" agree ")
      .uint(agree)
      .text(" max_confidence_error_raw ")
      .sint(max_err)
      .end();

  cp::CartPole<cp::State> env;
  std::uint64_t total_steps = 0;
  for (std::uint32_t episode = 1; episode <= NUM_EPISODES; ++episode) {
    env.reset(rng);
    const std::uint32_t steps = chatrl::run_episode(env, agent, cp::MAX_EPISODE_STEPS).decisions;
    total_steps += steps;
    const chatrl::PprCounts& c = agent.counts();
    chatrl::port::Line{}
        .text("episode ")
        .uint(episode)
        .text(" steps ")
        .uint(steps)
        .text(" model ")
        .uint(c.model)
        .text(" default ")
        .uint(c.default_action)
        .text(" explore ")
        .uint(c.explore)
        .text(" exploit ")
        .uint(c.exploit)
        .text(" phi_raw ")
        .sint(agent.selector().phi().raw())
        .text(" weights ")
        .uint(agent.checksum())
        .end();
  }
  chatrl::port::Line{}
      .text("final episodes ")
      .uint(NUM_EPISODES)
      .text(" total_steps ")
      .uint(total_steps)
      .text(" checks_agree ")
      .uint(agree)
      .text(" weights ")
      .uint(agent.checksum())
      .text(" rng ")
      .uint(rng.state())
      .end();
  return agree == gm::NUM_CHECKS ? 0 : 1;
}
