// SPDX-License-Identifier: MIT
// keepaway_real.hpp: the real soccer server's data folder (../shared/data/keepaway-real, its README) as chat-bench
// reads it (host only): its plain CSV files (no quoting), checked by column name, with file:line errors, and the
// learning run's mean duration per simulated hour (learning_by_hour.csv) for `chat-bench learn --real DIR`.
#pragma once

#include "cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace chatrl::bench {

/// A CSV file of plain fields (no quoting: the data folder's files), its header checked by name.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> lines;  ///< file line of each row
  std::string path;
  std::size_t col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw UsageError(path + ":1: error: no column '" + name + "'");
  }
  [[noreturn]] void fail(std::size_t row, const std::string& what) const {
    throw UsageError(path + ":" + std::to_string(lines[row]) + ": error: " + what);
  }
  double number(std::size_t row, std::size_t c) const {
    const std::string& s = rows[row][c];
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
      fail(row, "column '" + header[c] + "': expected a number, got '" + s + "'");
    return v;
  }
};

inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  f.push_back(cur);
  return f;
}

inline Csv read_csv(const std::string& path) {
  refuse_directory(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(path + ": error: cannot open: " + std::strerror(errno));
  Csv c;
  c.path = path;
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1) {
      if (line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);  // a UTF-8 byte-order mark
      c.header = split_csv_line(line);
      continue;
    }
    if (line.empty()) continue;
    auto f = split_csv_line(line);
    if (f.size() != c.header.size())
      throw UsageError(path + ":" + std::to_string(n) + ": error: " + std::to_string(f.size()) + " fields, the header has " +
                       std::to_string(c.header.size()));
    c.rows.push_back(std::move(f));
    c.lines.push_back(n);
  }
  if (n == 0) throw UsageError(path + ":1: error: empty file");
  return c;
}

/// One complete hour of the real learning run: hour h covers the episodes that started in [h, h + 1) h.
struct RealHour {
  double hour = 0, mean_duration_s = 0, takeover_share = 0;
  std::size_t episodes = 0;
};

/// DIR/learning_by_hour.csv's complete hours (complete_hour = 1), in order.
inline std::vector<RealHour> read_real_learning(const std::string& dir) {
  const Csv c = read_csv(dir + "/learning_by_hour.csv");
  const std::size_t h = c.col("sim_hour"), n = c.col("episodes"), m = c.col("mean_duration_s"),
                    t = c.col("takeover_share"), done = c.col("complete_hour");
  std::vector<RealHour> out;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    if (c.rows[r][done] != "1") continue;
    RealHour x;
    x.hour = c.number(r, h);
    x.episodes = static_cast<std::size_t>(c.number(r, n));
    x.mean_duration_s = c.number(r, m);
    x.takeover_share = c.number(r, t);
    if (!out.empty() && x.hour != out.back().hour + 1) c.fail(r, "hours must follow one another");
    out.push_back(x);
  }
  if (out.empty()) throw UsageError(c.path + ": error: no complete hour");
  return out;
}

}  // namespace chatrl::bench
