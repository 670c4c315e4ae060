// SPDX-License-Identifier: MIT
// Tests for domains/include/chatrl/domains/mountain_car: the physics facts of Sutton & Barto's Example 10.1
// and the learning result of their Figure 10.2 (SARSA, 8 tilings of 8x8, alpha 0.5/8), fixed against float.
#include "chatrl/domains/mountain_car/spec.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "chatrl/host/real.hpp"

namespace mc = chatrl::domains::mountain_car;
using Q8_24 = chatrl::Fixed<std::int32_t, 24>;

TEST_CASE("mountain_car: full throttle from the valley floor cannot reach the goal", "[mountain_car]") {
  // The defining fact of the task: gravity (0.0025) beats the engine (0.001) on the right slope.
  mc::MountainCar<Q8_24> car;
  car.place(Q8_24::from_ratio(-5, 10), Q8_24{});
  for (int i = 0; i < 1000; ++i) REQUIRE_FALSE(car.step(2));
  CHECK(car.position() < Q8_24::from_ratio(-1, 10));  // it stalls well below the top
}

TEST_CASE("mountain_car: pumping energy (thrust along the velocity) reaches the goal", "[mountain_car]") {
  mc::MountainCar<Q8_24> car;
  mc::MountainCar<chatrl::RealD> ref;
  car.place(Q8_24::from_ratio(-5, 10), Q8_24{});
  ref.place(chatrl::RealD::from_double(-0.5), chatrl::RealD{});
  bool done = false, ref_done = false;
  while (!done && car.steps() < 1000) done = car.step(car.velocity() < Q8_24{} ? 0 : 2);
  while (!ref_done && ref.steps() < 1000) ref_done = ref.step(ref.velocity() < chatrl::RealD{} ? 0 : 2);
  REQUIRE(done);
  REQUIRE(ref_done);
  CAPTURE(car.steps(), ref.steps());
  CHECK(car.steps() < 200);
  CHECK(car.steps() == ref.steps());  // Q8.24 resolves the dynamics: same trajectory length as double
}

TEST_CASE("mountain_car: the left wall stops the car and the valley floor is an equilibrium", "[mountain_car]") {
  mc::MountainCar<chatrl::RealD> car;
  car.place(chatrl::RealD::from_double(-1.19), chatrl::RealD::from_double(-0.05));
  car.step(0);
  CHECK(car.position().value() == Approx(-1.2));
  CHECK(car.velocity().value() == 0.0);
  // cos(3x) = 0 at x = -pi/6: coasting there keeps v at 0 (to 1e-15).
  car.place(chatrl::RealD::from_double(-M_PI / 6), chatrl::RealD{});
  car.step(1);
  CHECK(std::abs(car.velocity().value()) < 1e-15);
  // Speeds clip at 0.07.
  car.place(chatrl::RealD::from_double(-0.5), chatrl::RealD::from_double(0.0699));
  car.step(2);
  CHECK(car.velocity().value() <= 0.07);
}

namespace {
template <class S, class W>
std::vector<std::uint32_t> learning_curve(std::uint64_t seed, int episodes) {
  chatrl::Pcg32 rng(seed, 0);
  auto agent = std::make_unique<mc::Agent<W>>(mc::default_params<W>(), chatrl::EpsilonGreedy<chatrl::unit_t<W>>({}), rng);
  mc::MountainCar<S> car;
  std::vector<std::uint32_t> steps;
  for (int e = 0; e < episodes; ++e) {
    car.reset(rng);
    steps.push_back(chatrl::run_episode(car, *agent, mc::MAX_EPISODE_STEPS).decisions);
  }
  return steps;
}
}  // namespace

TEST_CASE("mountain_car: SARSA learns to under 200 steps by episode 300, fixed within 5 % of float",
          "[mountain_car][learning]") {
  double fixed_total = 0, float_total = 0, fixed_last = 0, float_last = 0;
  const int runs = 10, episodes = 300;
  for (int r = 0; r < runs; ++r) {
    const auto f = learning_curve<Q8_24, chatrl::Q16_16>(static_cast<std::uint64_t>(r) + 1, episodes);
    const auto d = learning_curve<chatrl::RealD, chatrl::RealD>(static_cast<std::uint64_t>(r) + 1, episodes);
    for (int e = 0; e < episodes; ++e) {
      fixed_total += f[static_cast<std::size_t>(e)];
      float_total += d[static_cast<std::size_t>(e)];
      if (e >= episodes - 10) {
        fixed_last += f[static_cast<std::size_t>(e)];
        float_last += d[static_cast<std::size_t>(e)];
      }
    }
  }
  fixed_last /= runs * 10;
  float_last /= runs * 10;
  CAPTURE(fixed_total, float_total, fixed_last, float_last);
  // Sutton & Barto Fig. 10.2 (alpha 0.5/8): about 150-200 steps per episode after 100-300 episodes.
  CHECK(fixed_last < 200);
  CHECK(float_last < 200);
  CHECK(std::abs(fixed_total - float_total) / float_total < 0.05);
}
