// SPDX-License-Identifier: MIT
// cartpole_bench.cpp: the cost of one Cartpole agent step, measured by bench/mcu/insn-count.sh --program
// cartpole-bench (ctest mcu:insn-count:cartpole-bench). After WARMUP_EPISODES of learning (so weights and traces are
// realistic: lambda 0.8 keeps about 20 states of traces) it plays one episode call by call, wrapping each call in
// chatrl_bench_begin()/chatrl_bench_end() after a "bench <label>" line: tile coding (16 tilings of 4 inputs), Q(s, .),
// epsilon-greedy, PPR with each committed model (the int8 MLP of cartpole-chat-demo and the GPHAT of the same
// demonstration; asked, and not asked), each model's prediction alone, the simulator step and the SARSA(lambda)
// update; then whole `Agent::step` calls, of the no-prior agent and of cartpole-chat-demo's CHAT agent with the
// model asked on every step (phi held at 1: the worst case), and of cartpole-drop-demo's DRoP agent (GPHAT prior).
// drop_gphat_decision is DRoP's share of one step (drop.hpp: the update of the source that acted and the next
// choice, the prior asked whenever it acts). The calls are the agent's own (agent.hpp choose() and step()). Integers and labels only, so ctest also diffs host and MCU output (mcu:<cpu>:cartpole-bench).
#include "models/cartpole_gphat.hpp"
#include "models/cartpole_mlp.hpp"

#include <chatrl/agent.hpp>
#include <chatrl/domains/cartpole/spec.hpp>
#include <chatrl/drop.hpp>
#include <chatrl/episode.hpp>
#include <chatrl/port/io.hpp>
#include <chatrl/ppr.hpp>
#include <chatrl/rng.hpp>

#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace {

using chatrl::port::measure;  // one counting window per call, announced by "bench <label>"

namespace cp = chatrl::domains::cartpole;
namespace gm = chatrl::models::cartpole_gphat;
namespace nm = chatrl::models::cartpole_mlp;

using W = chatrl::Q16_16;
using Agent = cp::FixedAgent;
using Unit = Agent::Unit;
using P = chatrl::Probability;
using Gphat = std::remove_cv_t<decltype(gm::model)>;
using Mlp = std::remove_cv_t<decltype(nm::model)>;
template <class Model>
using Selector = chatrl::PprSelector<Model>;
using ChatAgent = chatrl::Agent<cp::AgentSpec<W>, Selector<Mlp>>;
using DropTable = chatrl::DropTable<W, 2, Agent::MEMORY>;
using DropSelector = chatrl::DropSelector<Gphat, 1, DropTable, Agent::NUM_ACTIVE>;
using DropAgent = chatrl::Agent<cp::AgentSpec<W>, DropSelector>;

constexpr std::uint64_t SEED = 20170519;
constexpr std::uint32_t WARMUP_EPISODES = 120;      // the no-prior agent's: episodes of about 450 steps by then
constexpr std::uint32_t CHAT_WARMUP_EPISODES = 10;  // the CHAT agent balances from the start (model always asked)
constexpr std::uint32_t DROP_WARMUP_EPISODES = 10;  // so does the DRoP agent (ties go to the prior)
constexpr std::uint32_t MEASURED_STEPS = 64;
constexpr std::uint32_t CALIBRATION_WINDOWS = 4;

/// PPR as in cartpole-chat-demo, with phi fixed at phi0 (decay 1): phi 1 asks the model on every step, phi 0 never.
template <class Model>
constexpr typename Selector<Model>::Params ppr_params(P phi, std::int32_t threshold_raw) noexcept {
  typename Selector<Model>::Params p{phi, P::from_int(1), Model::Confidence::from_raw(threshold_raw), 0,
                                     chatrl::convert<P>(cp::default_epsilon<W>())};
  p.low_confidence = chatrl::LowConfidence::own_policy;
  return p;
}

