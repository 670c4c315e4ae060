// SPDX-License-Identifier: MIT
// bench/reuse.hpp: DRoP method names (rule, update, asking or extra pairs up front), --teachers, and the reuse
// options written to "settings" only when they differ from their defaults.
#include "experiment.hpp"
#include "reuse.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

namespace ex = chatrl::bench::experiment;

TEST_CASE("reuse: a drop method's name gives its rule, update and asking", "[bench][reuse]") {
  CHECK_FALSE(ex::drop_method("gphat").is_drop);
  const auto hard = ex::drop_method("drop-hard");
  CHECK(hard.is_drop);
  CHECK(hard.rule == chatrl::DropRule::hard);
  CHECK(hard.update == chatrl::DropUpdate::raw);
  CHECK_FALSE(hard.ask);
  CHECK_FALSE(hard.more);
  const auto soft_dcu = ex::drop_method("drop-soft-dcu");
  CHECK(soft_dcu.rule == chatrl::DropRule::soft);
  CHECK(soft_dcu.update == chatrl::DropUpdate::confidence_weighted);
  const auto ask = ex::drop_method("drop-hard-ask");
  CHECK(ask.ask);
  CHECK_FALSE(ask.more);
  CHECK(ask.update == chatrl::DropUpdate::raw);
  const auto more = ex::drop_method("drop-soft-more");
  CHECK(more.more);
  CHECK(more.rule == chatrl::DropRule::soft);
  CHECK(ex::parse_methods("no-prior,drop-hard-ask,drop-hard-more") ==
        std::vector<std::string>{"no-prior", "drop-hard-ask", "drop-hard-more"});
  CHECK_THROWS_WITH(ex::parse_methods("drop-hard-asks"), Catch::Contains("unknown method"));
}

TEST_CASE("reuse: --teachers is checked against the domain's list", "[bench][reuse]") {
  auto known = [](const std::string& t) { return t == "pd" || t == "mediocre"; };
  CHECK(ex::parse_teachers("", known, "cartpole", "pd,mediocre", 3).empty());
  CHECK(ex::parse_teachers("pd,mediocre", known, "cartpole", "pd,mediocre", 3) ==
        std::vector<std::string>{"pd", "mediocre"});
  CHECK_THROWS_WITH(ex::parse_teachers("pd,bad", known, "cartpole", "pd,mediocre", 3),
                    Catch::Equals("--teachers: unknown teacher 'bad' (cartpole: pd,mediocre)"));
  CHECK_THROWS_WITH(ex::parse_teachers("pd,pd,pd,pd", known, "cartpole", "pd,mediocre", 3),
                    Catch::Equals("--teachers: 1 to 3 teachers, got 'pd,pd,pd,pd'"));
}

TEST_CASE("reuse: only options off their defaults reach the settings", "[bench][reuse]") {
  ex::ReuseOptions r;
  CHECK(ex::reuse_settings(r).empty());  // runs made before an option existed merge with runs made after
  r.drop_optimism = 50;
  r.ask_fraction = 0.5;
  r.ask_budget = 43;
  const auto kv = ex::reuse_settings(r);
  REQUIRE(kv.size() == 3);
  CHECK(kv[0] == std::make_pair(std::string("drop-optimism"), std::string("50")));
  CHECK(kv[1] == std::make_pair(std::string("ask-budget"), std::string("43")));
  CHECK(kv[2] == std::make_pair(std::string("ask-fraction"), std::string("0.5")));
}
