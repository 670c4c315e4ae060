// SPDX-License-Identifier: MIT
// mountain_car_bench.cpp: the cost of one agent call, measured by bench/mcu/insn-count.sh. After WARMUP_EPISODES
// of learning (so weights and traces are realistic) it plays one episode call by call, wrapping each call in
// chatrl_bench_begin()/chatrl_bench_end() and printing "bench <label>" before it: tile coding, action selection
// (Q values + epsilon-greedy, and PPR with a one-split confidence model), the simulator step, and the SARSA
// update. The printed lines are integers and labels only, so ctest also diffs host and MCU output.
#include <chatrl/checksum.hpp>
#include <chatrl/confidence/model.hpp>
#include <chatrl/domains/mountain_car/spec.hpp>
#include <chatrl/fixed.hpp>
#include <chatrl/port/io.hpp>
#include <chatrl/ppr.hpp>
#include <chatrl/rng.hpp>

#include <cstdint>

namespace {

using chatrl::port::measure;  // one counting window per call, announced by "bench <label>"

namespace mc = chatrl::domains::mountain_car;
using Agent = mc::FixedAgent;
using State = chatrl::Fixed<std::int32_t, 24>;  // FixedAgent's state scalar
using Unit = Agent::Unit;
using Weight = chatrl::Q16_16;
using Stump = chatrl::confidence::StumpModel<chatrl::Probability, mc::NUM_FEATURES, mc::NUM_ACTIONS, 1>;

constexpr std::uint64_t SEED = 20170519;
constexpr std::uint32_t WARMUP_EPISODES = 20;
constexpr std::uint32_t MEASURED_STEPS = 64;
constexpr std::uint32_t CALIBRATION_WINDOWS = 4;

chatrl::Pcg32 rng(SEED);  // the starts and the agent's choices, as in the demo
Agent agent(mc::default_params<Weight>(), chatrl::EpsilonGreedy<Unit>({}), rng);  // static storage, as in the demo

}  // namespace

int main() {
  for (std::uint32_t i = 0; i < CALIBRATION_WINDOWS; ++i) measure("empty", [] {});

  mc::MountainCar<State> car;
  for (std::uint32_t episode = 0; episode < WARMUP_EPISODES; ++episode) {
    car.reset(rng);
    static_cast<void>(chatrl::run_episode(car, agent, mc::MAX_EPISODE_STEPS));
  }

  // Velocity below zero: reverse, else forward, 90 % confident; PPR asks it half the time.
  const Stump model(Weight{}, 0, chatrl::Probability::from_ratio(9, 10), 2, chatrl::Probability::from_ratio(9, 10));
  chatrl::Ppr<chatrl::Probability, chatrl::Probability> ppr({chatrl::Probability::from_ratio(1, 2),
                                                              chatrl::Probability::from_ratio(999, 1000),
                                                              chatrl::Probability::from_ratio(8, 10), 1,
                                                              chatrl::Probability{}});
  chatrl::Pcg32 ppr_rng(SEED + 1);  // its own stream, so PPR calls do not change the episode

  Agent::Coder::Tiles tiles{};
  Agent::Learner::Values q{};
  std::size_t action = 0;
  std::size_t ppr_action = 0;
  bool explored = false;
  bool done = false;
  const Weight reward = Weight::from_int(-1);

  car.reset(rng);
  measure("tile_coding", [&] {
    Agent::Coder::active_tiles(car.observation(), tiles);
    chatrl::port::do_not_optimize(tiles);
  });
  measure("act_epsilon_greedy", [&] {
    agent.learner().values(tiles, q);
    action = chatrl::epsilon_greedy(q, Unit{}, rng, explored);
    chatrl::port::do_not_optimize(action);
  });
  measure("update_sarsa_start", [&] { agent.learner().start(tiles, action); });
  std::uint32_t step = 0;
  for (; step < MEASURED_STEPS && !done; ++step) {
    measure("sim_step", [&] {
      done = car.step(action);
      chatrl::port::do_not_optimize(done);
    });
    if (done) {
      measure("update_sarsa_terminal", [&] { agent.learner().end(reward); });
      break;
    }
    measure("tile_coding", [&] {
      Agent::Coder::active_tiles(car.observation(), tiles);
      chatrl::port::do_not_optimize(tiles);
    });
    measure("act_epsilon_greedy", [&] {
      agent.learner().values(tiles, q);
      action = chatrl::epsilon_greedy(q, Unit{}, rng, explored);
      chatrl::port::do_not_optimize(action);
    });
    measure("act_ppr_stump", [&] {
      chatrl::PprBranch branch{};
      agent.learner().values(tiles, q);
      ppr_action = ppr.select(model, car.observation(), q, ppr_rng, branch);
      chatrl::port::do_not_optimize(ppr_action);
    });
    measure("update_sarsa", [&] { agent.learner().step(reward, Unit::one(), tiles, action); });
  }

  const chatrl::PprCounts& counts = ppr.counts();
  chatrl::port::Line{}
      .text("measured_steps ")
      .uint(step)
      .text(" weights ")
      .uint(chatrl::checksum(agent.learner().q().table()))
      .text(" ppr_model ")
      .uint(counts.model)
      .text(" ppr_exploit ")
      .uint(counts.exploit)
      .end();
  return 0;
}
