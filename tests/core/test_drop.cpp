// SPDX-License-Identifier: MIT
// Tests for core/include/chatrl/drop.hpp: DRoP's online confidence as the agent's selector. The TD update of the
// source that acted (raw and confidence-weighted rewards, both bootstraps) checked number for number; the hard
// decision follows an untried prior, drops a prior that loses and keeps one that wins; the soft decision's
// probabilities are the tanh rule's; Cartpole with a one-split prior, fixed against the Real<double> reference.
#include "chatrl/drop.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>

#include "chatrl/agent.hpp"
#include "chatrl/confidence/model.hpp"
#include "chatrl/domains/cartpole/cartpole.hpp"
#include "chatrl/domains/cartpole/spec.hpp"
#include "chatrl/episode.hpp"
#include "chatrl/host/real.hpp"

namespace cp = chatrl::domains::cartpole;
using chatrl::Q16_16;
using chatrl::RealD;

namespace {

/// States are small integers, one tile each (the tile is the state).
template <std::size_t Memory>
struct IdCoder {
  static constexpr std::size_t NUM_ACTIVE = 1;
  static constexpr std::size_t MEMORY = Memory;
  using Tiles = std::array<std::uint32_t, 1>;
  static constexpr void active_tiles(const std::array<Q16_16, 1>& s, Tiles& out) noexcept {
    out[0] = static_cast<std::uint32_t>(s[0].to_int());
  }
};

template <class W>
struct ToySpec {
  using Weight = W;
  using Coder = IdCoder<4>;
  static constexpr std::size_t NUM_ACTIONS = 2;
  static constexpr chatrl::LearnerKind LEARNER = chatrl::LearnerKind::sarsa;
  static constexpr std::size_t TRACE_CAPACITY = 4;
};

using Obs = std::array<Q16_16, 1>;
/// A prior that recommends `action` everywhere with confidence `conf`.
using Stump = chatrl::confidence::StumpModel<chatrl::Probability, 1, 2, 0>;
Stump always(std::size_t action, double conf) {
  const auto c = chatrl::Probability::from_double(conf);
  return Stump(Q16_16::from_int(1000), action, c, action, c);
}

template <class W>
using ToyTable = chatrl::DropTable<W, 2, 4>;
template <class W>
using ToyDrop = chatrl::DropSelector<Stump, 1, ToyTable<W>, 1>;
template <class W>
using ToyAgent = chatrl::Agent<ToySpec<W>, ToyDrop<W>>;

template <class W>
chatrl::LearnerParams<chatrl::unit_t<W>> toy_params() {
  using U = chatrl::unit_t<W>;
  return {U::from_ratio(1, 2), U::from_ratio(9, 10), U::from_int(0), U::from_ratio(1, 100)};
}

template <class W>
chatrl::DropParams<chatrl::unit_t<W>> drop_params(chatrl::DropRule rule, chatrl::DropUpdate update, double epsilon,
                                                  chatrl::DropBootstrap boot = chatrl::DropBootstrap::best_source,
                                                  chatrl::DropOwn own = chatrl::DropOwn::learned) {
  using U = chatrl::unit_t<W>;
  return {rule, update, U::from_ratio(1, 2), U::from_double(epsilon), boot, own, U::from_double(epsilon)};
}

/// One-step episodes in state 0: action 1 pays +1, action 0 pays -1. The mean reward.
template <class W>
double bandit(ToyAgent<W>& agent, int episodes) {
  int total = 0;
  for (int e = 0; e < episodes; ++e) {
    const std::size_t a = agent.start(Obs{Q16_16::from_int(0)});
    total += a == 1 ? 1 : -1;
    agent.end(W::from_int(a == 1 ? 1 : -1));
  }
  return total / static_cast<double>(episodes);
}

}  // namespace

