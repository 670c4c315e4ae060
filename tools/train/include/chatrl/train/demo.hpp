// SPDX-License-Identifier: MIT
// demo.hpp: a demonstration (CHAT section 3, step 1): rows of numeric state features and the integer action
// the demonstrator took, with an optional episode number. Read from and written to two formats:
//   CSV  (chatrl-demo v1): first line `# chatrl-demo v1 domain=<name> features=<n> actions=<m>`, a header row,
//        a final `action` column, optional `episode` column, `#` comment lines, LF or CRLF, RFC 4180 quoting
//        within one line; tools/chat-train/README.md "Demonstration files" gives the full grammar.
//   ARFF (Weka): `% chatrl-demo v1 ...` comment, numeric attributes, a nominal class attribute last.
// Every malformed input throws chat_train::Error naming file, line and column. Host-only.
#pragma once

#include "chatrl/train/atomic_file.hpp"
#include "chatrl/train/error.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace chat_train {

inline constexpr std::size_t MAX_LINE_BYTES = std::size_t{1} << 20;  ///< longer lines are rejected (1 MiB)
inline constexpr std::size_t MAX_FEATURES = 1024;
inline constexpr std::size_t MAX_ACTIONS = 256;

struct Demo {
  std::string source;                                           ///< file it came from (for messages)
  std::string domain;                                           ///< meta `domain=`
  std::size_t num_actions = 0;                                  ///< meta `actions=`
  std::vector<std::string> feature_names;                       ///< header order
  std::vector<std::string> action_names;                        ///< ARFF class labels, else empty
  std::vector<std::pair<std::string, std::string>> extra_meta;  ///< other `key=value` of the meta line, in order
  bool has_episode = false;
  std::vector<double> x;           ///< rows x features, row-major
  std::vector<int> action;         ///< per row, in [0, num_actions)
  std::vector<long long> episode;  ///< per row when has_episode
  std::vector<std::size_t> line;   ///< per row: its line in `source`
  std::vector<std::uint32_t> col;  ///< per value of x: its column in `source` (for messages)

  std::size_t num_features() const { return feature_names.size(); }
  std::size_t rows() const { return action.size(); }
  double at(std::size_t r, std::size_t j) const { return x[r * num_features() + j]; }
  const double* row(std::size_t r) const { return x.data() + r * num_features(); }
};

namespace detail {

/// Streams a file line by line (LF; one trailing CR is dropped; a UTF-8 byte-order mark before the first line is
/// skipped) and never holds more than one line, so a 1 GB line costs 1 MiB of memory before it is rejected.
class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path) {
    if (std::error_code ec; std::filesystem::is_directory(path, ec))
      throw Error(path, 1, 1, "is a directory, not a file");
    errno = 0;
    in_.open(path, std::ios::binary);
    if (!in_) {
      const int e = errno;
      throw Error(path, 1, 1, std::string("cannot open file: ") + (e != 0 ? std::strerror(e) : "unknown reason"));
    }
  }
  /// The next line, without its end of line; false at the end of the file.
  bool next(std::string& out) {
    out.clear();
    if (eof_) return false;
    ++line_;
    bool any = false;
    for (;;) {
      if (pos_ == len_) {
        in_.read(buf_.data(), static_cast<std::streamsize>(buf_.size()));
        len_ = static_cast<std::size_t>(in_.gcount());
        pos_ = 0;
        if (len_ == 0) {
          eof_ = true;
          if (!any) {
            --line_;
            return false;
          }
          break;
        }
      }
      any = true;
      const char* begin = buf_.data() + pos_;
      const char* end = buf_.data() + len_;
      const char* nl = std::find(begin, end, '\n');
      const auto take = static_cast<std::size_t>(nl - begin);
      if (out.size() + take > MAX_LINE_BYTES)
        throw Error(path_, line_, MAX_LINE_BYTES + 1, "line longer than " + std::to_string(MAX_LINE_BYTES) + " bytes");
      out.append(begin, take);
      pos_ += take;
      if (nl != end) {
        ++pos_;
        break;
      }
    }
    total_ += out.size();
    if (!out.empty() && out.back() == '\r') out.pop_back();
    if (line_ == 1 && out.compare(0, 3, "\xEF\xBB\xBF") == 0) out.erase(0, 3);  // a UTF-8 byte-order mark
    return true;
  }
  std::size_t line_number() const { return line_; }
  /// Bytes read so far, end-of-line characters excluded.
  std::size_t total_bytes() const { return total_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::array<char, 65536> buf_{};
  std::size_t pos_ = 0, len_ = 0, line_ = 0, total_ = 0;
  bool eof_ = false;
};

