// SPDX-License-Identifier: MIT
// stats.hpp: the statistics chat-bench reports over trials (host only): mean, sample std, 95 % confidence
// interval of the mean (Student t), and Welch's two-sample two-sided t-test (the paper reports "t-tests";
// chat-method.md spec decision 10 picks Welch). Student's t CDF comes from the regularised incomplete beta
// function, evaluated by Lentz's continued fraction (Numerical Recipes' betacf scheme, written anew).
#pragma once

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

}  // namespace chatrl::bench::stats
