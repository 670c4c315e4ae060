// SPDX-License-Identifier: MIT
// Tests for core/include/chatrl/agent.hpp and episode.hpp: the one agent is exactly its parts (coder, learner,
// selector) wired together, for SARSA and Q-learning, with no prior and with PPR; agents on one SharedQ learn one
// table; act() and truncate() learn nothing; gamma^tau; fixed against the Real<double> reference.
#include "chatrl/agent.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "chatrl/confidence/model.hpp"
#include "chatrl/domains/mountain_car/spec.hpp"
#include "chatrl/episode.hpp"
#include "chatrl/host/real.hpp"
#include "chatrl/q_function.hpp"
#include "chatrl/tile_coding.hpp"

namespace mc = chatrl::domains::mountain_car;
using chatrl::Q16_16;
using Unit = chatrl::unit_t<Q16_16>;
using P = chatrl::Probability;
using State = mc::FixedState;

namespace {

template <chatrl::LearnerKind Kind>
struct McSpec {
  using Weight = Q16_16;
  using Coder = chatrl::TileCoder<mc::CmacSpec>;
  static constexpr std::size_t NUM_ACTIONS = mc::NUM_ACTIONS;
  static constexpr chatrl::LearnerKind LEARNER = Kind;
  static constexpr std::size_t TRACE_CAPACITY = 512;
};

/// The same episodes written out by hand with the parts the agent is made of: the reference the agent must equal.
template <chatrl::LearnerKind Kind>
std::uint32_t by_hand(std::uint64_t seed, int episodes, Unit epsilon, chatrl::LearnerParams<Unit> p,
                      std::vector<std::uint32_t>& steps) {
  using Coder = chatrl::TileCoder<mc::CmacSpec>;
  using Learner = chatrl::LinearLearner<Q16_16, mc::NUM_ACTIONS, 4096, Coder::NUM_ACTIVE, 512, Kind>;
  auto learner = std::make_unique<Learner>(p);
  chatrl::Pcg32 rng(seed, 7);
  mc::MountainCar<State> car;
  Coder::Tiles tiles{};
  typename Learner::Values q{};
  for (int e = 0; e < episodes; ++e) {
    car.reset(rng);
    Coder::active_tiles(car.observation(), tiles);
    learner->values(tiles, q);
    bool explored = false;
    std::size_t a = chatrl::epsilon_greedy(q, epsilon, rng, explored);
    learner->start(tiles, a, q);
    while (car.steps() < 2000) {
      if (car.step(a)) {
        learner->end(Q16_16::from_int(-1));
        break;
      }
      Coder::active_tiles(car.observation(), tiles);
      learner->values(tiles, q);
      a = chatrl::epsilon_greedy(q, epsilon, rng, explored);
      // Watkins: the traces survive an action whose value is the maximum, explored or not.
      learner->step(Q16_16::from_int(-1), p.gamma, tiles, a, q, !(q[a] < q[chatrl::lowest_argmax(q)]));
    }
    steps.push_back(car.steps());
  }
  return chatrl::checksum(learner->q().table());
}

template <chatrl::LearnerKind Kind>
std::uint32_t by_agent(std::uint64_t seed, int episodes, Unit epsilon, chatrl::LearnerParams<Unit> p,
                       std::vector<std::uint32_t>& steps) {
  using Agent = chatrl::Agent<McSpec<Kind>>;
  chatrl::Pcg32 rng(seed, 7);
  auto agent = std::make_unique<Agent>(p, chatrl::EpsilonGreedy<Unit>(epsilon), rng);
  mc::MountainCar<State> car;
  for (int e = 0; e < episodes; ++e) {
    car.reset(rng);
    steps.push_back(chatrl::run_episode(car, *agent, 2000).decisions);
  }
  return agent->checksum();
}

}  // namespace