struct Field {
  std::string text;
  std::size_t col = 1;  ///< 1-based column of the field's first character (its quote, if quoted)
  bool quoted = false;
};

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

/// Rejects control characters (other than tab) anywhere on a line.
inline void check_bytes(const std::string& file, std::size_t line_no, std::string_view s) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if ((c < 0x20 && c != '\t') || c == 0x7F) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(c));
      throw Error(file, line_no, i + 1, std::string("unexpected control character ") + hex);
    }
  }
}

/// Splits one line at `sep` with RFC 4180 quoting by `quote` ('"' in CSV; ARFF also allows '\''). Blanks around
/// a field are dropped; inside quotes, a doubled quote is a literal quote; a field never spans lines.
inline std::vector<Field> split_fields(const std::string& file, std::size_t line_no, std::string_view s,
                                       const char* quotes = "\"") {
  std::vector<Field> out;
  std::size_t i = 0;
  for (;;) {
    while (i < s.size() && is_blank(s[i])) ++i;
    Field f;
    f.col = i + 1;
    if (i < s.size() && std::strchr(quotes, s[i]) != nullptr) {
      const char q = s[i];
      f.quoted = true;
      ++i;
      for (;;) {
        if (i >= s.size()) throw Error(file, line_no, f.col, "unterminated quoted field (a field cannot span lines)");
        if (s[i] == q) {
          if (i + 1 < s.size() && s[i + 1] == q) {
            f.text.push_back(q);
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        f.text.push_back(s[i++]);
      }
      while (i < s.size() && is_blank(s[i])) ++i;
      if (i < s.size() && s[i] != ',')
        throw Error(file, line_no, i + 1, "expected ',' after a closing quote");
    } else {
      const std::size_t start = i;
      while (i < s.size() && s[i] != ',') {
        if (std::strchr(quotes, s[i]) != nullptr)
          throw Error(file, line_no, i + 1, "quote inside an unquoted field (quote the whole field)");
        ++i;
      }
      f.text = std::string(trim(s.substr(start, i - start)));
    }
    out.push_back(std::move(f));
    if (i >= s.size()) break;
    ++i;  // the comma
  }
  return out;
}

/// A finite double in the whole field (from_chars grammar, plus an optional leading '+').
inline double parse_number(const std::string& file, std::size_t line_no, const Field& f) {
  std::string_view t = f.text;
  if (t.empty()) throw Error(file, line_no, f.col, "empty field where a number is expected");
  std::string_view body = t;
  if (body.front() == '+') body.remove_prefix(1);
  double v = 0;
  const auto r = std::from_chars(body.data(), body.data() + body.size(), v, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range)
    throw Error(file, line_no, f.col, "number out of the range of a double: '" + f.text + "'");
  if (r.ec != std::errc() || r.ptr != body.data() + body.size() || body.empty() ||
      (t.front() == '+' && (body.front() == '-' || body.front() == '+')))
    throw Error(file, line_no, f.col, "not a number: '" + f.text + "'");
  if (!std::isfinite(v)) throw Error(file, line_no, f.col, "not a finite number: '" + f.text + "'");
  return v;
}

/// An integer in [lo, hi] written without a fraction or exponent.
inline long long parse_integer(const std::string& file, std::size_t line_no, const Field& f, long long lo,
                               long long hi, const std::string& what) {
  const std::string& t = f.text;
  long long v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
    throw Error(file, line_no, f.col, what + " must be an integer, got '" + t + "'");
  if (v < lo || v > hi)
    throw Error(file, line_no, f.col,
                what + " " + t + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

/// A column name quoted for CSV when it needs it (comma, quote, outer blanks, leading '#').
inline std::string quote_csv(const std::string& s) {
  bool need = s.empty() || is_blank(s.front()) || is_blank(s.back()) || s.front() == '#';
  for (char c : s)
    if (c == ',' || c == '"') need = true;
  if (!need) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o.push_back('"');
    o.push_back(c);
  }
  return o + "\"";
}

/// Shortest text that reads back as the same double (std::to_chars round trip).
inline std::string format_double(double v) {
  std::array<char, 64> b{};
  const auto r = std::to_chars(b.data(), b.data() + b.size(), v);
  return std::string(b.data(), r.ptr);
}

inline bool is_domain_name(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

/// Parses the words after `chatrl-demo` on a meta line (CSV `#` or ARFF `%`) into demo's meta fields.
inline void parse_meta(const std::string& file, std::size_t line_no, const std::string& text, std::size_t offset,
                       Demo& d, std::size_t& features) {
  // text is the whole line; offset is where "chatrl-demo" starts.
  std::vector<std::pair<std::string, std::size_t>> words;
  for (std::size_t i = offset; i < text.size();) {
    while (i < text.size() && is_blank(text[i])) ++i;
    const std::size_t start = i;
    while (i < text.size() && !is_blank(text[i])) ++i;
    if (i > start) words.emplace_back(text.substr(start, i - start), start + 1);
  }
  if (words.size() < 2 || words[0].first != "chatrl-demo")
    throw Error(file, line_no, offset + 1, "expected 'chatrl-demo v1 domain=<name> features=<n> actions=<m>'");
  if (words[1].first != "v1")
    throw Error(file, line_no, words[1].second,
                "unsupported demonstration format '" + words[1].first + "' (this chat-train reads v1)");
  bool got_domain = false, got_features = false, got_actions = false;
  for (std::size_t w = 2; w < words.size(); ++w) {
    const std::string& word = words[w].first;
    const std::size_t col = words[w].second;
    const std::size_t eq = word.find('=');
    if (eq == std::string::npos || eq == 0) throw Error(file, line_no, col, "expected key=value, got '" + word + "'");
    const std::string key = word.substr(0, eq), value = word.substr(eq + 1);
    Field vf{value, col + eq + 1, false};
    auto dup = [&](bool seen) {
      if (seen) throw Error(file, line_no, col, "duplicate key '" + key + "' on the chatrl-demo line");
    };
    if (key == "domain") {
      dup(got_domain);
      got_domain = true;
      if (!is_domain_name(value))
        throw Error(file, line_no, vf.col, "domain must be 1-64 letters, digits, '_' or '-', got '" + value + "'");
      d.domain = value;
    } else if (key == "features") {
      dup(got_features);
      got_features = true;
      features = static_cast<std::size_t>(
          parse_integer(file, line_no, vf, 1, static_cast<long long>(MAX_FEATURES), "features"));
    } else if (key == "actions") {
      dup(got_actions);
      got_actions = true;
      d.num_actions = static_cast<std::size_t>(
          parse_integer(file, line_no, vf, 1, static_cast<long long>(MAX_ACTIONS), "actions"));
    } else {
      for (const auto& kv : d.extra_meta) dup(kv.first == key);
      d.extra_meta.emplace_back(key, value);
    }
  }
  const std::size_t end_col = text.size() + 1;
  if (!got_domain) throw Error(file, line_no, end_col, "missing domain=<name> on the chatrl-demo line");
  if (!got_features) throw Error(file, line_no, end_col, "missing features=<n> on the chatrl-demo line");
  if (!got_actions) throw Error(file, line_no, end_col, "missing actions=<m> on the chatrl-demo line");
}

inline std::string meta_words(const Demo& d) {
  std::string s = "chatrl-demo v1 domain=" + d.domain + " features=" + std::to_string(d.num_features()) +
                  " actions=" + std::to_string(d.num_actions);
  for (const auto& kv : d.extra_meta) s += " " + kv.first + "=" + kv.second;
  return s;
}

/// Writes `content` to `path` through `path.tmp`, fsync and a rename (atomic_file.hpp), so a failure never
/// leaves a partial file and never touches an existing one; a failure is a located error naming `path`.
inline void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string why = chatrl::host_io::write_file_atomic(path, content, "chat-train");
  if (!why.empty()) throw Error(path, 1, 1, why);
}

inline bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) == b; });
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------------- CSV

