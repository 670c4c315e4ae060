// SPDX-License-Identifier: MIT
// merge.hpp: what `chat-bench merge` hands an experiment (host only). An experiment run on a slice of its
// trials (--trial-range A:B) writes, next to its statistics, a "settings" object (every option that changes a
// result, as canonical strings) and a "raw" array (per trial and method, every value the statistics are
// computed from, printed with %.17g so it reads back bit for bit). merge checks the slices fit together and
// calls the domain's merge function, which recomputes the tables, JSON, CSV and SVG with the same code an
// unsliced run uses.
#pragma once

#include "cli.hpp"
#include "json.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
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

/// The unsliced run's options: the first slice's settings plus --trial-range 0:K, parsed by the domain's own
/// parse(Args) (so a merge accepts exactly what the experiment command does).
template <class Options, class Parse>
Options merged_options(const std::vector<MergeSlice>& slices, Parse parse) {
  const json::Reader first(slices.front().root, slices.front().path);
  std::vector<std::string> words = settings_words(first);
  words.push_back("--trial-range");
  words.push_back("0:" + std::to_string(slices.back().second));
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  Options o;
  try {
    o = parse(Args(static_cast<int>(argv.size()), argv.data(), 2, {"help"}));
  } catch (const UsageError& e) {
    first.fail(std::string("settings: ") + e.what());
  }
  if (o.trials != slices.back().second) first.fail("trials_total does not match settings.trials");
  return o;
}

/// Every slice's "raw" rows, checked to run over (trial, method) in the unsliced run's order and to hold
/// num_bins bins each; read_fields(reader, value, row) fills the domain's own columns. wall_s is summed.
template <class Row, class Options, class ReadFields>
std::vector<Row> merged_rows(const std::vector<MergeSlice>& slices, const Options& o, std::size_t num_bins,
                             ReadFields read_fields, double& wall_s) {
  std::vector<Row> rows;
  wall_s = 0;
  for (const MergeSlice& sl : slices) {
    const json::Reader r(sl.root, sl.path);
    const json::Value& raw = r.at(sl.root, "raw");
    if (!raw.is(json::Value::Kind::array)) r.fail("member \"raw\" is not an array");
    std::size_t k = 0;
    for (std::int64_t t = sl.first; t < sl.second; ++t)
      for (const auto& m : o.methods) {
        if (k >= raw.items.size()) r.fail("raw holds fewer rows than its trials x methods");
        const json::Value& v = raw.items[k++];
        Row row;
        row.trial = static_cast<std::int64_t>(r.number(v, "trial"));
        row.method = r.string(v, "method");
        if (row.trial != t || row.method != m)
          r.fail("raw row " + std::to_string(k - 1) + " is (" + std::to_string(row.trial) + ", " + row.method +
                 "), expected (" + std::to_string(t) + ", " + m + ")");
        read_fields(r, v, row);
        row.bins = r.numbers(v, "bins");
        if (row.bins.size() != num_bins) r.fail("raw row " + std::to_string(k - 1) + " has the wrong number of bins");
        rows.push_back(std::move(row));
      }
    if (k != raw.items.size()) r.fail("raw holds more rows than its trials x methods");
    wall_s += sl.wall_s;
  }
  return rows;
}

int keepaway_merge(const std::vector<MergeSlice>& slices, const MergeOutputs& out);  // keepaway_experiment.cpp
int mario_merge(const std::vector<MergeSlice>& slices, const MergeOutputs& out);     // mario_experiment.cpp
int cartpole_merge(const std::vector<MergeSlice>& slices, const MergeOutputs& out);  // cartpole_experiment.cpp

}  // namespace chatrl::bench