TEST_CASE("agent: SARSA and Q(lambda) agents equal their parts wired by hand, step for step", "[agent]") {
  // gamma < 1 and lambda > 0 so the discount and the traces are exercised; epsilon > 0 so exploration draws.
  const chatrl::LearnerParams<Unit> p{Unit::from_ratio(1, 2), Unit::from_ratio(99, 100), Unit::from_ratio(1, 2),
                                      Unit::from_ratio(1, 100)};
  const Unit eps = Unit::from_ratio(1, 20);
  std::vector<std::uint32_t> hand_s, agent_s, hand_q, agent_q;
  const std::uint32_t hs = by_hand<chatrl::LearnerKind::sarsa>(3, 30, eps, p, hand_s);
  const std::uint32_t as = by_agent<chatrl::LearnerKind::sarsa>(3, 30, eps, p, agent_s);
  const std::uint32_t hq = by_hand<chatrl::LearnerKind::q_learning>(3, 30, eps, p, hand_q);
  const std::uint32_t aq = by_agent<chatrl::LearnerKind::q_learning>(3, 30, eps, p, agent_q);
  CHECK(hand_s == agent_s);
  CHECK(hs == as);
  CHECK(hand_q == agent_q);
  CHECK(hq == aq);
  CHECK(hs != hq);  // the two learners really differ
  // And it learns: the last ten episodes are shorter than the first ten.
  double first = 0, last = 0;
  for (int i = 0; i < 10; ++i) {
    first += agent_s[static_cast<std::size_t>(i)];
    last += agent_s[agent_s.size() - 1 - static_cast<std::size_t>(i)];
  }
  CHECK(last < first);
}

TEST_CASE("agent: PPR with phi = 1 and a confident model plays the model; no model is epsilon-greedy", "[agent]") {
  using Stump = chatrl::confidence::StumpModel<P, 2, 3, 1>;
  // Velocity below 0: reverse, else forward, always confident: the classic energy-pumping controller.
  const Stump pump(Q16_16{}, 0, P::one(), 2, P::one());
  using Agent = chatrl::Agent<mc::AgentSpec<Q16_16>, chatrl::PprSelector<Stump>>;
  chatrl::Pcg32 rng(1, 1);
  auto agent = std::make_unique<Agent>(
      mc::default_params<Q16_16>(),
      chatrl::PprSelector<Stump>({P::one(), P::one(), P::from_ratio(9, 10), 1, P::from_ratio(1, 10)}, pump), rng);
  mc::MountainCar<State> car;
  car.reset(rng);
  const auto out = chatrl::run_episode(car, *agent, 1000);
  CHECK(out.terminal);
  CHECK(out.decisions < 200);  // pumping reaches the goal in about 100-130 steps from [-0.6, -0.4)
  CHECK(agent->counts().model == agent->counts().total());
  CHECK(agent->counts().total() == out.decisions);  // one decision per transition; none after the terminal one
  CHECK(agent->selector().phi() == P::one());

  // Below the threshold the model's action is not taken: a0 (coast) every time.
  const Stump unsure(Q16_16{}, 0, P::from_ratio(1, 2), 2, P::from_ratio(1, 2));
  Agent coast(mc::default_params<Q16_16>(),
              chatrl::PprSelector<Stump>({P::one(), P::one(), P::from_ratio(9, 10), 1, P{}}, unsure), rng);
  car.reset(rng);
  const auto stuck = chatrl::run_episode(car, coast, 300);
  CHECK_FALSE(stuck.terminal);  // coasting never leaves the valley
  CHECK(coast.counts().default_action == coast.counts().total());
}