/// Reads a chatrl-demo v1 CSV file. Throws Error on the first problem.
inline Demo read_csv(const std::string& path) {
  detail::LineReader in(path);
  Demo d;
  d.source = path;
  std::string text;
  if (!in.next(text)) throw Error(path, 1, 1, "empty file (expected '# chatrl-demo v1 domain=... features=... actions=...')");
  detail::check_bytes(path, 1, text);
  std::size_t features = 0;
  {
    std::size_t i = 0;
    while (i < text.size() && detail::is_blank(text[i])) ++i;
    if (i >= text.size() || text[i] != '#')
      throw Error(path, 1, i + 1, "the first line must be '# chatrl-demo v1 domain=<name> features=<n> actions=<m>'");
    ++i;
    while (i < text.size() && detail::is_blank(text[i])) ++i;
    detail::parse_meta(path, 1, text, i, d, features);
  }
  // Header row: the first line that is neither blank nor a comment.
  std::vector<detail::Field> header;
  std::size_t header_line = 0;
  std::vector<std::pair<long long, std::string>> labels;  // `# action <i> = <label>` comments (to_csv writes them)
  while (in.next(text)) {
    detail::check_bytes(path, in.line_number(), text);
    const std::string_view t = detail::trim(text);
    if (!t.empty() && t.front() == '#') {
      const std::string_view c = detail::trim(t.substr(1));
      const auto eq = c.find(" = ");
      if (c.rfind("action ", 0) == 0 && eq != std::string_view::npos) {
        long long id = -1;
        const std::string_view num = detail::trim(c.substr(7, eq - 7));
        const auto r = std::from_chars(num.data(), num.data() + num.size(), id);
        if (r.ec == std::errc() && r.ptr == num.data() + num.size())
          labels.emplace_back(id, std::string(detail::trim(c.substr(eq + 3))));
      }
      continue;
    }
    if (t.empty()) continue;
    header_line = in.line_number();
    header = detail::split_fields(path, header_line, text);
    break;
  }
  if (header_line == 0)
    throw Error(path, in.line_number() + 1, 1, "missing header row (feature names, then 'action')");
  std::size_t episode_col = header.size();
  for (std::size_t c = 0; c < header.size(); ++c) {
    const auto& h = header[c];
    if (h.text.empty()) throw Error(path, header_line, h.col, "empty column name");
    for (std::size_t p = 0; p < c; ++p)
      if (header[p].text == h.text)
        throw Error(path, header_line, h.col,
                    "duplicate column name '" + h.text + "' (first at column " + std::to_string(header[p].col) + ")");
    if (h.text == "action" && c + 1 != header.size())
      throw Error(path, header_line, h.col, "'action' must be the last column");
    if (h.text == "episode") episode_col = c;
  }
  if (header.back().text != "action")
    throw Error(path, header_line, header.back().col, "the last column must be 'action', got '" + header.back().text + "'");
  bool labels_complete = labels.size() == d.num_actions;
  for (std::size_t a = 0; a < labels.size() && labels_complete; ++a)
    labels_complete = labels[a].first == static_cast<long long>(a);
  if (labels_complete)
    for (auto& l : labels) d.action_names.push_back(std::move(l.second));
  d.has_episode = episode_col < header.size();
  for (std::size_t c = 0; c + 1 < header.size(); ++c)
    if (c != episode_col) d.feature_names.push_back(header[c].text);
  if (d.feature_names.size() != features)
    throw Error(path, header_line, 1,
                "header names " + std::to_string(d.feature_names.size()) + " features but the first line says features=" +
                    std::to_string(features));
  const long long max_action = static_cast<long long>(d.num_actions) - 1;
  while (in.next(text)) {
    const std::size_t ln = in.line_number();
    detail::check_bytes(path, ln, text);
    const std::string_view t = detail::trim(text);
    if (t.empty() || t.front() == '#') continue;
    const auto fields = detail::split_fields(path, ln, text);
    if (fields.size() != header.size()) {
      const std::size_t col = fields.size() > header.size() ? fields[header.size()].col : text.size() + 1;
      throw Error(path, ln, col,
                  "expected " + std::to_string(header.size()) + " columns (as the header), got " +
                      std::to_string(fields.size()));
    }
    for (std::size_t c = 0; c + 1 < fields.size(); ++c) {
      if (c == episode_col) {
        d.episode.push_back(detail::parse_integer(path, ln, fields[c], 0, (1LL << 53), "episode"));
      } else {
        d.x.push_back(detail::parse_number(path, ln, fields[c]));
        d.col.push_back(static_cast<std::uint32_t>(fields[c].col));
      }
    }
    const auto& af = fields.back();
    long long a = 0;
    {
      const std::string& s = af.text;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), a);
      if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
        throw Error(path, ln, af.col, "action must be an integer id, got '" + s + "'");
      if (a < 0 || a > max_action)
        throw Error(path, ln, af.col,
                    "unknown action id " + s + " (actions=" + std::to_string(d.num_actions) + ": ids 0.." +
                        std::to_string(max_action) + ")");
    }
    d.action.push_back(static_cast<int>(a));
    d.line.push_back(ln);
  }
  return d;
}

