// SPDX-License-Identifier: MIT
// cartpole_drop_demo.cpp: DRoP on Cartpole on the MCU (issue 19): cartpole-demo's agent and seed with
// chatrl::DropSelector (core's drop.hpp) over cartpole-chat-demo's prior, the int8 MLP (4-50-50-2) that `chat-train
// fit --model mlp` exported from a recorded PD demonstration (models/cartpole_mlp.hpp). No phi and no threshold: each
// state's online confidence in the prior and in the agent's own Q, learned by TD from the reward, picks who acts
// (the hard rule, ties to the prior, a random source with probability 0.05; beta = the learner's alpha; the
// raw-reward update, bootstrap on the acting source: chat-bench's Cartpole settings). It checks the header's check vectors, then learns
// NUM_EPISODES episodes, one line each: episode, steps, decisions by the prior and by the agent's own Q (explore,
// exploit) so far, the sum of the confidence weights (raw), the Q weights' checksum; then a final line. Host = M4 =
// M3 byte for byte (mcu:<cpu>:cartpole-drop-demo). RAM: the agent (53 KiB) and the confidence table (2 x 4096 x
// 4 B = 32 KiB), static; the model stays in flash (held by pointer).
#include "models/cartpole_mlp.hpp"

#include <chatrl/agent.hpp>
#include <chatrl/domains/cartpole/spec.hpp>
#include <chatrl/drop.hpp>
#include <chatrl/episode.hpp>
#include <chatrl/port/io.hpp>
#include <chatrl/rng.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace {

namespace cp = chatrl::domains::cartpole;
namespace gm = chatrl::models::cartpole_mlp;

constexpr std::uint64_t SEED = 20170519;  // cartpole-demo's
constexpr std::uint32_t NUM_EPISODES = 40;

using W = chatrl::Q16_16;
using Spec = cp::AgentSpec<W>;
using Model = std::remove_cv_t<decltype(gm::model)>;
using Table = chatrl::DropTable<W, 2, Spec::Coder::MEMORY>;
using Selector = chatrl::DropSelector<Model, 1, Table, Spec::Coder::NUM_ACTIVE>;
using DropAgent = chatrl::Agent<Spec, Selector>;
using Unit = DropAgent::Unit;

static_assert(gm::NUM_FEATURES == cp::NUM_FEATURES && gm::NUM_ACTIONS == cp::NUM_ACTIONS,
              "a Cartpole model: x, x_dot, theta, theta_dot; left / right");

constexpr Selector::Params drop_params() noexcept {
  return {chatrl::DropRule::hard, chatrl::DropUpdate::raw, cp::default_params<W>().alpha, cp::default_epsilon<W>(),
          chatrl::DropBootstrap::same_source, chatrl::DropOwn::learned, cp::default_epsilon<W>()};
}

chatrl::Pcg32 rng(SEED, cp::STREAM);  // the starts, the sources' and the agent's draws
// Static storage: 85 KiB would not fit on a small MCU stack.
Table table;
DropAgent agent(cp::default_params<W>(), Selector(drop_params(), {&gm::model}, table), rng);

/// Sum of every confidence weight (raw, wrapping): one number that changes if any update does.
std::uint32_t confidence_sum() noexcept {
  std::uint32_t s = 0;
  for (const auto& row : table.weights)
    for (const W w : row) s += static_cast<std::uint32_t>(w.raw());
  return s;
}

}  // namespace

int main() {
  std::uint32_t agree = 0;
  for (std::size_t i = 0; i < gm::NUM_CHECKS; ++i) {
    std::array<W, gm::NUM_FEATURES> x{};
    for (std::size_t j = 0; j < gm::NUM_FEATURES; ++j) x[j] = W::from_raw(gm::check_input_raw[i][j]);
    if (gm::model.predict(x).action == gm::check_action[i]) ++agree;
  }
  chatrl::port::Line{}.text("model checks ").uint(gm::NUM_CHECKS).text(" agree ").uint(agree).end();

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
        .text(" prior ")
        .uint(c.model)
        .text(" explore ")
        .uint(c.explore)
        .text(" exploit ")
        .uint(c.exploit)
        .text(" confidence_sum ")
        .uint(confidence_sum())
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
