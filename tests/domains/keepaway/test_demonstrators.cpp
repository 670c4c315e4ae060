// SPDX-License-Identifier: MIT
// Tests for domains/include/chatrl/domains/keepaway/demonstrators.hpp: the scripted Table 1 demonstrators are
// reproducible and, over 500 episodes (v19 rules, seed 7), keep their calibrated means within 1 s of the
// paper's (CHAT Table 1: 10.5, 10.1 and 7.45 s), and the novice is worse than the other two.
#include "chatrl/domains/keepaway/demonstrators.hpp"

#include <catch2/catch.hpp>

#include <memory>

#include "chatrl/domains/keepaway/players.hpp"

namespace ka = chatrl::domains::keepaway;
using S = chatrl::Q16_16;

namespace {
double mean_duration(ka::DemonstratorKind kind, int episodes) {
  auto game = std::make_unique<ka::Game<S>>(ka::Era::v19, 7);
  ka::Demonstrator<S> d(kind, 7);
  double sum = 0;
  for (int e = 0; e < episodes; ++e) sum += game->episode(d).duration() / 10.0;
  return sum / episodes;
}
}  // namespace

TEST_CASE("keepaway demonstrators: Table 1 means within 1 s over 500 episodes", "[keepaway][demonstrators]") {
  const double simple = mean_duration(ka::DemonstratorKind::simple_response, 500);
  const double complex = mean_duration(ka::DemonstratorKind::complex_strategy, 500);
  const double novice = mean_duration(ka::DemonstratorKind::novice, 500);
  CAPTURE(simple, complex, novice);
  CHECK(std::abs(simple - 10.5) <= 1.0);
  CHECK(std::abs(complex - 10.1) <= 1.0);
  CHECK(std::abs(novice - 7.45) <= 1.0);
  CHECK(novice < complex);
}

TEST_CASE("keepaway demonstrators: the same seed gives the same episodes", "[keepaway][demonstrators]") {
  for (auto kind : {ka::DemonstratorKind::simple_response, ka::DemonstratorKind::complex_strategy,
                    ka::DemonstratorKind::novice}) {
    CHECK(mean_duration(kind, 20) == mean_duration(kind, 20));
  }
}
