// SPDX-License-Identifier: MIT
// Tests for core/include/chatrl/ppr.hpp: Algorithm 1's branch frequencies against phi, epsilon and the
// threshold within binomial bounds, phi's per-step and per-episode decay, and random tie-breaking.
#include "chatrl/ppr.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>

#include "chatrl/confidence/model.hpp"
#include "chatrl/host/real.hpp"

using chatrl::Probability;
using chatrl::Q16_16;
using Model = chatrl::confidence::StumpModel<Probability, 2, 3, 0>;

namespace {
// |count - n p| <= 5 sqrt(n p (1 - p)) + 1: a 5-sigma binomial bound (false alarm ~ 6e-7 per check).
bool within_binomial(std::uint64_t count, std::uint64_t n, double p) {
  const double mean = static_cast<double>(n) * p;
  return std::abs(static_cast<double>(count) - mean) <= 5.0 * std::sqrt(mean * (1.0 - p)) + 1.0;
}
}  // namespace

TEST_CASE("ppr: branch frequencies match phi, epsilon and the threshold", "[ppr]") {
  const double phi = GENERATE(0.0, 0.3, 0.9, 1.0);
  const double conf_below = 0.95, conf_above = 0.5;  // x[0] < 0: confident; else not
  const Model model(Q16_16{}, 2, Probability::from_double(conf_below), 1, Probability::from_double(conf_above));
  chatrl::PprParams<Probability, Probability> p{Probability::from_double(phi), Probability::one(),
                                                Probability::from_double(0.9), 0, Probability::from_double(0.1)};
  chatrl::Ppr<Probability, Probability> ppr(p);
  chatrl::Pcg32 rng(17, 4);
  const std::array<Q16_16, 3> q = {Q16_16::from_int(1), Q16_16::from_int(3), Q16_16::from_int(2)};
  const std::uint64_t n = 100000;
  std::uint64_t confident_states = 0, exploit = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const bool confident = rng.below(2) == 0;
    confident_states += confident;
    const std::array<Q16_16, 2> s = {confident ? Q16_16::from_int(-1) : Q16_16::from_int(1), Q16_16{}};
    chatrl::PprBranch b{};
    const auto a = ppr.select(model, s, q, rng, b);
    if (b == chatrl::PprBranch::model) REQUIRE(a == 2);
    if (b == chatrl::PprBranch::default_action) REQUIRE(a == 0);
    if (b == chatrl::PprBranch::exploit) {
      REQUIRE(a == 1);
      ++exploit;
    }
  }
  const auto& c = ppr.counts();
  CAPTURE(phi, c.model, c.default_action, c.explore, c.exploit);
  CHECK(c.total() == n);
  CHECK(within_binomial(c.model + c.default_action, n, phi));
  CHECK(within_binomial(c.model, confident_states, phi));
  CHECK(within_binomial(c.explore, n, (1 - phi) * 0.1));
  CHECK(within_binomial(exploit, n, (1 - phi) * 0.9));
  CHECK(ppr.phi() == Probability::from_double(phi));  // decay 1: unchanged
}

TEST_CASE("ppr: phi decays every step (truncating, so it reaches 0) or every episode", "[ppr]") {
  const Model model(Q16_16{}, 1, Probability::one(), 1, Probability::one());
  chatrl::PprParams<Probability, Probability> p{Probability::from_double(0.999), Probability::from_double(0.999),
                                                Probability::from_double(0.9), 0, Probability{}};
  chatrl::Ppr<Probability, Probability> ppr(p);
  chatrl::Pcg32 rng(1, 1);
  const std::array<Q16_16, 3> q{};
  const std::array<Q16_16, 2> s{};
  chatrl::PprBranch b{};
  for (int i = 0; i < 693; ++i) (void)ppr.select(model, s, q, rng, b);
  // 0.999^694 = 0.4995 (phi0 = 0.999, then 693 decays); truncation loses < 693 LSB of Q1.30 = 6.5e-7.
  CHECK(std::abs(ppr.phi().to_double() - std::pow(0.999, 694)) < 1e-6);
  for (int i = 0; i < 40000; ++i) (void)ppr.select(model, s, q, rng, b);
  CHECK(ppr.phi().raw() == 0);

  p.decay = chatrl::PhiDecay::per_episode;
  chatrl::Ppr<Probability, Probability> per_episode(p);
  for (int i = 0; i < 100; ++i) (void)per_episode.select(model, s, q, rng, b);
  CHECK(per_episode.phi() == Probability::from_double(0.999));
  per_episode.end_episode();
  CHECK(std::abs(per_episode.phi().to_double() - 0.999 * 0.999) < 1e-8);
}

TEST_CASE("ppr: the low-confidence option falls back to the agent's own policy", "[ppr]") {
  const Model model(Q16_16{}, 2, Probability::from_double(0.2), 2, Probability::from_double(0.2));
  chatrl::PprParams<Probability, Probability> p{Probability::one(), Probability::one(), Probability::from_double(0.9),
                                                0, Probability{}};
  p.low_confidence = chatrl::LowConfidence::own_policy;
  chatrl::Ppr<Probability, Probability> ppr(p);
  chatrl::Pcg32 rng(2, 2);
  const std::array<Q16_16, 3> q = {Q16_16{}, Q16_16::from_int(5), Q16_16{}};
  const std::array<Q16_16, 2> s{};
  chatrl::PprBranch b{};
  for (int i = 0; i < 100; ++i) CHECK(ppr.select(model, s, q, rng, b) == 1);
  CHECK(ppr.counts().exploit == 100);
}

TEST_CASE("ppr: greedy breaks ties uniformly at random", "[ppr]") {
  chatrl::Pcg32 rng(3, 3);
  const std::array<Q16_16, 4> q = {Q16_16::from_int(2), Q16_16{}, Q16_16::from_int(2), Q16_16::from_int(2)};
  std::array<std::uint64_t, 4> counts{};
  const std::uint64_t n = 30000;
  for (std::uint64_t i = 0; i < n; ++i) ++counts[chatrl::greedy(q, rng)];
  CHECK(counts[1] == 0);
  for (std::size_t a : {0U, 2U, 3U}) CHECK(within_binomial(counts[a], n, 1.0 / 3.0));
}