TEST_CASE("agent: agents on one SharedQ learn one table; alone, one equals an agent on its own table", "[agent]") {
  using Table = chatrl::QFunction<Q16_16, mc::NUM_ACTIONS, 4096>;
  using Shared = chatrl::Agent<mc::AgentSpec<Q16_16>, chatrl::EpsilonGreedy<Unit>, chatrl::SharedQ<Table>>;
  auto table = std::make_unique<Table>();
  chatrl::Pcg32 r1(9, 9), r2(9, 9), r3(9, 9);
  auto a = std::make_unique<Shared>(mc::default_params<Q16_16>(), chatrl::EpsilonGreedy<Unit>({}), r1,
                                    chatrl::SharedQ<Table>(*table));
  auto own = std::make_unique<mc::FixedAgent>(mc::default_params<Q16_16>(), chatrl::EpsilonGreedy<Unit>({}), r2);
  mc::MountainCar<State> c1, c2;
  for (int e = 0; e < 5; ++e) {
    c1.reset(r1);
    c2.reset(r2);
    CHECK(chatrl::run_episode(c1, *a, 3000).decisions == chatrl::run_episode(c2, *own, 3000).decisions);
  }
  CHECK(a->checksum() == own->checksum());
  CHECK(chatrl::checksum(table->table()) == own->checksum());  // the agent wrote into the shared table
  // A second agent on the same table starts from what the first learned.
  auto b = std::make_unique<Shared>(mc::default_params<Q16_16>(), chatrl::EpsilonGreedy<Unit>({}), r3,
                                    chatrl::SharedQ<Table>(*table));
  CHECK(b->checksum() == a->checksum());
  const std::uint32_t before = a->checksum();
  mc::MountainCar<State> c3;
  c3.reset(r3);
  static_cast<void>(chatrl::run_episode(c3, *b, 3000));
  CHECK(a->checksum() != before);  // b's updates are a's too
}

TEST_CASE("agent: Q(lambda) keeps its traces after a model's action that is also greedy, cuts them otherwise",
          "[agent]") {
  using Stump = chatrl::confidence::StumpModel<P, 2, 3, 1>;
  using Agent = chatrl::Agent<McSpec<chatrl::LearnerKind::q_learning>, chatrl::PprSelector<Stump>>;
  const chatrl::LearnerParams<Unit> p{Unit::from_ratio(1, 2), Unit::one(), Unit::from_ratio(9, 10),
                                      Unit::from_ratio(1, 100)};
  const Stump reverse(Q16_16::from_int(100), 0, P::one(), 0, P::one());  // always action 0, always confident
  const std::array<State, 2> a_state = {State::from_int(-1), State{}};
  const std::array<State, 2> b_state = {State::from_ratio(2, 10), State::from_ratio(5, 100)};  // no tile shared
  auto traces_after_b = [&](bool zero_worse_at_b) {
    chatrl::Pcg32 rng(2, 2);
    auto agent = std::make_unique<Agent>(
        p, chatrl::PprSelector<Stump>({P::one(), P::one(), P::from_ratio(1, 2), 1, P{}}, reverse), rng);
    if (zero_worse_at_b) {  // Q(b, 0) = -8 < Q(b, 1) = 0: the model's action is not greedy there
      Agent::Tiles t{};
      Agent::Coder::active_tiles(b_state, t);
      for (auto i : t) agent->learner().q().set(0, i, Q16_16::from_int(-1));
    }
    CHECK(agent->start(a_state) == 0);
    CHECK(agent->step(Q16_16{}, 1, b_state) == 0);  // reward 0 from Q 0: the update moves no weight
    CHECK(agent->counts().model == 2);
    return agent->learner().traces().size();
  };
  CHECK(traces_after_b(false) == 16);  // all Q equal: action 0 is an argmax, a's 8 traces decay and stay
  CHECK(traces_after_b(true) == 8);    // not greedy: Watkins cuts a's, only b's 8 remain
}

TEST_CASE("agent: an SMDP step of tau primitive steps discounts by gamma^tau, as the learner given it", "[agent]") {
  const chatrl::LearnerParams<Unit> p{Unit::from_ratio(1, 2), Unit::from_ratio(9, 10), Unit{}, Unit::from_ratio(1, 100)};
  using Learner = mc::FixedAgent::Learner;
  chatrl::Pcg32 rng(3, 3);
  auto agent = std::make_unique<mc::FixedAgent>(p, chatrl::EpsilonGreedy<Unit>({}), rng);
  auto learner = std::make_unique<Learner>(p);
  mc::MountainCar<State> car;
  car.place(State::from_ratio(-1, 2), State{});
  mc::FixedAgent::Tiles tiles{};
  Learner::Values q{};
  const std::size_t a0 = agent->start(car.observation());
  mc::FixedAgent::Coder::active_tiles(car.observation(), tiles);
  learner->values(tiles, q);
  learner->start(tiles, a0, q);
  for (int i = 0; i < 3; ++i) car.step(a0);  // one decision lasting 3 steps, return 2.71 (any value will do)
  const Q16_16 ret = Q16_16::from_ratio(271, 100);
  const std::size_t a1 = agent->step(ret, 3, car.observation());
  mc::FixedAgent::Coder::active_tiles(car.observation(), tiles);
  learner->values(tiles, q);
  learner->step(ret, chatrl::mul<Unit>(chatrl::mul<Unit>(p.gamma, p.gamma), p.gamma), tiles, a1, q);
  car.step(a1);
  agent->end(Q16_16::from_int(5));  // a terminal value makes Q(s', a') matter in the next update
  learner->end(Q16_16::from_int(5));
  CHECK(agent->checksum() == chatrl::checksum(learner->q().table()));
  CHECK(agent->checksum() != chatrl::checksum(mc::FixedAgent::Learner(p).q().table()));
}