/// The canonical CSV text of a demonstration (what write_csv writes): the meta line, `# action i = label`
/// comments when the demo has labels, the header (`episode` first), one row per line, LF.
inline std::string to_csv(const Demo& d) {
  std::string s = "# " + detail::meta_words(d) + "\n";
  for (std::size_t a = 0; a < d.action_names.size(); ++a)
    s += "# action " + std::to_string(a) + " = " + d.action_names[a] + "\n";
  if (d.has_episode) s += "episode,";
  for (const auto& n : d.feature_names) s += detail::quote_csv(n) + ",";
  s += "action\n";
  for (std::size_t r = 0; r < d.rows(); ++r) {
    if (d.has_episode) s += std::to_string(d.episode[r]) + ",";
    for (std::size_t j = 0; j < d.num_features(); ++j) s += detail::format_double(d.at(r, j)) + ",";
    s += std::to_string(d.action[r]) + "\n";
  }
  return s;
}

inline void write_csv(const Demo& d, const std::string& path) { detail::write_file_atomically(path, to_csv(d)); }

// --------------------------------------------------------------------------------------------------- ARFF

namespace detail {

inline std::string lower(std::string_view s) {
  std::string o(s);
  for (char& c : o) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return o;
}

inline std::string quote_arff(const std::string& s) {
  bool need = s.empty();
  for (char c : s)
    if (c == ' ' || c == '\t' || c == ',' || c == '\'' || c == '"' || c == '{' || c == '}' || c == '%' || c == '\\')
      need = true;
  if (!need) return s;
  std::string o = "'";
  for (char c : s) {
    if (c == '\'' || c == '\\') o.push_back('\\');
    o.push_back(c);
  }
  return o + "'";
}

/// Reads one ARFF token (a name, possibly quoted with ' or " and backslash escapes) starting at i.
inline std::string arff_token(const std::string& file, std::size_t ln, const std::string& s, std::size_t& i) {
  while (i < s.size() && is_blank(s[i])) ++i;
  if (i >= s.size()) throw Error(file, ln, i + 1, "expected a name");
  std::string out;
  if (s[i] == '\'' || s[i] == '"') {
    const char q = s[i];
    const std::size_t col = i + 1;
    ++i;
    for (;;) {
      if (i >= s.size()) throw Error(file, ln, col, "unterminated quoted name");
      if (s[i] == '\\' && i + 1 < s.size()) {
        out.push_back(s[i + 1]);
        i += 2;
        continue;
      }
      if (s[i] == q) {
        ++i;
        break;
      }
      out.push_back(s[i++]);
    }
    return out;
  }
  while (i < s.size() && !is_blank(s[i]) && s[i] != '{' && s[i] != ',' && s[i] != '}') out.push_back(s[i++]);
  return out;
}

}  // namespace detail

