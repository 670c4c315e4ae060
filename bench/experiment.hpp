// SPDX-License-Identifier: MIT
// experiment.hpp: what every chat-bench experiment shares (host only): the methods of CHAT section 6 and their
// default thresholds, learning curves binned by training time, the metrics (jumpstart, total reward as the
// area under the curve), statistics over trials against no-prior and HAT, and the JSON / CSV / SVG writers.
//   jumpstart    mean performance over the first `jumpstart_episodes` episodes of a trial (the paper's
//                "average initial performance before learning"), reported minus no-prior's;
//   total reward area under the performance-vs-training-time curve, bins of `bin` width (Keepaway: seconds
//                x hours, the paper's Table 3 unit; Mario: score x episodes).
#pragma once

#include "io.hpp"
#include "report.hpp"
#include "stats.hpp"
#include "svg.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace chatrl::bench::experiment {

inline const std::vector<std::string> ALL_METHODS = {"no-prior", "hat1",      "hat2",      "gphat",         "nnhat",
                                                     "dthat",    "ensemble",  "drop-hard", "drop-soft",     "drop-hard-dcu",
                                                     "drop-soft-dcu", "drop-hard-ask", "drop-hard-more", "drop-soft-ask",
                                                     "drop-soft-more"};

/// One trial's raw curve: the training time at each episode's start (hours or episodes) and its performance.
struct Curve {
  std::vector<double> t, y;
};

/// Mean performance per bin [k w, (k+1) w), k < n; NaN for an empty bin.
inline std::vector<double> binned(const Curve& c, double width, std::size_t n) {
  std::vector<double> sum(n, 0.0), cnt(n, 0.0);
  for (std::size_t i = 0; i < c.t.size(); ++i) {
    const auto k = static_cast<std::size_t>(c.t[i] / width);
    if (k < n) {
      sum[k] += c.y[i];
      cnt[k] += 1;
    }
  }
  for (std::size_t k = 0; k < n; ++k) sum[k] = cnt[k] > 0 ? sum[k] / cnt[k] : std::nan("");
  return sum;
}

/// Area under the binned curve up to `upto` (bins of `width`); empty bins carry the previous bin's value.
inline double area(const std::vector<double>& bins, double width, double upto) {
  double a = 0, last = 0;
  for (std::size_t k = 0; k < bins.size(); ++k) {
    const double lo = static_cast<double>(k) * width;
    if (lo >= upto) break;
    const double w = std::min(width, upto - lo);
    if (std::isfinite(bins[k])) last = bins[k];
    a += last * w;
  }
  return a;
}

inline double first_mean(const Curve& c, std::size_t n) {
  double s = 0;
  const std::size_t m = std::min(n, c.y.size());
  for (std::size_t i = 0; i < m; ++i) s += c.y[i];
  return m ? s / static_cast<double>(m) : std::nan("");
}

/// Mean of the finite values; NaN when there are none.
inline double nanmean(const std::vector<double>& v) {
  double s = 0;
  std::size_t n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, ++n;
  return n ? s / static_cast<double>(n) : std::nan("");
}

/// A table cell: v printed with fmt, or "-" when v is not finite.
inline std::string cell(double v, const char* fmt) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

/// The mean over trials of binned curves, with its 95 % CI per bin, and the plot series drawn at bin centres.
struct MeanCurve {
  std::vector<double> bin_start, mean, ci95;
  Series series;
};

inline MeanCurve mean_curve(const std::string& name, const std::vector<std::vector<double>>& bins, std::size_t nbins,
                            double width) {
  MeanCurve c;
  c.series.name = name;
  for (std::size_t k = 0; k < nbins; ++k) {
    std::vector<double> v;
    for (const auto& b : bins)
      if (std::isfinite(b[k])) v.push_back(b[k]);
    const double avg = v.empty() ? std::nan("") : stats::mean(v);
    const double h = v.size() > 1 ? stats::ci95_halfwidth(v) : 0.0;
    c.bin_start.push_back(static_cast<double>(k) * width);
    c.mean.push_back(avg);
    c.ci95.push_back(h);
    c.series.x.push_back((static_cast<double>(k) + 0.5) * width);
    c.series.y.push_back(avg);
    c.series.lo.push_back(avg - h);
    c.series.hi.push_back(avg + h);
  }
  return c;
}

