// SPDX-License-Identifier: MIT
// json.hpp: a small JSON reader for chat-bench's own files (host only; allocates). parse() builds a Value
// tree keeping object members in file order; any syntax error throws UsageError "FILE:LINE:COL: error: ...".
// Numbers are read with strtod, so a value written with %.17g comes back bit for bit; JSON's null reads as
// NaN where a number is asked for (chat-bench writes NaN and infinities as null).
#pragma once

#include "cli.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

namespace chatrl::bench::json {

struct Value {
  enum class Kind { null, boolean, number, string, array, object };
  Kind kind = Kind::null;
  bool b = false;
  double num = 0;
  std::string str;
  std::vector<Value> items;                            // array
  std::vector<std::pair<std::string, Value>> members;  // object, in file order

  bool is(Kind k) const { return kind == k; }
  /// The member named key, or nullptr.
  const Value* find(const std::string& key) const {
    for (const auto& m : members)
      if (m.first == key) return &m.second;
    return nullptr;
  }
};

/// Canonical text of v (objects in their order, numbers as %.17g): equal values give equal text.
inline std::string dump(const Value& v) {
  switch (v.kind) {
    case Value::Kind::null: return "null";
    case Value::Kind::boolean: return v.b ? "true" : "false";
    case Value::Kind::number: {
      char b[40];
      std::snprintf(b, sizeof b, "%.17g", v.num);
      return b;
    }
    case Value::Kind::string: return "\"" + v.str + "\"";
    case Value::Kind::array: {
      std::string s = "[";
      for (std::size_t i = 0; i < v.items.size(); ++i) s += (i ? "," : "") + dump(v.items[i]);
      return s + "]";
    }
    case Value::Kind::object: {
      std::string s = "{";
      for (std::size_t i = 0; i < v.members.size(); ++i)
        s += (i ? "," : "") + std::string("\"") + v.members[i].first + "\":" + dump(v.members[i].second);
      return s + "}";
    }
  }
  return "";
}

namespace detail {

class Parser {
 public:
  Parser(const std::string& text, std::string name) : s_(text), name_(std::move(name)) {}

  Value document() {
    Value v = value(0);
    ws();
    if (i_ != s_.size()) fail("trailing characters after the JSON value");
    return v;
  }

 private:
  static constexpr int MAX_DEPTH = 64;

