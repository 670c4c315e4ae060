// SPDX-License-Identifier: MIT
// report.hpp: small host-side helpers for chat-bench output: statistics over trials, a JSON writer that
// needs no library, and progress lines on stderr (done/total, rate, ETA).
#pragma once

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace chatrl::bench {

struct Summary {
  double mean = 0, std = 0;  // std: sample standard deviation (n - 1)
  std::size_t n = 0;
};

inline Summary summarize(const std::vector<double>& v) {
  Summary s;
  s.n = v.size();
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return s;
}

/// Shortest round-trip text for a double ("null" for NaN/Inf, which JSON cannot hold).
inline std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

inline std::string json_array(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_number(v[i]);
  return s + "]";
}

/// Progress on stderr, at most every half second: "label: 3/10 trials, 2.1/s, ETA 3 s".
class Progress {
 public:
  Progress(std::string label, std::size_t total) : label_(std::move(label)), total_(total) {}
  void tick(std::size_t done) {
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (done < total_ && std::chrono::duration<double>(now - last_).count() < 0.5) return;
    last_ = now;
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const std::size_t left = done < total_ ? total_ - done : 0;  // a unit of simulated time can overshoot
    const double eta = rate > 0 ? static_cast<double>(left) / rate : 0.0;
    std::fprintf(stderr, "%s: %zu/%zu, %.1f/s, ETA %.0f s\n", label_.c_str(), done, total_, rate, eta);
  }

 private:
  std::string label_;
  std::size_t total_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_ = start_;
};

}  // namespace chatrl::bench