/// Reads a Weka ARFF file: numeric attributes (numeric, real, integer) and a nominal class attribute last. An
/// attribute named `episode` becomes the episode column. Class labels map to action ids in declaration order;
/// with a `% chatrl-demo v1 ...` comment the meta line is taken from it, otherwise domain = the relation name.
inline Demo read_arff(const std::string& path) {
  detail::LineReader in(path);
  Demo d;
  d.source = path;
  std::string text;
  std::size_t meta_features = 0;
  bool have_meta = false, in_data = false;
  std::string relation;
  struct Attr {
    std::string name;
    bool nominal = false;
    std::vector<std::string> values;
    std::size_t line = 0, col = 0;
  };
  std::vector<Attr> attrs;
  std::size_t episode_index = SIZE_MAX;
  bool any = false;
  while (in.next(text)) {
    any = true;
    const std::size_t ln = in.line_number();
    detail::check_bytes(path, ln, text);
    std::size_t i = 0;
    while (i < text.size() && detail::is_blank(text[i])) ++i;
    if (i >= text.size()) continue;
    if (text[i] == '%') {
      std::size_t j = i + 1;
      while (j < text.size() && detail::is_blank(text[j])) ++j;
      if (!have_meta && !in_data && text.compare(j, 11, "chatrl-demo") == 0) {
        detail::parse_meta(path, ln, text, j, d, meta_features);
        have_meta = true;
      }
      continue;
    }
    if (!in_data) {
      if (text[i] != '@') throw Error(path, ln, i + 1, "expected @relation, @attribute or @data");
      std::size_t k = i + 1;
      while (k < text.size() && !detail::is_blank(text[k])) ++k;
      const std::string kw = detail::lower(std::string_view(text).substr(i, k - i));
      if (kw == "@relation") {
        relation = detail::arff_token(path, ln, text, k);
      } else if (kw == "@attribute") {
        Attr a;
        a.line = ln;
        while (k < text.size() && detail::is_blank(text[k])) ++k;
        a.col = k + 1;
        a.name = detail::arff_token(path, ln, text, k);
        for (const auto& p : attrs)
          if (p.name == a.name)
            throw Error(path, ln, a.col, "duplicate attribute '" + a.name + "' (first on line " + std::to_string(p.line) + ")");
        while (k < text.size() && detail::is_blank(text[k])) ++k;
        if (k < text.size() && text[k] == '{') {
          a.nominal = true;
          const std::size_t close = text.find('}', k);
          if (close == std::string::npos) throw Error(path, ln, k + 1, "unterminated nominal value list");
          const auto vals = detail::split_fields(path, ln, std::string_view(text).substr(k + 1, close - k - 1), "'\"");
          for (const auto& v : vals) {
            if (v.text.empty()) throw Error(path, ln, k + 1 + v.col, "empty nominal value");
            a.values.push_back(v.text);
          }
        } else {
          const std::size_t tcol = k + 1;
          std::size_t e = k;
          while (e < text.size() && !detail::is_blank(text[e])) ++e;
          const std::string type = detail::lower(std::string_view(text).substr(k, e - k));
          if (type != "numeric" && type != "real" && type != "integer")
            throw Error(path, ln, tcol,
                        "attribute type '" + text.substr(k, e - k) + "' is not supported (numeric features, nominal class)");
        }
        attrs.push_back(std::move(a));
      } else if (kw == "@data") {
        if (attrs.size() < 2) throw Error(path, ln, i + 1, "@data before at least one feature and the class attribute");
        const Attr& cls = attrs.back();
        if (!cls.nominal) throw Error(path, cls.line, cls.col, "the last attribute must be the nominal class (the action)");
        for (std::size_t a = 0; a + 1 < attrs.size(); ++a) {
          if (attrs[a].nominal)
            throw Error(path, attrs[a].line, attrs[a].col,
                        "nominal attribute '" + attrs[a].name + "' is not supported: state features are numeric");
          if (attrs[a].name == "episode") {
            episode_index = a;
          } else {
            d.feature_names.push_back(attrs[a].name);
          }
        }
        d.has_episode = episode_index != SIZE_MAX;
        if (have_meta) {
          if (meta_features != d.feature_names.size())
            throw Error(path, ln, i + 1,
                        std::to_string(d.feature_names.size()) + " feature attributes but the chatrl-demo line says features=" +
                            std::to_string(meta_features));
          if (d.num_actions != cls.values.size())
            throw Error(path, cls.line, cls.col,
                        "class attribute has " + std::to_string(cls.values.size()) +
                            " values but the chatrl-demo line says actions=" + std::to_string(d.num_actions));
        } else {
          std::string dom;
          for (char c : relation) dom.push_back(std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_');
          d.domain = dom.empty() ? "arff" : dom.substr(0, 64);
          d.num_actions = cls.values.size();
          if (d.feature_names.size() > MAX_FEATURES) throw Error(path, ln, 1, "too many features");
          if (d.num_actions > MAX_ACTIONS) throw Error(path, cls.line, cls.col, "too many class values");
        }
        // Labels "0".."m-1" in order are plain ids; anything else is kept as names.
        bool plain = true;
        for (std::size_t v = 0; v < cls.values.size(); ++v) plain = plain && cls.values[v] == std::to_string(v);
        if (!plain) d.action_names = cls.values;
        in_data = true;
      } else {
        throw Error(path, ln, i + 1, "unknown keyword '" + text.substr(i, k - i) + "'");
      }
      continue;
    }
    if (text[i] == '{') throw Error(path, ln, i + 1, "sparse ARFF rows are not supported");
    const auto fields = detail::split_fields(path, ln, text, "'\"");
    if (fields.size() != attrs.size())
      throw Error(path, ln, fields.size() > attrs.size() ? fields[attrs.size()].col : text.size() + 1,
                  "expected " + std::to_string(attrs.size()) + " values (one per attribute), got " +
                      std::to_string(fields.size()));
    for (std::size_t c = 0; c < fields.size(); ++c)
      if (!fields[c].quoted && fields[c].text == "?")
        throw Error(path, ln, fields[c].col, "missing values ('?') are not supported");
    for (std::size_t c = 0; c + 1 < fields.size(); ++c) {
      if (c == episode_index) {
        d.episode.push_back(detail::parse_integer(path, ln, fields[c], 0, (1LL << 53), "episode"));
      } else {
        d.x.push_back(detail::parse_number(path, ln, fields[c]));
        d.col.push_back(static_cast<std::uint32_t>(fields[c].col));
      }
    }
    const auto& cls = attrs.back();
    const auto& f = fields.back();
    const auto it = std::find(cls.values.begin(), cls.values.end(), f.text);
    if (it == cls.values.end())
      throw Error(path, ln, f.col, "unknown action '" + f.text + "' (not a value of the class attribute)");
    d.action.push_back(static_cast<int>(it - cls.values.begin()));
    d.line.push_back(ln);
  }
  if (!any) throw Error(path, 1, 1, "empty file (expected @relation, @attribute ..., @data)");
  if (!in_data) throw Error(path, in.line_number() + 1, 1, "missing @data section");
  return d;
}

/// The canonical ARFF text: `% chatrl-demo v1 ...`, @relation <domain>, @attribute lines (episode first when
/// present), the class as `@attribute action {0,...,m-1}` (or the labels), @data rows.
inline std::string to_arff(const Demo& d) {
  std::string s = "% " + detail::meta_words(d) + "\n";
  s += "@relation " + detail::quote_arff(d.domain) + "\n\n";
  if (d.has_episode) s += "@attribute episode numeric\n";
  for (const auto& n : d.feature_names) s += "@attribute " + detail::quote_arff(n) + " numeric\n";
  s += "@attribute action {";
  for (std::size_t a = 0; a < d.num_actions; ++a) {
    if (a) s += ",";
    s += d.action_names.empty() ? std::to_string(a) : detail::quote_arff(d.action_names[a]);
  }
  s += "}\n\n@data\n";
  for (std::size_t r = 0; r < d.rows(); ++r) {
    if (d.has_episode) s += std::to_string(d.episode[r]) + ",";
    for (std::size_t j = 0; j < d.num_features(); ++j) s += detail::format_double(d.at(r, j)) + ",";
    s += d.action_names.empty() ? std::to_string(d.action[r])
                                : detail::quote_arff(d.action_names[static_cast<std::size_t>(d.action[r])]);
    s += "\n";
  }
  return s;
}

inline void write_arff(const Demo& d, const std::string& path) { detail::write_file_atomically(path, to_arff(d)); }

/// Reads either format, chosen by the file name (.arff is ARFF, anything else CSV).
inline Demo read_demo(const std::string& path) {
  return detail::ends_with(path, ".arff") ? read_arff(path) : read_csv(path);
}
inline void write_demo(const Demo& d, const std::string& path) {
  if (detail::ends_with(path, ".arff")) {
    write_arff(d, path);
  } else {
    write_csv(d, path);
  }
}

}  // namespace chat_train