  [[noreturn]] void fail(const std::string& what) const {
    std::size_t line = 1, col = 1;
    for (std::size_t k = 0; k < i_ && k < s_.size(); ++k) {
      if (s_[k] == '\n') ++line, col = 1;
      else ++col;
    }
    throw UsageError(name_ + ":" + std::to_string(line) + ":" + std::to_string(col) + ": error: malformed JSON: " + what);
  }
  void ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }
  bool literal(const char* w) {
    std::size_t n = 0;
    while (w[n] != '\0') ++n;
    if (s_.compare(i_, n, w) != 0) return false;
    i_ += n;
    return true;
  }
  Value value(int depth) {
    if (depth > MAX_DEPTH) fail("nested deeper than 64 levels");
    ws();
    if (i_ >= s_.size()) fail("unexpected end of file");
    Value v;
    const char c = s_[i_];
    if (c == '{') {
      v.kind = Value::Kind::object;
      ++i_;
      ws();
      if (i_ < s_.size() && s_[i_] == '}') return ++i_, v;
      for (;;) {
        ws();
        if (i_ >= s_.size() || s_[i_] != '"') fail("expected a member name");
        std::string key = string();
        ws();
        if (i_ >= s_.size() || s_[i_] != ':') fail("expected ':'");
        ++i_;
        for (const auto& m : v.members)
          if (m.first == key) fail("duplicate member \"" + key + "\"");
        v.members.emplace_back(std::move(key), value(depth + 1));
        ws();
        if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
        if (i_ < s_.size() && s_[i_] == '}') return ++i_, v;
        fail("expected ',' or '}'");
      }
    }
    if (c == '[') {
      v.kind = Value::Kind::array;
      ++i_;
      ws();
      if (i_ < s_.size() && s_[i_] == ']') return ++i_, v;
      for (;;) {
        v.items.push_back(value(depth + 1));
        ws();
        if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
        if (i_ < s_.size() && s_[i_] == ']') return ++i_, v;
        fail("expected ',' or ']'");
      }
    }
    if (c == '"') {
      v.kind = Value::Kind::string;
      v.str = string();
      return v;
    }
    if (literal("true")) return v.kind = Value::Kind::boolean, v.b = true, v;
    if (literal("false")) return v.kind = Value::Kind::boolean, v;
    if (literal("null")) return v;
    if (c == '-' || (c >= '0' && c <= '9')) {
      // JSON's grammar: -? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?
      const std::size_t b = i_;
      if (s_[i_] == '-') ++i_;
      auto digits = [&] {
        const std::size_t d = i_;
        while (i_ < s_.size() && s_[i_] >= '0' && s_[i_] <= '9') ++i_;
        if (i_ == d) fail("expected a digit");
      };
      if (i_ < s_.size() && s_[i_] == '0') ++i_;
      else digits();
      if (i_ < s_.size() && s_[i_] == '.') ++i_, digits();
      if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
        ++i_;
        if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
        digits();
      }
      v.kind = Value::Kind::number;
      v.num = std::strtod(s_.substr(b, i_ - b).c_str(), nullptr);
      if (!std::isfinite(v.num)) fail("number out of range");
      return v;
    }
    fail(std::string("unexpected character '") + c + "'");
  }
  /// A string without escapes beyond \" \\ \/ \n \t (chat-bench writes none); other escapes are an error.
  std::string string() {
    ++i_;  // opening quote
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      const char c = s_[i_++];
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= s_.size()) break;
      const char e = s_[i_++];
      if (e == '"' || e == '\\' || e == '/') out += e;
      else if (e == 'n') out += '\n';
      else if (e == 't') out += '\t';
      else fail(std::string("unsupported escape '\\") + e + "'");
    }
    if (i_ >= s_.size()) fail("unterminated string");
    ++i_;
    return out;
  }

  const std::string& s_;
  std::string name_;
  std::size_t i_ = 0;
};

}  // namespace detail

/// Parses text; errors name `name` (the file) with line and column.
inline Value parse(const std::string& text, const std::string& name) { return detail::Parser(text, name).document(); }

/// Reads and parses a file; a missing or unreadable file is a UsageError naming it.
inline Value parse_file(const std::string& path) {
  refuse_directory(path);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw UsageError(path + ": error: cannot read");
  std::string text;
  char buf[65536];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  const bool bad = std::ferror(f) != 0;
  std::fclose(f);
  if (bad) throw UsageError(path + ": error: read failed");
  return parse(text, path);
}

/// Typed access that names the file and the member on failure.
class Reader {
 public:
  Reader(const Value& v, std::string file) : v_(v), file_(std::move(file)) {}
  const Value& at(const Value& obj, const std::string& key) const {
    const Value* m = obj.is(Value::Kind::object) ? obj.find(key) : nullptr;
    if (m == nullptr) fail("missing member \"" + key + "\"");
    return *m;
  }
  double number(const Value& obj, const std::string& key) const {
    const Value& m = at(obj, key);
    if (m.is(Value::Kind::null)) return std::nan("");
    if (!m.is(Value::Kind::number)) fail("member \"" + key + "\" is not a number");
    return m.num;
  }
  std::string string(const Value& obj, const std::string& key) const {
    const Value& m = at(obj, key);
    if (!m.is(Value::Kind::string)) fail("member \"" + key + "\" is not a string");
    return m.str;
  }
  std::vector<double> numbers(const Value& obj, const std::string& key) const {
    const Value& m = at(obj, key);
    if (!m.is(Value::Kind::array)) fail("member \"" + key + "\" is not an array");
    std::vector<double> out;
    for (const Value& x : m.items) {
      if (x.is(Value::Kind::null)) out.push_back(std::nan(""));
      else if (x.is(Value::Kind::number)) out.push_back(x.num);
      else fail("member \"" + key + "\" holds a non-number");
    }
    return out;
  }
  const Value& root() const { return v_; }
  const std::string& file() const { return file_; }
  [[noreturn]] void fail(const std::string& what) const { throw UsageError(file_ + ": error: " + what); }

 private:
  const Value& v_;
  std::string file_;
};

}  // namespace chatrl::bench::json
