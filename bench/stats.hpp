// SPDX-License-Identifier: MIT
// stats.hpp: the statistics chat-bench reports over trials (host only): mean, sample std, 95 % confidence
// interval of the mean (Student t), and Welch's two-sample two-sided t-test (the paper reports "t-tests";
// chat-method.md spec decision 10 picks Welch). Student's t CDF comes from the regularised incomplete beta
// function, evaluated by Lentz's continued fraction (Numerical Recipes' betacf scheme, written anew). For
// distributions (chat-bench compare): the two-sample Kolmogorov-Smirnov D with its asymptotic p, and quantiles.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace chatrl::bench::stats {

inline double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : s / static_cast<double>(v.size());
}

/// Sample standard deviation (n - 1); NaN for fewer than 2 values.
inline double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const double m = mean(v);
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

/// Regularised incomplete beta I_x(a, b), a, b > 0, x in [0, 1].
inline double incomplete_beta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  // Continued fraction converges fast for x < (a + 1) / (a + b + 2); use the symmetry otherwise.
  if (x > (a + 1) / (a + b + 2)) return 1 - incomplete_beta(b, a, 1 - x);
  const double ln_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double tiny = 1e-300;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  if (std::fabs(d) < tiny) d = tiny;
  d = 1 / d;
  double f = d;
  for (int m = 1; m <= 300; ++m) {
    const double md = m;
    double num = md * (b - md) * x / ((a + 2 * md - 1) * (a + 2 * md));  // even step
    d = 1 + num * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1 + num / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1 / d;
    f *= d * c;
    num = -(a + md) * (a + b + md) * x / ((a + 2 * md) * (a + 2 * md + 1));  // odd step
    d = 1 + num * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1 + num / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1 / d;
    const double delta = d * c;
    f *= delta;
    if (std::fabs(delta - 1) < 1e-15) break;
  }
  return std::exp(ln_front) * f / a;
}

/// Two-sided p-value P(|T| >= |t|) for Student's t with dof degrees of freedom (dof may be fractional).
inline double t_two_sided_p(double t, double dof) {
  if (!std::isfinite(t)) return std::isnan(t) ? std::numeric_limits<double>::quiet_NaN() : 0.0;
  return incomplete_beta(dof / 2, 0.5, dof / (dof + t * t));
}

/// Quantile t_{1 - alpha/2, dof} by bisection on the CDF (for confidence intervals).
inline double t_critical(double alpha, double dof) {
  double lo = 0, hi = 1e6;
  for (int i = 0; i < 200; ++i) {
    const double mid = (lo + hi) / 2;
    (t_two_sided_p(mid, dof) > alpha ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

/// Half-width of the 95 % confidence interval of the mean; NaN for fewer than 2 values.
inline double ci95_halfwidth(const std::vector<double>& v) {
  if (v.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const double n = static_cast<double>(v.size());
  return t_critical(0.05, n - 1) * stddev(v) / std::sqrt(n);
}

struct WelchResult {
  double t = 0, dof = 0, p = 1;
};

/// Welch's unequal-variance t-test of mean(a) against mean(b); p is two-sided. Needs 2+ values each; equal
/// samples with zero variance give t = 0, p = 1.
inline WelchResult welch(const std::vector<double>& a, const std::vector<double>& b) {
  WelchResult r;
  if (a.size() < 2 || b.size() < 2) {
    r.p = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  const double va = stddev(a) * stddev(a) / na, vb = stddev(b) * stddev(b) / nb;
  const double diff = mean(a) - mean(b);
  if (va + vb == 0) {
    r.t = diff == 0 ? 0 : std::copysign(std::numeric_limits<double>::infinity(), diff);
    r.p = diff == 0 ? 1 : 0;
    r.dof = na + nb - 2;
    return r;
  }
  r.t = diff / std::sqrt(va + vb);
  r.dof = (va + vb) * (va + vb) / (va * va / (na - 1) + vb * vb / (nb - 1));
  r.p = t_two_sided_p(r.t, r.dof);
  return r;
}

/// Two-sample Kolmogorov-Smirnov statistic D = sup |F_a - F_b| (ties handled by stepping both at once).
inline double ks_d(std::vector<double> a, std::vector<double> b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  std::size_t i = 0, j = 0;
  double d = 0;
  while (i < a.size() && j < b.size()) {
    const double x = std::min(a[i], b[j]);
    while (i < a.size() && a[i] == x) ++i;
    while (j < b.size() && b[j] == x) ++j;
    d = std::max(d, std::fabs(static_cast<double>(i) / static_cast<double>(a.size()) -
                              static_cast<double>(j) / static_cast<double>(b.size())));
  }
  return d;
}

/// Asymptotic p-value of D (Kolmogorov's distribution with Stephens' small-sample correction, as in Numerical
/// Recipes' kstwo). Durations are whole cycles, so ties make it conservative.
inline double ks_p(double d, std::size_t n, std::size_t m) {
  const double ne = static_cast<double>(n) * static_cast<double>(m) / static_cast<double>(n + m);
  const double lambda = (std::sqrt(ne) + 0.12 + 0.11 / std::sqrt(ne)) * d;
  double sum = 0, sign = 1;
  for (int k = 1; k <= 100; ++k) {
    const double term = sign * std::exp(-2.0 * k * k * lambda * lambda);
    sum += term;
    if (std::fabs(term) < 1e-12 * std::fabs(sum)) return std::clamp(2 * sum, 0.0, 1.0);
    sign = -sign;
  }
  return 1.0;  // the series has not converged: lambda is small, Q(lambda) is 1 to double precision
}

/// The median of v (the mean of the two middle values for an even count); NaN for none.
inline double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

/// Quantile q of sorted v, linear between order statistics (R type 7).
inline double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::nan("");
  const double h = (static_cast<double>(sorted.size()) - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace chatrl::bench::stats
