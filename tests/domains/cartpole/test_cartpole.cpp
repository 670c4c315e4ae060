// SPDX-License-Identifier: MIT
// Tests for domains/include/chatrl/domains/cartpole: CartPole-v1's dynamics (one Euler step against values
// computed by hand from gym's cartpole.py equations, the failure thresholds, the 500-step cap as a truncation),
// the Q8.24 simulator against the Real<double> reference, the two demonstrators, and the no-prior chatrl::Agent
// (it learns, and the same seed gives the same weights).
#include "chatrl/domains/cartpole/cartpole.hpp"
#include "chatrl/domains/cartpole/demonstrators.hpp"
#include "chatrl/domains/cartpole/spec.hpp"
#include "chatrl/episode.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "chatrl/host/real.hpp"

namespace cp = chatrl::domains::cartpole;
using chatrl::RealD;
using Fx = cp::State;

namespace {

template <class S>
std::array<S, 4> state_of(double x, double x_dot, double theta, double theta_dot) {
  return {S::from_double(x), S::from_double(x_dot), S::from_double(theta), S::from_double(theta_dot)};
}

template <class S>
std::array<double, 4> doubles(const std::array<S, 4>& s) {
  return {s[0].to_double(), s[1].to_double(), s[2].to_double(), s[3].to_double()};
}

/// An environment that ignores the agent and follows the PD controller: episodes as long as the cap allows.
struct PdDriven {
  cp::CartPole<Fx> env;
  cp::LinearController<Fx> pd{cp::Demonstrator::pd};
  chatrl::Pcg32* rng;
  cp::CartPole<Fx>::Observation observation() const noexcept { return env.observation(); }
  chatrl::Transition<std::int32_t> transition(std::size_t) noexcept {
    return env.transition(pd.act(env.observation(), *rng));
  }
};

struct LearnResult {
  std::vector<std::uint32_t> steps;
  std::uint32_t checksum;
};

LearnResult learn(std::uint64_t seed, int episodes) {
  chatrl::Pcg32 rng(seed, cp::STREAM);
  auto agent = std::make_unique<cp::FixedAgent>(cp::make_agent<chatrl::Q16_16>(rng));
  cp::CartPole<Fx> env;
  LearnResult r{{}, 0};
  for (int e = 0; e < episodes; ++e) {
    env.reset(rng);
    chatrl::run_episode(env, *agent, cp::MAX_EPISODE_STEPS);
    r.steps.push_back(env.steps());
  }
  r.checksum = agent->checksum();
  return r;
}

double mean_of(const std::vector<std::uint32_t>& v, std::size_t first, std::size_t last) {
  double sum = 0;
  for (std::size_t i = first; i < last; ++i) sum += v[i];
  return sum / static_cast<double>(last - first);
}

}  // namespace

TEST_CASE("cartpole: one Euler step matches CartPole-v1's equations, computed by hand", "[cartpole]") {
  // From (x, x_dot, theta, theta_dot) = (0.1, -0.2, 0.05, 0.3), gym's cartpole.py gives (double, Python 3):
  //   push right: temp 9.091113551147014, thetaacc -13.825207424073673, xacc 9.718746710911015
  //   push left:  temp -9.090704630671166, thetaacc 15.401165680307574, xacc -9.78988273219813
  // and the Euler update x += tau x_dot, x_dot += tau xacc, theta += tau theta_dot, theta_dot += tau thetaacc.
  const int action = GENERATE(0, 1);
  CAPTURE(action);
  const std::array<double, 4> expected = action == 1
      ? std::array<double, 4>{0.096, -0.005625065781779709, 0.056, 0.02349585151852651}
      : std::array<double, 4>{0.096, -0.3957976546439626, 0.056, 0.6080233136061515};
  cp::CartPole<RealD> ref;
  ref.place(state_of<RealD>(0.1, -0.2, 0.05, 0.3));
  CHECK_FALSE(ref.step(static_cast<std::size_t>(action)));
  cp::CartPole<Fx> fx;
  fx.place(state_of<Fx>(0.1, -0.2, 0.05, 0.3));
  CHECK_FALSE(fx.step(static_cast<std::size_t>(action)));
  const auto r = doubles(ref.observation()), f = doubles(fx.observation());
  for (std::size_t i = 0; i < 4; ++i) {
    CAPTURE(i, r[i], f[i], expected[i]);
    CHECK(std::abs(r[i] - expected[i]) < 1e-12);  // the same double operations, up to association
    // Q8.24: the start state rounds by 3e-8, sin / cos are within 1 LSB and each of the ~12 operations
    // rounds by half an LSB (6e-8): tau (0.02) scales the accelerations' error (~1e-6) to below 1e-7.
    CHECK(std::abs(f[i] - expected[i]) < 2e-7);
  }
  CHECK(ref.steps() == 1);
}

