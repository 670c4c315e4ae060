// SPDX-License-Identifier: MIT
// merge.hpp: what `chat-bench merge` hands an experiment (host only). An experiment run on a slice of its
// trials (--trial-range A:B) writes, next to its statistics, a "settings" object (every option that changes a
// result, as canonical strings) and a "raw" array (per trial and method, every value the statistics are
// computed from, printed with %.17g so it reads back bit for bit). merge checks the slices fit together and
// calls the domain's merge function, which recomputes the tables, JSON, CSV and SVG with the same code an
// unsliced run uses.
#pragma once

#include "json.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace chatrl::bench {

/// One slice file, validated by merge: its trials are [first, second), slices are sorted and contiguous.
struct MergeSlice {
  std::string path;
  json::Value root;
  std::int64_t first = 0, second = 0;
  double wall_s = 0;
};

struct MergeOutputs {
  std::string json, csv, svg, md;
};

/// A double as text that strtod reads back exactly ("null" for NaN and infinities).
inline std::string exact_number(double x) {
  if (!std::isfinite(x)) return "null";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

inline std::string exact_array(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + exact_number(v[i]);
  return s + "]";
}

/// A settings object from (option, value) pairs, in order.
inline std::string settings_json(const std::vector<std::pair<std::string, std::string>>& kv) {
  std::string s = "{";
  for (std::size_t i = 0; i < kv.size(); ++i) s += (i ? ", \"" : "\"") + kv[i].first + "\": \"" + kv[i].second + "\"";
  return s + "}";
}

/// The command line that reproduces a slice's settings: "--option value" per settings member.
inline std::vector<std::string> settings_words(const json::Reader& r) {
  const json::Value& s = r.at(r.root(), "settings");
  if (!s.is(json::Value::Kind::object)) r.fail("member \"settings\" is not an object");
  std::vector<std::string> words = {"chat-bench", "experiment"};
  for (const auto& m : s.members) {
    if (!m.second.is(json::Value::Kind::string)) r.fail("settings member \"" + m.first + "\" is not a string");
    words.push_back("--" + m.first);
    words.push_back(m.second.str);
  }
  return words;
}

int keepaway_merge(const std::vector<MergeSlice>& slices, const MergeOutputs& out);  // keepaway_experiment.cpp
int mario_merge(const std::vector<MergeSlice>& slices, const MergeOutputs& out);     // mario_experiment.cpp

}  // namespace chatrl::bench