struct Stat {
  double mean = 0, std = 0, ci95 = 0, p_no_prior = std::nan(""), p_hat = std::nan("");
};

inline Stat stat_of(const std::vector<double>& v) {
  Stat s;
  s.mean = stats::mean(v);
  s.std = v.size() > 1 ? stats::stddev(v) : 0.0;
  s.ci95 = v.size() > 1 ? stats::ci95_halfwidth(v) : 0.0;
  return s;
}

inline std::string stat_json(const Stat& s, const std::vector<double>& per_trial) {
  return "{\"mean\": " + json_number(s.mean) + ", \"std\": " + json_number(s.std) + ", \"ci95\": " +
         json_number(s.ci95) + ", \"p_vs_no_prior\": " + json_number(s.p_no_prior) + ", \"p_vs_hat\": " +
         json_number(s.p_hat) + ", \"per_trial\": " + json_array(per_trial) + "}";
}

/// Runs fn(job) for every job on `threads` threads with progress on stderr; the first exception a job throws
/// is rethrown here after all threads stopped.
template <class Job, class Fn>
void run_parallel(std::vector<Job>& jobs, std::int64_t threads, const std::string& label, Fn fn) {
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mu;
  std::exception_ptr failure;
  Progress progress(label, jobs.size());
  auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      try {
        fn(jobs[i]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mu);
      progress.tick(++done);
    }
  };
  std::vector<std::thread> pool;
  for (std::int64_t i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
}

/// Splits "a,b,c" and checks each against the known methods.
/// A method with an optional PPR threshold of its own: "gphat@0.7" is gphat followed where its confidence is at
/// least 0.7 (gphat, nnhat and dthat; the paper's Figure 6 sets single gphat thresholds beside the ensemble).
/// threshold < 0: the method's --threshold-* option.
struct MethodSpec {
  std::string base;
  double threshold = -1;
};

inline MethodSpec split_method(const std::string& m) {
  const auto at = m.find('@');
  if (at == std::string::npos) return {m, -1};
  MethodSpec s{m.substr(0, at), -1};
  const std::string t = m.substr(at + 1);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || *end != '\0' || !(v >= 0 && v <= 1) || (s.base != "gphat" && s.base != "nnhat" && s.base != "dthat"))
    throw UsageError("--methods: '" + m + "' is not METHOD@T with METHOD gphat, nnhat or dthat and 0 <= T <= 1");
  s.threshold = v;
  return s;
}

inline std::vector<std::string> parse_methods(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string m;
  while (std::getline(ss, m, ',')) {
    const std::string base = split_method(m).base;
    if (std::find(ALL_METHODS.begin(), ALL_METHODS.end(), base) == ALL_METHODS.end())
      throw UsageError("--methods: unknown method '" + m +
                       "' (known: no-prior,hat1,hat2,gphat,nnhat,dthat,ensemble,drop-hard,drop-soft,drop-hard-dcu,"
                       "drop-soft-dcu,drop-hard-ask,drop-hard-more,drop-soft-ask,drop-soft-more; gphat@T, nnhat@T, dthat@T)");
    if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  }
  if (out.empty()) throw UsageError("--methods is empty");
  return out;
}

/// "A:B" -> [A, B) within [0, trials).
inline std::pair<std::int64_t, std::int64_t> parse_range(const std::string& r, std::int64_t trials) {
  if (r.empty()) return {0, trials};
  const auto colon = r.find(':');
  char* end = nullptr;
  const long long a = std::strtoll(r.c_str(), &end, 10);
  const long long b = colon == std::string::npos ? -1 : std::strtoll(r.c_str() + colon + 1, &end, 10);
  if (colon == std::string::npos || a < 0 || b <= a || b > trials || *end != '\0')
    throw UsageError("--trial-range must be A:B with 0 <= A < B <= trials, got '" + r + "'");
  return {a, b};
}

}  // namespace chatrl::bench::experiment