TEST_CASE("cartpole: failure is |theta| > 12 degrees or |x| > 2.4 m, strictly", "[cartpole]") {
  // With zero velocities one step leaves x and theta where they are (x += tau x_dot uses the old x_dot).
  const double limit = 12 * 2 * M_PI / 360;
  struct Case {
    double x, theta;
    bool fails;
  };
  const Case cases[] = {{0, limit - 1e-6, false}, {0, limit + 1e-6, true},   {0, -limit + 1e-6, false},
                        {0, -limit - 1e-6, true}, {2.4 - 1e-6, 0, false},    {2.4 + 1e-6, 0, true},
                        {-2.4 + 1e-6, 0, false},  {-2.4 - 1e-6, 0, true},    {0, 0, false}};
  for (const auto& c : cases) {
    CAPTURE(c.x, c.theta, c.fails);
    cp::CartPole<RealD> ref;
    ref.place(state_of<RealD>(c.x, 0, c.theta, 0));
    CHECK(ref.step(0) == c.fails);
    cp::CartPole<Fx> fx;
    fx.place(state_of<Fx>(c.x, 0, c.theta, 0));
    CHECK(fx.step(0) == c.fails);
    const auto t = [&] {
      cp::CartPole<Fx> e;
      e.place(state_of<Fx>(c.x, 0, c.theta, 0));
      return e.transition(1);
    }();
    CHECK(t.terminal == c.fails);
    CHECK(t.reward == 1);  // +1 on every step, the failing one included (CartPole-v1)
    CHECK(t.duration == 1);
  }
  // The limits themselves: pi / 15 rad to 1e-11 and 2.4 m, in both formats.
  CHECK(std::abs(cp::Constants<RealD>::THETA_LIMIT.to_double() - limit) < 1e-11);
  CHECK(std::abs(cp::Constants<Fx>::THETA_LIMIT.to_double() - limit) < 6e-8);
  CHECK(cp::Constants<Fx>::X_LIMIT == Fx::from_ratio(24, 10));
}

TEST_CASE("cartpole: the 500-step cap truncates the episode, it is not a terminal state", "[cartpole]") {
  chatrl::Pcg32 rng(7, cp::STREAM);
  auto agent = std::make_unique<cp::FixedAgent>(cp::make_agent<chatrl::Q16_16>(rng));
  PdDriven world{{}, cp::LinearController<Fx>(cp::Demonstrator::pd), &rng};
  world.env.reset(rng);
  const auto out = chatrl::run_episode(world, *agent, cp::MAX_EPISODE_STEPS);
  CHECK(out.decisions == cp::MAX_EPISODE_STEPS);
  CHECK_FALSE(out.terminal);
  CHECK(world.env.steps() == 500);
  CHECK(world.env.truncated());
  CHECK_FALSE(world.env.failed());
  // The simulator itself keeps going past the cap (the cap belongs to the episode, not to the physics).
  CHECK_FALSE(world.env.step(world.pd.decide(world.env.observation())));
  CHECK(world.env.steps() == 501);
}