TEST_CASE("drop: tanh_unit is Lambert's fraction, within 4e-4 of tanh on [-1, 1], in fixed and double", "[drop]") {
  for (int i = -100; i <= 100; ++i) {
    const double x = i / 100.0;
    const double want = std::tanh(x);
    CHECK(chatrl::tanh_unit(RealD::from_double(x)).value() == Approx(x * (15 + x * x) / (15 + 6 * x * x)).margin(1e-15));
    CHECK(std::abs(chatrl::tanh_unit(RealD::from_double(x)).value() - want) < 4e-4);
    CHECK(std::abs(chatrl::tanh_unit(Q16_16::from_double(x)).to_double() - want) < 4e-4 + 1e-4);
  }
  CHECK(chatrl::tanh_unit(Q16_16{}) == Q16_16{});
}

TEST_CASE("drop: the acting source's confidence moves by beta times its TD error, terminal and bootstrapped", "[drop]") {
  using W = RealD;
  const Stump prior = always(1, 0.5);
  for (const auto update : {chatrl::DropUpdate::raw, chatrl::DropUpdate::confidence_weighted}) {
    auto table = std::make_unique<ToyTable<W>>();
    chatrl::Pcg32 rng(1, 2);
    ToyAgent<W> agent(toy_params<W>(), ToyDrop<W>(drop_params<W>(chatrl::DropRule::hard, update, 0.0), {&prior}, *table),
                      rng);
    // State 0 -> state 1 -> terminal, reward 2 then 4, discount 0.9. Every C is 0: the prior acts (ties to it).
    CHECK(agent.start(Obs{Q16_16::from_int(0)}) == 1);
    CHECK(agent.step(W::from_double(2.0), 1, Obs{Q16_16::from_int(1)}) == 1);
    const double c = update == chatrl::DropUpdate::raw ? 1.0 : 0.5;  // DCU scales the reward by the prior's 0.5
    // C_P(0) = 0 + 0.5 (c 2 + 0.9 max(C_P(1), C_Q(1)) - 0) with C(1) = 0.
    CHECK(table->weights[0][0].value() == Approx(0.5 * c * 2).margin(1e-12));
    agent.end(W::from_double(4.0));
    CHECK(table->weights[0][1].value() == Approx(0.5 * c * 4).margin(1e-12));  // terminal: the target is c r
    CHECK(table->weights[1][0].value() == 0.0);  // the agent's own source never acted
    CHECK(agent.selector().acted()[0] == 2);
    CHECK(agent.counts().model == 2);
  }
  // Bootstrap on the acting source's own value (same_source) or on the best source (best_source).
  for (const auto boot : {chatrl::DropBootstrap::best_source, chatrl::DropBootstrap::same_source}) {
    auto table = std::make_unique<ToyTable<W>>();
    table->weights[1][1] = W::from_double(10.0);  // C_Q(1) = 10, C_P(1) = 0
    table->weights[0][0] = W::from_double(20.0);  // so the prior acts in state 0
    chatrl::Pcg32 rng(1, 2);
    ToyAgent<W> agent(toy_params<W>(),
                      ToyDrop<W>(drop_params<W>(chatrl::DropRule::hard, chatrl::DropUpdate::raw, 0.0, boot), {&prior},
                                 *table),
                      rng);
    agent.start(Obs{Q16_16::from_int(0)});
    agent.step(W::from_double(1.0), 2, Obs{Q16_16::from_int(1)});  // tau = 2: gamma^2 = 0.81
    const double b = boot == chatrl::DropBootstrap::best_source ? 10.0 : 0.0;
    CHECK(table->weights[0][0].value() == Approx(20 + 0.5 * (1 + 0.81 * b - 20)).margin(1e-12));
  }
}

