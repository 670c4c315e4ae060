// SPDX-License-Identifier: MIT
// Tests for bench/stats.hpp against closed forms: Student's t with 1 dof is Cauchy (p = 1 - 2 atan(t) / pi),
// with 2 dof p = 1 - t / sqrt(2 + t^2); t_{0.975, inf} -> 1.95996; Welch's statistic and dof by hand; the two-sample
// KS D by hand and its p against the Kolmogorov distribution's known values; quantiles (R type 7).
#include "stats.hpp"

#include <catch2/catch.hpp>

#include <cmath>

namespace st = chatrl::bench::stats;

TEST_CASE("stats: the t-distribution matches its closed forms for 1 and 2 degrees of freedom", "[stats]") {
  for (double t : {0.0, 0.1, 0.5, 1.0, 2.0, 5.0, 30.0}) {
    CAPTURE(t);
    CHECK(st::t_two_sided_p(t, 1) == Approx(1 - 2 * std::atan(t) / M_PI).margin(1e-12));
    CHECK(st::t_two_sided_p(t, 2) == Approx(1 - t / std::sqrt(2 + t * t)).margin(1e-12));
  }
}

TEST_CASE("stats: critical values of Student's t", "[stats]") {
  CHECK(st::t_critical(0.05, 9) == Approx(2.262157).epsilon(1e-6));    // tables: t_{0.975, 9}
  CHECK(st::t_critical(0.05, 1e7) == Approx(1.959964).epsilon(1e-5));  // the normal quantile
  CHECK(st::t_critical(0.05, 1) == Approx(12.7062).epsilon(1e-5));     // tan(0.475 pi)
}

TEST_CASE("stats: Welch's t-test by hand", "[stats]") {
  const std::vector<double> a = {1, 2, 3, 4, 5}, b = {2, 4, 6, 8, 10, 12};
  // mean 3 vs 7, var 2.5 vs 14; se^2 = 0.5 + 2.3333; t = -4 / sqrt(2.8333) = -2.37635;
  // dof = 2.8333^2 / (0.5^2/4 + 2.3333^2/5) = 6.97226.
  const auto r = st::welch(a, b);
  CHECK(r.t == Approx(-2.376354).epsilon(1e-6));
  CHECK(r.dof == Approx(6.972256).epsilon(1e-6));
  CHECK(r.p > 0.04);
  CHECK(r.p < 0.06);
  CHECK(st::welch(a, a).p == Approx(1.0));
  CHECK(std::isnan(st::welch({1.0}, b).p));
  CHECK(st::ci95_halfwidth(a) == Approx(2.776445 * std::sqrt(2.5) / std::sqrt(5.0)).epsilon(1e-6));
}

TEST_CASE("stats: two-sample Kolmogorov-Smirnov D and p", "[stats]") {
  CHECK(st::ks_d({1, 2, 3}, {1, 2, 3}) == 0);
  CHECK(st::ks_d({1, 2, 3}, {4, 5, 6}) == 1);
  // F_a - F_b at 2: 2/4 - 0 = 0.5 (b's first value is 2.5); ties step both: {1,2,2,3} vs {2,2}: at 2, 3/4 - 1.
  CHECK(st::ks_d({1, 2, 3, 4}, {2.5, 5}) == Approx(0.5));
  CHECK(st::ks_d({1, 2, 2, 3}, {2, 2}) == Approx(0.25));
  // Kolmogorov's distribution: Q(1.3581) = 0.05, Q(1.6276) = 0.01 (large samples, correction negligible).
  const std::size_t n = 4000000;
  CHECK(st::ks_p(1.3581 / std::sqrt(n / 2.0), n, n) == Approx(0.05).margin(2e-4));
  CHECK(st::ks_p(1.6276 / std::sqrt(n / 2.0), n, n) == Approx(0.01).margin(1e-4));
  CHECK(st::ks_p(0, 10, 10) == 1);
  // Small lambda: Q(0.5) = 0.9639; below about 0.04 the alternating series does not converge in 100 terms and
  // Q is 1 to double precision (Numerical Recipes' probks returns 1 there too).
  CHECK(st::ks_p(0.5 / std::sqrt(n / 2.0), n, n) == Approx(0.96394).margin(1e-4));
  CHECK(st::ks_p(0.01 / std::sqrt(n / 2.0), n, n) == 1);
  CHECK(st::ks_p(0.002 / std::sqrt(n / 2.0), n, n) == 1);
  const std::vector<double> v = {1, 2, 3, 4};
  CHECK(st::quantile(v, 0.5) == Approx(2.5));
  CHECK(st::quantile(v, 0.25) == Approx(1.75));
  CHECK(st::quantile(v, 1.0) == 4);
}