TEST_CASE("cartpole: Q8.24 steps agree with double from the same state along a 500-step episode", "[cartpole]") {
  // Local error: at every step the reference is placed on the fixed state (exact in double) and both take the
  // same action; the one-step difference is the fixed step's rounding alone (bound as in the Euler test).
  const std::uint64_t seed = GENERATE(std::uint64_t{1}, 2, 3);
  CAPTURE(seed);
  chatrl::Pcg32 rng(seed, cp::STREAM);
  cp::CartPole<Fx> fx;
  fx.reset(rng);
  const cp::LinearController<Fx> pd(cp::Demonstrator::pd);
  double worst = 0;
  while (fx.steps() < cp::MAX_EPISODE_STEPS) {
    cp::CartPole<RealD> ref;
    const auto s = doubles(fx.observation());
    ref.place(state_of<RealD>(s[0], s[1], s[2], s[3]));
    const std::size_t a = pd.act(fx.observation(), rng);
    const bool fx_failed = fx.step(a);
    const bool ref_failed = ref.step(a);
    const auto f = doubles(fx.observation()), r = doubles(ref.observation());
    for (std::size_t i = 0; i < 4; ++i) worst = std::max(worst, std::abs(f[i] - r[i]));
    REQUIRE(fx_failed == ref_failed);
    if (fx_failed) break;
  }
  CAPTURE(worst);
  CHECK(fx.steps() == cp::MAX_EPISODE_STEPS);
  CHECK(worst < 2e-7);
}

TEST_CASE("cartpole: fixed and double trajectories from one start stay together under the same actions",
          "[cartpole]") {
  // Global error: both start from the same draw (Q8.24 and double both take the top 24 bits of each draw, so
  // the start states differ only by the rounding of lo + (hi - lo) u, below 4e-8) and replay one action
  // sequence, the PD controller's on the reference (open loop for the fixed cart). The upright pole is unstable:
  // a difference grows about e^(3.9 t), 50x a second, so the comparison runs 1 s (50 steps); the worst measured
  // over seeds 1-10 is 7.6e-6 (2.2e-6 at 50 steps for seed 1, 1e-4 at 100, 0.2 at 200), and 2e-5 leaves 2.5x.
  // Over a whole episode the local test above bounds each step instead.
  const std::uint64_t seed = GENERATE(std::uint64_t{1}, 2, 3, 4, 5);
  CAPTURE(seed);
  chatrl::Pcg32 rng_f(seed, cp::STREAM), rng_r(seed, cp::STREAM);
  cp::CartPole<Fx> fx;
  cp::CartPole<RealD> ref;
  fx.reset(rng_f);
  ref.reset(rng_r);
  const cp::LinearController<RealD> pd(cp::Demonstrator::pd);
  double worst = 0;
  for (int t = 0; t < 50; ++t) {
    const std::size_t a = pd.decide(ref.observation());
    REQUIRE(fx.step(a) == ref.step(a));
    const auto f = doubles(fx.observation()), r = doubles(ref.observation());
    for (std::size_t i = 0; i < 4; ++i) worst = std::max(worst, std::abs(f[i] - r[i]));
  }
  CAPTURE(worst);
  CHECK(worst < 2e-5);
}

TEST_CASE("cartpole: the PD demonstrator balances and the mediocre one does not", "[cartpole]") {
  // Measured (chat-bench eval --episodes 1000 --seed 1): pd 500.0, mediocre 84.7 (fixed), 83.5 (double).
  const auto run = [](cp::Demonstrator d, std::uint64_t seed) {
    chatrl::Pcg32 rng(seed, cp::STREAM);
    cp::CartPole<Fx> env;
    const cp::LinearController<Fx> c(d);
    std::vector<std::uint32_t> steps;
    for (int e = 0; e < 100; ++e) steps.push_back(cp::run_controller_episode(env, c, rng));
    return steps;
  };
  const std::uint64_t seed = GENERATE(std::uint64_t{11}, 12);
  CAPTURE(seed);
  const auto pd = run(cp::Demonstrator::pd, seed), bad = run(cp::Demonstrator::mediocre, seed);
  const double pd_mean = mean_of(pd, 0, pd.size()), bad_mean = mean_of(bad, 0, bad.size());
  CAPTURE(pd_mean, bad_mean);
  CHECK(pd_mean >= 495);
  CHECK(bad_mean >= 50);
  CHECK(bad_mean <= 150);
  for (std::uint32_t s : bad) CHECK(s < cp::MAX_EPISODE_STEPS);
}