TEST_CASE("drop: the hard decision drops a prior that loses and keeps one that wins", "[drop]") {
  using W = Q16_16;
  {
    const Stump bad = always(0, 0.9);  // recommends the -1 action
    auto table = std::make_unique<ToyTable<W>>();
    chatrl::Pcg32 rng(3, 4);
    ToyAgent<W> agent(toy_params<W>(),
                      ToyDrop<W>(drop_params<W>(chatrl::DropRule::hard, chatrl::DropUpdate::raw, 0.05), {&bad}, *table),
                      rng);
    bandit(agent, 1);
    CHECK(agent.selector().acted()[0] == 1);  // an untried state follows the prior
    bandit(agent, 499);
    // After one -1 the prior's C is below the agent's: the agent acts, learns that action 1 pays, and keeps it;
    // the prior acts again only when a random source (epsilon 0.05, one of two) is drawn, and the agent's own
    // exploration takes the -1 action on half of its epsilon: a mean reward of about 1 - 2 (0.025 + 0.025 / 2).
    CHECK(bandit(agent, 1000) > 0.85);
    const auto& acted = agent.selector().acted();
    CHECK(acted[1] > 1400);
    CHECK(acted[0] < 60);
    CHECK(table->weights[0][0].to_double() < -0.9);
    CHECK(agent.greedy_action(Obs{Q16_16::from_int(0)}) == 1);
  }
  {
    const Stump good = always(1, 0.9);
    auto table = std::make_unique<ToyTable<W>>();
    chatrl::Pcg32 rng(3, 4);
    ToyAgent<W> agent(toy_params<W>(),
                      ToyDrop<W>(drop_params<W>(chatrl::DropRule::hard, chatrl::DropUpdate::raw, 0.05), {&good},
                                 *table),
                      rng);
    bandit(agent, 2000);
    const auto& acted = agent.selector().acted();
    // The agent's own source acts only on the epsilon / 2 of decisions that draw it at random (about 50 of 2000).
    CHECK(acted[1] > 20);
    CHECK(acted[1] < 100);
    CHECK(table->weights[0][0].to_double() == Approx(1.0).margin(0.01));
  }
}

namespace {
/// An Ask hook that answers `action` while its budget lasts, keeping the confidences it was shown.
struct CountingAsk {
  std::size_t action = 1;
  int budget = 0;
  int calls = 0;
  double last_c0 = -1;
  template <class Values>
  bool answer(const Obs&, const Values& c, std::size_t& a) {
    ++calls;
    last_c0 = c[0].to_double();
    if (budget == 0) return false;
    --budget;
    a = action;
    return true;
  }
};
}  // namespace

TEST_CASE("drop: an Ask hook's answers are executed and credited to the first prior, then the rule takes over",
          "[drop]") {
  using W = Q16_16;
  using AskDrop = chatrl::DropSelector<Stump, 1, ToyTable<W>, 1, chatrl::Probability, CountingAsk>;
  using AskAgent = chatrl::Agent<ToySpec<W>, AskDrop>;
  const Stump bad = always(0, 0.9);  // the model says the -1 action; the demonstrator asked says +1
  auto table = std::make_unique<ToyTable<W>>();
  CountingAsk ask;
  ask.budget = 5;
  chatrl::Pcg32 rng(3, 4);
  AskAgent agent(toy_params<W>(),
                 AskDrop(drop_params<W>(chatrl::DropRule::hard, chatrl::DropUpdate::raw, 0.0), {&bad}, *table, &ask),
                 rng);
  int total = 0;
  for (int e = 0; e < 5; ++e) {
    const std::size_t a = agent.start(Obs{Q16_16::from_int(0)});
    CHECK(a == 1);  // the asked answer, not the model's action 0
    total += 1;
    agent.end(W::from_int(1));
  }
  CHECK(total == 5);
  CHECK(agent.selector().asked() == 5);
  CHECK(agent.selector().acted()[0] == 5);  // credited to the prior
  CHECK(agent.counts().model == 5);
  // C_0(0) after five +1 terminal updates at beta 1/2: 1 - 2^-5.
  CHECK(table->weights[0][0].to_double() == Approx(1 - 1.0 / 32).margin(1e-4));
  CHECK(ask.last_c0 == Approx(1 - 1.0 / 16).margin(1e-4));  // the hook saw the confidences before the update
  // Budget spent: the hard rule follows the prior (C_0 > C_1 = 0), whose model says 0.
  CHECK(agent.start(Obs{Q16_16::from_int(0)}) == 0);
  CHECK(ask.calls == 6);
  CHECK(agent.selector().asked() == 5);
  agent.end(W::from_int(-1));
  // The same selector without a hook (nullptr) never asks.
  auto table2 = std::make_unique<ToyTable<W>>();
  chatrl::Pcg32 rng2(3, 4);
  AskAgent silent(toy_params<W>(),
                  AskDrop(drop_params<W>(chatrl::DropRule::hard, chatrl::DropUpdate::raw, 0.0), {&bad}, *table2),
                  rng2);
  CHECK(silent.start(Obs{Q16_16::from_int(0)}) == 0);
  CHECK(silent.selector().asked() == 0);
}