chatrl::Pcg32 rng(SEED, cp::STREAM);          // the starts and the no-prior agent's choices, as in cartpole-demo
chatrl::Pcg32 chat_rng(SEED + 1, cp::STREAM);  // the CHAT agent's, so it does not change the no-prior episode
chatrl::Pcg32 side_rng(SEED + 2, cp::STREAM);  // the selectors measured alone
chatrl::Pcg32 drop_rng(SEED + 3, cp::STREAM);  // the DRoP agent's
/// cartpole-drop-demo's DRoP: hard rule, raw reward, beta = alpha, epsilon 0.05, best-source bootstrap.
constexpr DropSelector::Params drop_params() noexcept {
  return {chatrl::DropRule::hard, chatrl::DropUpdate::raw, cp::default_params<W>().alpha, cp::default_epsilon<W>(),
          chatrl::DropBootstrap::same_source, chatrl::DropOwn::learned, cp::default_epsilon<W>()};
}
Agent agent = cp::make_agent<W>(rng);          // static storage, as in the demos
ChatAgent chat_agent(cp::default_params<W>(),
                     Selector<Mlp>(ppr_params<Mlp>(P::from_int(1), nm::info.threshold_raw), nm::model), chat_rng);
DropTable drop_table;
DropTable side_drop_table;  // the DRoP selector measured alone learns its own
DropAgent drop_agent(cp::default_params<W>(), DropSelector(drop_params(), {&gm::model}, drop_table), drop_rng);

/// Whole agent steps for up to MEASURED_STEPS of a fresh episode; returns the steps measured.
template <class A>
std::uint32_t measure_agent_steps(const char* label, A& a, cp::CartPole<cp::State>& env) noexcept {
  env.reset(rng);
  std::size_t action = a.start(env.observation());
  std::uint32_t n = 0;
  for (; n < MEASURED_STEPS; ++n) {
    const auto t = env.transition(action);
    if (t.terminal) {
      a.end(W::from_int(t.reward));
      break;
    }
    measure(label, [&] {
      action = a.step(W::from_int(t.reward), t.duration, env.observation());
      chatrl::port::do_not_optimize(action);
    });
  }
  if (n == MEASURED_STEPS) a.truncate();
  return n;
}

}  // namespace