TEST_CASE("cartpole: the demonstrators are integer-only and deterministic on the fixed path", "[cartpole]") {
  // Same seed, same slips and same episodes; the noiseless decision is the sign of the gains' sum.
  chatrl::Pcg32 a(5, cp::STREAM), b(5, cp::STREAM);
  cp::CartPole<Fx> ea, eb;
  const cp::LinearController<Fx> c(cp::Demonstrator::mediocre);
  for (int e = 0; e < 20; ++e) CHECK(cp::run_controller_episode(ea, c, a) == cp::run_controller_episode(eb, c, b));
  CHECK(a.state() == b.state());
  const cp::LinearController<Fx> pd(cp::Demonstrator::pd);
  CHECK(pd.decide(state_of<Fx>(0, 0, 0.01, 0)) == 1);   // leaning right: push right
  CHECK(pd.decide(state_of<Fx>(0, 0, -0.01, 0)) == 0);
  CHECK(pd.decide(state_of<Fx>(0, 0, 0.01, -0.1)) == 0);  // 10 x 0.01 - 1.5 x 0.1 < 0: falling back already
  CHECK(pd.decide(state_of<Fx>(0, 0, 0, 0)) == 0);       // u = 0 pushes left
  STATIC_REQUIRE(cp::PD_GAINS.noise_per_mille == 50);
}

TEST_CASE("cartpole: the fixed-point no-prior agent learns within 300 episodes", "[cartpole]") {
  // Seeds 101-110 are the tuning seeds and 1-10 the reported ones (README): this uses 21, whose first 100
  // episodes average 10 steps and episodes 201-300 454 (measured).
  const auto r = learn(21, 300);
  const double first = mean_of(r.steps, 0, 50), last = mean_of(r.steps, 250, 300);
  CAPTURE(first, last);
  CHECK(first < 100);
  CHECK(last > 3 * first);
  CHECK(last > 300);
}

TEST_CASE("cartpole: the same seed gives the same weights, another seed others", "[cartpole]") {
  const auto a = learn(22, 30), b = learn(22, 30), c = learn(23, 30);
  CHECK(a.steps == b.steps);
  CHECK(a.checksum == b.checksum);
  CHECK(a.checksum != c.checksum);
}

TEST_CASE("cartpole: the README's example learns to balance", "[cartpole]") {
  // domains/cartpole/README.md, "Use it", verbatim between the markers.
  // --- README begin
  chatrl::Pcg32 rng(1, cp::STREAM);                                  // resets and exploration
  static cp::FixedAgent agent = cp::make_agent<chatrl::Q16_16>(rng);  // 53 KB: static, not on an MCU's stack
  cp::CartPole<cp::State> env;
  for (int episode = 0; episode < 1000; ++episode) {
    env.reset(rng);
    chatrl::run_episode(env, agent, cp::MAX_EPISODE_STEPS);          // learns one episode; env.steps() is its return
  }
  std::size_t a = agent.greedy_action(env.observation());           // the learned policy, nothing learned
  // --- README end
  CHECK(a < cp::NUM_ACTIONS);
  // It is trial 1 (seed 1) of the committed run, bench/results/cartpole/no_prior_fixed.json: episodes 901-1,000
  // average 493.3 there, and its final weights have the JSON's first checksum.
  CHECK(env.steps() > 400);
  CHECK(agent.checksum() == 3398931864U);
}

TEST_CASE("cartpole: the agent's table and RAM are what the spec says", "[cartpole]") {
  using Agent = cp::FixedAgent;
  STATIC_REQUIRE(Agent::NUM_ACTIVE == 16);
  STATIC_REQUIRE(Agent::MEMORY == 4096);
  // q_function.hpp: NUM_ACTIONS x MEMORY x sizeof(Weight) + 8 B (the saturation bound): 32 KiB of Q16.16 weights.
  STATIC_REQUIRE(sizeof(Agent::Learner::Q) == 2 * 4096 * 4 + 8);
  // traces.hpp: Capacity x (4 + sizeof(Trace)) + NumKeys x 2 B slots (+ count and evictions): 4 KiB + 16 KiB.
  STATIC_REQUIRE(sizeof(Agent::Learner::TraceList) >= 512 * 8 + 2 * 4096 * 2);
  STATIC_REQUIRE(sizeof(Agent::Learner::TraceList) <= 512 * 8 + 2 * 4096 * 2 + 16);
  // The rest (last tiles, dedup map, the agent's tiles and Q values, selector, parameters) is under 1 KiB.
  CHECK(sizeof(Agent) - sizeof(Agent::Learner::Q) - sizeof(Agent::Learner::TraceList) < 1024);
}