TEST_CASE("drop: an optimistic start sets every confidence and makes the hard rule try each source", "[drop]") {
  using W = Q16_16;
  const Stump good = always(1, 0.9);  // +1 every time
  auto table = std::make_unique<ToyTable<W>>();
  chatrl::drop_optimistic_start<1>(*table, W::from_int(2));
  for (const auto& row : table->weights)
    for (const auto& v : row) CHECK(v == W::from_int(2));
  chatrl::Pcg32 rng(3, 4);
  ToyAgent<W> agent(toy_params<W>(),
                    ToyDrop<W>(drop_params<W>(chatrl::DropRule::hard, chatrl::DropUpdate::raw, 0.0), {&good}, *table),
                    rng);
  bandit(agent, 1);  // a tie at 2: the prior acts, earns 1, and its C falls to 2 + (1 - 2) / 2 = 1.5
  CHECK(table->weights[0][0].to_double() == Approx(1.5).margin(1e-4));
  CHECK(agent.selector().acted()[1] == 0);
  bandit(agent, 1);  // the agent's own source, still at 2, is tried: with no explore a zero start never would
  CHECK(agent.selector().acted()[1] == 1);
  // With a 4-tile state the weights are c0 / 4 each, so the state's confidence is c0.
  chatrl::DropTable<W, 2, 8> wide;
  chatrl::drop_optimistic_start<4>(wide, W::from_int(3));
  CHECK(wide.weights[1][5].to_double() == Approx(0.75).margin(1e-9));
}

TEST_CASE("drop: with DropOwn::q_value the agent's confidence is max_a Q(s, a), trained whoever acted", "[drop]") {
  using W = Q16_16;
  const Stump bad = always(0, 0.9);
  auto table = std::make_unique<ToyTable<W>>();
  chatrl::Pcg32 rng(3, 4);
  ToyAgent<W> agent(toy_params<W>(),
                    ToyDrop<W>(drop_params<W>(chatrl::DropRule::hard, chatrl::DropUpdate::raw, 0.05,
                                              chatrl::DropBootstrap::same_source, chatrl::DropOwn::q_value),
                               {&bad}, *table),
                    rng);
  bandit(agent, 1);
  // The prior acted (every value 0, ties to it) and lost: C_P = -0.5, and the learner's Q(0, 0) = -0.5 too, so
  // max_a Q = Q(0, 1) = 0 > C_P: the agent acts from now on, and its action 1 pays.
  CHECK(table->weights[0][0].to_double() == Approx(-0.5).margin(1e-4));
  CHECK(agent.learner().q().value(std::array<std::uint32_t, 1>{0}, 0).to_double() == Approx(-0.5).margin(1e-4));
  CHECK(bandit(agent, 1000) > 0.85);
  CHECK(agent.selector().acted()[1] > 950);
  CHECK(table->weights[1][0] == W{});  // the agent's own row is not used
}