TEST_CASE("agent: act() and truncate() learn nothing; greedy_action breaks ties low", "[agent]") {
  chatrl::Pcg32 rng(4, 4);
  auto agent = std::make_unique<mc::FixedAgent>(mc::default_params<Q16_16>(), chatrl::EpsilonGreedy<Unit>({}), rng);
  mc::MountainCar<State> car;
  car.reset(rng);
  CHECK(agent->greedy_action(car.observation()) == 0);  // all Q are 0: the lowest action
  const std::uint32_t zero = agent->checksum();
  for (int i = 0; i < 50; ++i) car.step(agent->act(car.observation()));
  CHECK(agent->checksum() == zero);
  car.reset(rng);
  static_cast<void>(agent->start(car.observation()));
  car.step(1);
  static_cast<void>(agent->step(Q16_16::from_int(-1), 1, car.observation()));  // moves the first state's weights
  const std::uint32_t one = agent->checksum();
  CHECK(one != zero);
  // A cut episode gets no terminal update; end() would give one (-1 - Q(s, a) on the last state's weights).
  auto twin = std::make_unique<mc::FixedAgent>(*agent);
  agent->truncate();
  twin->end(Q16_16::from_int(-1));
  CHECK(agent->checksum() == one);
  CHECK(twin->checksum() != one);
}

TEST_CASE("agent: gamma^tau by squaring, exact at gamma = 1 and tau = 1", "[agent]") {
  CHECK(chatrl::discount_of(Unit::one(), 37) == Unit::one());
  CHECK(chatrl::discount_of(Unit::from_ratio(9, 10), 1) == Unit::from_ratio(9, 10));
  CHECK(chatrl::discount_of(Unit::from_ratio(9, 10), 0) == Unit::one());
  for (std::uint32_t tau : {2U, 3U, 7U, 30U, 100U}) {
    const double exact = std::pow(0.99, tau);
    CHECK(std::abs(chatrl::discount_of(Unit::from_ratio(99, 100), tau).to_double() - exact) < 1e-8);
    CHECK(std::abs(chatrl::discount_of(chatrl::RealD::from_double(0.99), tau).value() - exact) < 1e-12);
  }
}

TEST_CASE("agent: the fixed agent learns Mountain Car within 5 % of the Real<double> agent", "[agent]") {
  double fixed_total = 0, real_total = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    chatrl::Pcg32 rf(seed, 0), rr(seed, 0);
    auto f = std::make_unique<mc::Agent<Q16_16>>(mc::default_params<Q16_16>(), chatrl::EpsilonGreedy<Unit>({}), rf);
    auto r = std::make_unique<mc::Agent<chatrl::RealD>>(mc::default_params<chatrl::RealD>(),
                                                        chatrl::EpsilonGreedy<chatrl::RealD>({}), rr);
    mc::MountainCar<State> cf;
    mc::MountainCar<chatrl::RealD> cr;
    for (int e = 0; e < 150; ++e) {
      cf.reset(rf);
      cr.reset(rr);
      fixed_total += chatrl::run_episode(cf, *f, mc::MAX_EPISODE_STEPS).decisions;
      real_total += chatrl::run_episode(cr, *r, mc::MAX_EPISODE_STEPS).decisions;
    }
  }
  CAPTURE(fixed_total, real_total);
  CHECK(std::abs(fixed_total - real_total) / real_total < 0.05);
}
