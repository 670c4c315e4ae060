// SPDX-License-Identifier: MIT
// merge_commands.cpp: `chat-bench merge --json OUT SLICE.json...`, the tables, JSON, CSV and SVG of one
// experiment from the slices written by `chat-bench experiment ... --trial-range A:B --json SLICE`, computed
// by the experiment's own code from the slices' raw per-trial values, so they equal an unsliced run's (wall
// time aside: the merge reports the slices' sum). Slices of different domains or settings, overlapping or
// missing trials, and malformed files are refused before anything is written (one line naming the file,
// exit 2).
#include "commands.hpp"
#include "merge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace chatrl::bench {

int merge(const Args& args) {
  if (args.flag("help")) {
    std::printf(
        "usage: chat-bench merge --json OUT.json [--csv F] [--svg F] [--md F] SLICE.json...\n"
        "Combines the --json files of `chat-bench experiment --domain keepaway|mario|cartpole ... --trial-range A:B` runs\n"
        "into the outputs one run over all trials writes (same statistics, curves and p-values; wall_s is the\n"
        "slices' sum). The slices must share domain and settings and cover trials 0..K-1 exactly once.\n");
    return 0;
  }
  MergeOutputs paths;
  paths.json = args.output("json");
  paths.csv = args.output("csv");
  paths.svg = args.output("svg");
  paths.md = args.output("md");
  args.reject_unused();
  if (paths.json.empty()) throw UsageError("merge: --json OUT.json is required");
  const std::vector<std::string>& files = args.positional();
  if (files.empty()) throw UsageError("merge: no slice files given");

  std::vector<MergeSlice> slices;
  std::string domain, settings;
  std::int64_t total = -1;
  for (const std::string& path : files) {
    MergeSlice sl;
    sl.path = path;
    sl.root = json::parse_file(path);
    const json::Reader r(sl.root, path);
    if (!sl.root.is(json::Value::Kind::object)) r.fail("not a chat-bench experiment JSON object");
    const std::string d = r.string(sl.root, "domain");
    if (d != "keepaway" && d != "mario" && d != "cartpole") r.fail("domain \"" + d + "\" has no merge (keepaway, mario, cartpole)");
    if (sl.root.find("raw") == nullptr || sl.root.find("settings") == nullptr)
      r.fail("no \"settings\"/\"raw\" members: written by a chat-bench without merge support; rerun the slice");
    const std::string s = json::dump(r.at(sl.root, "settings"));
    const std::vector<double> range = r.numbers(sl.root, "trials");
    const double t = r.number(sl.root, "trials_total");
    if (range.size() != 2 || !(range[0] >= 0) || !(range[1] > range[0]) || !(t >= range[1]) || t > 1e9 ||
        range[0] != std::floor(range[0]) || range[1] != std::floor(range[1]) || t != std::floor(t))
      r.fail("\"trials\" must be [A, B] with 0 <= A < B <= trials_total");
    sl.first = static_cast<std::int64_t>(range[0]);
    sl.second = static_cast<std::int64_t>(range[1]);
    sl.wall_s = r.number(sl.root, "wall_s");
    if (!std::isfinite(sl.wall_s)) sl.wall_s = 0;
    if (slices.empty()) {
      domain = d;
      settings = s;
      total = static_cast<std::int64_t>(t);
    } else {
      if (d != domain) r.fail("domain " + d + " differs from " + files.front() + "'s " + domain);
      if (s != settings || static_cast<std::int64_t>(t) != total) {
        const json::Value& mine = r.at(sl.root, "settings");
        const json::Value& theirs = *slices.front().root.find("settings");
        std::string key = "trials_total";
        for (const auto& m : mine.members) {
          const json::Value* o = theirs.find(m.first);
          if (o == nullptr || json::dump(*o) != json::dump(m.second)) {
            key = m.first;
            break;
          }
        }
        if (key == "trials_total" && mine.members.size() != theirs.members.size()) key = "(an option set in one only)";
        r.fail("settings differ from " + files.front() + "'s: --" + key +
               " (every option but --trial-range must match)");
      }
    }
    slices.push_back(std::move(sl));
  }
  std::stable_sort(slices.begin(), slices.end(),
                   [](const MergeSlice& a, const MergeSlice& b) { return a.first < b.first; });
  std::int64_t next = 0;
  for (const MergeSlice& sl : slices) {
    if (sl.first < next)
      throw UsageError(sl.path + ": error: trials [" + std::to_string(sl.first) + ", " + std::to_string(sl.second) +
                       ") overlap another slice's (covered up to " + std::to_string(next) + ")");
    if (sl.first > next)
      throw UsageError(sl.path + ": error: trials [" + std::to_string(next) + ", " + std::to_string(sl.first) +
                       ") are in no slice");
    next = sl.second;
  }
  if (next != total)
    throw UsageError(slices.back().path + ": error: trials [" + std::to_string(next) + ", " + std::to_string(total) +
                     ") of " + std::to_string(total) + " are in no slice");
  if (domain == "keepaway") return keepaway_merge(slices, paths);
  if (domain == "cartpole") return cartpole_merge(slices, paths);
  return mario_merge(slices, paths);
}

}  // namespace chatrl::bench