TEST_CASE("drop: the soft decision draws a source with probability (tanh(C / m) + 1) / sum", "[drop]") {
  using W = Q16_16;
  const Stump prior = always(1, 0.9);
  // (C_P, C_Q) = (1, 0): P_P = (t(1) + 1) / (t(1) + 2) = 0.6379 with t(1) = 16 / 21; (-1, -2): 0.6930.
  for (const auto& [cp_value, cq_value, want] : {std::array<double, 3>{1, 0, (16.0 / 21 + 1) / (16.0 / 21 + 2)},
                                                 std::array<double, 3>{-1, -2, 0.6930}, std::array<double, 3>{5, 5, 0.5}}) {
    auto table = std::make_unique<ToyTable<W>>();
    table->weights[0][0] = W::from_double(cp_value);
    table->weights[1][0] = W::from_double(cq_value);
    chatrl::Pcg32 rng(5, 6);
    ToyDrop<W> drop(drop_params<W>(chatrl::DropRule::soft, chatrl::DropUpdate::raw, 0.0), {&prior}, *table);
    const std::array<W, 2> q{};
    int prior_count = 0;
    constexpr int N = 40000;
    for (int i = 0; i < N; ++i) {
      bool greedy = false;
      drop.select(Obs{Q16_16::from_int(0)}, {0}, q, rng, greedy);
      drop.end_episode();  // nothing learned: the table stays put
    }
    prior_count = static_cast<int>(drop.acted()[0]);
    CHECK(prior_count / static_cast<double>(N) == Approx(want).margin(0.008));
  }
}

namespace {

/// Cartpole with a one-split prior (push toward the pole's angular velocity: theta_dot < 0 pushes left).
template <class W, class S>
double cartpole_drop(std::uint64_t seed, int episodes, chatrl::DropRule rule) {
  using Spec = cp::AgentSpec<W>;
  using Table = chatrl::DropTable<W, 2, cp::CmacSpec::MEMORY>;
  using Prior = chatrl::confidence::StumpModel<chatrl::Probability, 4, 2, 3>;
  using Sel = chatrl::DropSelector<Prior, 1, Table, Spec::Coder::NUM_ACTIVE>;
  using U = chatrl::unit_t<W>;
  const auto half = chatrl::Probability::from_ratio(9, 10);
  const Prior prior(Q16_16{}, 0, half, 1, half);
  auto table = std::make_unique<Table>();
  chatrl::Pcg32 rng(seed, cp::STREAM);
  const chatrl::DropParams<U> dp{rule, chatrl::DropUpdate::raw, U::from_ratio(1, 10), cp::default_epsilon<W>(),
                                 chatrl::DropBootstrap::best_source, chatrl::DropOwn::learned, cp::default_epsilon<W>()};
  auto agent = std::make_unique<chatrl::Agent<Spec, Sel>>(cp::default_params<W>(), Sel(dp, {&prior}, *table), rng);
  cp::CartPole<S> env;
  double total = 0;
  for (int e = 0; e < episodes; ++e) {
    env.reset(rng);
    total += chatrl::run_episode(env, *agent, cp::MAX_EPISODE_STEPS).decisions;
  }
  return total;
}

}  // namespace

TEST_CASE("drop: Cartpole with DRoP, fixed within 5 % of the Real<double> reference", "[drop]") {
  for (const auto rule : {chatrl::DropRule::hard, chatrl::DropRule::soft}) {
    // Over 16 seeds (one trajectory diverges from the other within a few episodes: the means are what agree;
    // measured: hard 0.997, soft 0.982 of the reference).
    double fixed = 0, real = 0;
    for (std::uint64_t seed = 1; seed <= 16; ++seed) {
      fixed += cartpole_drop<Q16_16, cp::State>(seed, 150, rule);
      real += cartpole_drop<RealD, RealD>(seed, 150, rule);
    }
    INFO("fixed " << fixed << " double " << real);
    CHECK(std::abs(fixed - real) / real < 0.05);
    CHECK(fixed > 16 * 150 * 100.0);  // far above a random cart's ~22 steps
  }
}
