// SPDX-License-Identifier: MIT
// Tests for bench/experiment.hpp: binning a learning curve by training time, the area under it (total
// reward), the jumpstart window, and the method / trial-range parsers' errors.
#include "experiment.hpp"

#include <catch2/catch.hpp>

#include <cmath>

namespace ex = chatrl::bench::experiment;

TEST_CASE("experiment: curves bin by training time and integrate to the total reward", "[experiment]") {
  ex::Curve c;
  // Episodes of 6 s then 12 s: two per hour bin, start times 0, 0.5, 1, 1.5, 2, 2.5.
  for (int i = 0; i < 6; ++i) {
    c.t.push_back(0.5 * i);
    c.y.push_back(i < 2 ? 6.0 : 12.0);
  }
  const auto b = ex::binned(c, 1.0, 4);
  REQUIRE(b.size() == 4);
  CHECK(b[0] == Approx(6.0));
  CHECK(b[1] == Approx(12.0));
  CHECK(b[2] == Approx(12.0));
  CHECK(std::isnan(b[3]));
  CHECK(ex::area(b, 1.0, 3.0) == Approx(30.0));   // 6 + 12 + 12 s x h
  CHECK(ex::area(b, 1.0, 2.5) == Approx(24.0));   // a partial last bin counts its width
  CHECK(ex::area(b, 1.0, 4.0) == Approx(42.0));   // an empty bin carries the previous value
  CHECK(ex::first_mean(c, 3) == Approx(8.0));     // (6 + 6 + 12) / 3
  CHECK(ex::first_mean(c, 100) == Approx(10.0));  // a window longer than the curve takes it all
}

TEST_CASE("experiment: methods and trial ranges are validated", "[experiment]") {
  CHECK(ex::parse_methods("gphat,no-prior,gphat") == std::vector<std::string>{"gphat", "no-prior"});
  CHECK_THROWS_WITH(ex::parse_methods("gphat,bogus"), Catch::Contains("unknown method 'bogus'"));
  // A method may carry its own threshold (Figure 6: gphat@0.5 ... gphat@0.9 beside the ensemble).
  CHECK(ex::parse_methods("gphat@0.5,gphat,gphat@0.5") == std::vector<std::string>{"gphat@0.5", "gphat"});
  CHECK(ex::split_method("gphat@0.7").base == "gphat");
  CHECK(ex::split_method("gphat@0.7").threshold == Approx(0.7));
  CHECK(ex::split_method("dthat@1").threshold == Approx(1.0));
  CHECK(ex::split_method("nnhat").threshold < 0);  // the --threshold-nn default
  for (const char* bad : {"gphat@", "gphat@1.5", "gphat@-0.1", "gphat@0.5x", "hat2@0.5", "ensemble@0.7", "gphat@nan"})
    CHECK_THROWS_WITH(ex::parse_methods(bad), Catch::Contains("is not METHOD@T"));
  CHECK(ex::parse_range("", 10) == std::make_pair(std::int64_t{0}, std::int64_t{10}));
  CHECK(ex::parse_range("2:5", 10) == std::make_pair(std::int64_t{2}, std::int64_t{5}));
  CHECK_THROWS(ex::parse_range("5:2", 10));
  CHECK_THROWS(ex::parse_range("0:11", 10));
  CHECK_THROWS(ex::parse_range("x", 10));
}