int main() {
  for (std::uint32_t i = 0; i < CALIBRATION_WINDOWS; ++i) measure("empty", [] {});

  cp::CartPole<cp::State> env;
  for (std::uint32_t episode = 0; episode < WARMUP_EPISODES; ++episode) {
    env.reset(rng);
    static_cast<void>(chatrl::run_episode(env, agent, cp::MAX_EPISODE_STEPS));
  }
  for (std::uint32_t episode = 0; episode < CHAT_WARMUP_EPISODES; ++episode) {
    env.reset(chat_rng);
    static_cast<void>(chatrl::run_episode(env, chat_agent, cp::MAX_EPISODE_STEPS));
  }
  for (std::uint32_t episode = 0; episode < DROP_WARMUP_EPISODES; ++episode) {
    env.reset(drop_rng);
    static_cast<void>(chatrl::run_episode(env, drop_agent, cp::MAX_EPISODE_STEPS));
  }

  // The parts of one step, in the order Agent::step runs them, on the no-prior agent's learner.
  chatrl::EpsilonGreedy<Unit> epsilon_greedy(cp::default_epsilon<W>());
  Selector<Mlp> mlp_asked(ppr_params<Mlp>(P::from_int(1), nm::info.threshold_raw), nm::model);
  Selector<Gphat> gphat_asked(ppr_params<Gphat>(P::from_int(1), gm::info.threshold_raw), gm::model);
  Selector<Mlp> not_asked(ppr_params<Mlp>(P{}, nm::info.threshold_raw), nm::model);
  DropSelector drop_alone(drop_params(), {&gm::model}, side_drop_table);
  Agent::Tiles tiles{};
  Agent::Learner::Values q{};
  std::size_t action = 0;
  std::size_t side_action = 0;
  bool greedy = true;
  bool side_greedy = true;
  bool done = false;
  const W reward = W::from_int(1);
  const Unit gamma = agent.learner().params().gamma;  // discount_of(gamma, 1)

  env.reset(rng);
  Agent::Coder::active_tiles(env.observation(), tiles);
  agent.learner().values(tiles, q);
  action = epsilon_greedy.select(env.observation(), q, rng, greedy);
  agent.learner().start(tiles, action, q);
  std::uint32_t step = 0;
  for (; step < MEASURED_STEPS && !done; ++step) {
    measure("sim_step", [&] {
      done = env.step(action);
      chatrl::port::do_not_optimize(done);
    });
    if (done) {
      measure("update_sarsa_terminal", [&] { agent.learner().end(reward); });
      break;
    }
    const auto obs = env.observation();
    measure("tile_coding", [&] {
      Agent::Coder::active_tiles(obs, tiles);
      chatrl::port::do_not_optimize(tiles);
    });
    measure("q_values", [&] {
      agent.learner().values(tiles, q);
      chatrl::port::do_not_optimize(q);
    });
    measure("epsilon_greedy", [&] {
      action = epsilon_greedy.select(obs, q, rng, greedy);
      chatrl::port::do_not_optimize(action);
    });
    measure("ppr_mlp_asked", [&] {
      side_action = mlp_asked.select(obs, q, side_rng, side_greedy);
      chatrl::port::do_not_optimize(side_action);
    });
    measure("ppr_gphat_asked", [&] {
      side_action = gphat_asked.select(obs, q, side_rng, side_greedy);
      chatrl::port::do_not_optimize(side_action);
    });
    measure("ppr_not_asked", [&] {
      side_action = not_asked.select(obs, q, side_rng, side_greedy);
      chatrl::port::do_not_optimize(side_action);
    });
    measure("drop_gphat_decision", [&] {
      drop_alone.learn(reward, gamma, tiles, q);
      side_action = drop_alone.select(obs, tiles, q, side_rng, side_greedy);
      chatrl::port::do_not_optimize(side_action);
    });
    measure("mlp_predict", [&] {
      const auto pred = nm::model.predict(obs);
      chatrl::port::do_not_optimize(pred);
    });
    measure("gphat_predict", [&] {
      const auto pred = gm::model.predict(obs);
      chatrl::port::do_not_optimize(pred);
    });
    measure("update_sarsa", [&] { agent.learner().step(reward, gamma, tiles, action, q, greedy); });
  }
  if (!done) agent.truncate();

  const std::uint32_t agent_steps = measure_agent_steps("agent_step", agent, env);
  const std::uint32_t chat_steps = measure_agent_steps("agent_step_ppr_mlp", chat_agent, env);
  const std::uint32_t drop_steps = measure_agent_steps("agent_step_drop_gphat", drop_agent, env);

  const chatrl::PprCounts& asked = mlp_asked.counts();
  const chatrl::PprCounts& chat = chat_agent.counts();
  chatrl::port::Line{}
      .text("measured_steps ")
      .uint(step)
      .text(" agent_steps ")
      .uint(agent_steps)
      .text(" chat_steps ")
      .uint(chat_steps)
      .text(" weights ")
      .uint(agent.checksum())
      .text(" chat_weights ")
      .uint(chat_agent.checksum())
      .text(" drop_steps ")
      .uint(drop_steps)
      .text(" drop_weights ")
      .uint(drop_agent.checksum())
      .end();
  chatrl::port::Line{}
      .text("mlp_model ")
      .uint(asked.model)
      .text(" gphat_model ")
      .uint(gphat_asked.counts().model)
      .text(" chat_model ")
      .uint(chat.model)
      .text(" drop_alone_prior ")
      .uint(drop_alone.counts().model)
      .text(" drop_agent_prior ")
      .uint(drop_agent.counts().model)
      .end();
  return 0;
}
