// SPDX-License-Identifier: MIT
// cli.hpp: the small command-line layer shared by chat-bench subcommands (host only). Arguments are
// `--key value` pairs and bare `--flag`s; every value is checked where it is read, and a bad one stops
// the program with a one-line error and exit code 2 (UsageError, caught in main).
#pragma once

#include "chatrl/train/atomic_file.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace chatrl::bench {

/// A usage or input error: main prints "chat-bench: error: <what>" and exits with 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  /// Parses argv[first..]; `flags` names the options that take no value. Words that are not options are an
  /// error unless `positional` (then positional() returns them in order).
  Args(int argc, char** argv, int first, std::set<std::string> flags, bool positional = false)
      : flags_(std::move(flags)) {
    for (int i = first; i < argc; ++i) {
      std::string a = argv[i];
      if (positional && (a.rfind("--", 0) != 0 || a.size() < 3)) {
        positional_.push_back(a);
        continue;
      }
      if (a.rfind("--", 0) != 0 || a.size() < 3) throw UsageError("unexpected argument '" + a + "'");
      std::string key = a.substr(2);
      if (flags_.count(key) != 0) {
        values_[key] = "1";
        continue;
      }
      if (i + 1 >= argc) throw UsageError("option --" + key + " needs a value");
      if (values_.count(key) != 0) throw UsageError("option --" + key + " given twice");
      if (argv[i + 1][0] == '\0') throw UsageError("option --" + key + " needs a value, got ''");
      values_[key] = argv[++i];
    }
  }

  bool has(const std::string& key) const {
    used_.insert(key);
    return values_.count(key) != 0;
  }
  std::string str(const std::string& key, const std::string& fallback) const {
    used_.insert(key);
    auto it = values_.find(key);
    return it == values_.end() ? fallback : it->second;
  }
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed) const {
    std::string v = str(key, fallback);
    for (const auto& a : allowed)
      if (a == v) return v;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : "|") + a;
    throw UsageError("--" + key + " must be one of " + list + ", got '" + v + "'");
  }
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const {
    used_.insert(key);
    auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(it->second.c_str(), &end, 10);
    if (end == it->second.c_str() || *end != '\0' || errno != 0 ||
        std::isspace(static_cast<unsigned char>(it->second[0])))
      throw UsageError("--" + key + " expects an integer, got '" + it->second + "'");
    if (v < lo || v > hi)
      throw UsageError("--" + key + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                       it->second);
    return v;
  }
  double real(const std::string& key, double fallback, double lo, double hi) const {
    used_.insert(key);
    auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    if (end == it->second.c_str() || *end != '\0' || !std::isfinite(v) ||
        std::isspace(static_cast<unsigned char>(it->second[0])))
      throw UsageError("--" + key + " expects a finite number, got '" + it->second + "'");
    if (v < lo || v > hi)
      throw UsageError("--" + key + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                       it->second);
    return v;
  }
  /// An output file's path ("" if the option is absent), refused at once if it cannot be written
  /// (host_io::output_path_problem) or names the same file as another output read before it, so a command never
  /// runs to fail at its end.
  std::string output(const std::string& key) const {
    const std::string path = str(key, "");
    if (!path.empty()) check_output(key, path);
    return path;
  }
  /// output()'s checks for a path the command derives from option `key` (compare's --svg PREFIX_<policy>.svg).
  void check_output(const std::string& key, const std::string& path) const {
    const std::string why = chatrl::host_io::output_path_problem(path);
    if (!why.empty()) throw UsageError(path + ": error: " + why + " (--" + key + ")");
    for (const auto& o : outputs_)
      if (chatrl::host_io::outputs_collide(o.second, path))
        throw UsageError(path + ": error: named by both --" + o.first + " and --" + key +
                         (chatrl::host_io::same_output(o.second, path) ? "" : " (one is the other's .tmp)"));
    outputs_.emplace_back(key, path);
  }

  bool flag(const std::string& key) const { return has(key); }
  const std::vector<std::string>& positional() const { return positional_; }

  /// Call after reading every option: an option nobody read is a typo, and an error.
  void reject_unused() const {
    for (const auto& kv : values_)
      if (used_.count(kv.first) == 0) throw UsageError("unknown option --" + kv.first);
  }

 private:
  std::set<std::string> flags_;
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
  mutable std::vector<std::pair<std::string, std::string>> outputs_;  ///< (option, path) read by output()
  mutable std::set<std::string> used_;
};

/// An input file that is a directory: the error every reader gives, instead of "empty file" or a read error.
inline void refuse_directory(const std::string& path) {
  if (std::error_code ec; std::filesystem::is_directory(path, ec))
    throw UsageError(path + ": error: is a directory, not a file");
}

}  // namespace chatrl::bench
