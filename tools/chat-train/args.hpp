// SPDX-License-Identifier: MIT
// args.hpp: chat-train's option parser. `--name value` or `--name=value`; flags take no value; every option
// of a command is declared, so a typo is an error, never silently ignored. Host-only.
#pragma once

#include "chatrl/train/error.hpp"

#include <cctype>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace chat_train {

struct OptionSpec {
  std::string name;  ///< without the leading "--"
  bool flag = false; ///< takes no value
  std::string help;
};

class Args {
 public:
  Args(const std::vector<std::string>& argv, const std::vector<OptionSpec>& specs) {
    for (std::size_t i = 0; i < argv.size(); ++i) {
      const std::string& a = argv[i];
      if (a.rfind("--", 0) != 0) throw Error("unexpected argument '" + a + "' (options start with --)");
      std::string name = a.substr(2), value;
      bool has_value = false;
      const auto eq = name.find('=');
      if (eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        has_value = true;
      }
      if (name == "help") {
        help_ = true;
        continue;
      }
      const OptionSpec* spec = nullptr;
      for (const auto& s : specs)
        if (s.name == name) spec = &s;
      if (spec == nullptr) throw Error("unknown option '--" + name + "' (see --help)");
      if (spec->flag) {
        if (has_value) throw Error("option '--" + name + "' takes no value");
        value = "1";
      } else if (!has_value) {
        if (i + 1 >= argv.size()) throw Error("option '--" + name + "' needs a value");
        value = argv[++i];
      }
      if (!spec->flag && value.empty()) throw Error("option '--" + name + "' needs a value, got ''");
      if (values_.count(name) != 0) throw Error("option '--" + name + "' given twice");
      values_[name] = value;
    }
  }
  bool help() const { return help_; }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const {
    const auto it = values_.find(name);
    return it == values_.end() ? fallback : it->second;
  }
  std::string required(const std::string& name) const {
    if (!has(name)) throw Error("missing required option '--" + name + "' (see --help)");
    return get(name);
  }
  double number(const std::string& name, double fallback) const {
    if (!has(name)) return fallback;
    const std::string v = get(name);
    std::size_t used = 0;
    double d = 0;
    try {
      d = std::stod(v, &used);
    } catch (...) {
      used = 0;
    }
    if (used != v.size() || v.empty() || !(d == d) || std::isspace(static_cast<unsigned char>(v[0])))
      throw Error("option '--" + name + "' needs a number, got '" + v + "'");
    return d;
  }
  long long integer(const std::string& name, long long fallback, long long lo, long long hi) const {
    if (!has(name)) return fallback;
    const std::string v = get(name);
    std::size_t used = 0;
    long long n = 0;
    try {
      n = std::stoll(v, &used);
    } catch (...) {
      used = 0;
    }
    if (used != v.size() || v.empty() || std::isspace(static_cast<unsigned char>(v[0])))
      throw Error("option '--" + name + "' needs an integer, got '" + v + "'");
    if (n < lo || n > hi)
      throw Error("option '--" + name + "' must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return n;
  }

 private:
  std::map<std::string, std::string> values_;
  bool help_ = false;
};

inline std::string usage_text(const std::string& synopsis, const std::string& what, const std::vector<OptionSpec>& specs) {
  std::string s = "usage: " + synopsis + "\n" + what + "\noptions:\n";
  for (const auto& o : specs) {
    std::string left = "  --" + o.name + (o.flag ? "" : " V");
    if (left.size() < 24) left.resize(24, ' ');
    s += left + " " + o.help + "\n";
  }
  s += "  --help                 this text\n";
  return s;
}

}  // namespace chat_train
