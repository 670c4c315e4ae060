// SPDX-License-Identifier: MIT
// keepaway_rcg.hpp: the soccer server's text game log (.rcg, version 5; the data README's ".rcg" section) for
// chatrl's Keepaway and for the real server's logs (host only). The per-episode statistics computed from it are
// in keepaway_rcg_stats.hpp.
//   - RcgWriter: a Game::cycle observer that streams chatrl's run as a game log (header, then one show line per
//     cycle with all 22 slots), through FILE.tmp, staged for the command's other outputs, so the standard soccer
//     monitor replays it.
//   - format_show_line / parse_show_line: one show line; positions and velocities rounded to 0.0001 and body
//     angles to 0.001 as the server writes them, so parse(format(x)) is what a reader of chatrl's log sees.
//   - read_rcg / read_kwy: a whole log (plain or gzip) and its episode list; malformed or truncated input throws
//     UsageError "file:line: error: ...".
#pragma once

#include "cli.hpp"
#include "gunzip.hpp"

#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/domains/keepaway/rcg.hpp"
#include "chatrl/train/atomic_file.hpp"

#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace chatrl::bench::rcg {

namespace ka = chatrl::domains::keepaway;

/// One active player of a show line.
struct ShowPlayer {
  bool keeper = true;  ///< left team (keepers) or right (takers)
  int unum = 0;        ///< uniform number, 1..11
  std::uint32_t flags = 0;
  double x = 0, y = 0, vx = 0, vy = 0, body_deg = 0;
  std::uint32_t kicks = 0, dashes = 0, turns = 0;
};

/// One show line: the cycle, the ball, the active players (left team first, by uniform number).
struct Show {
  std::int64_t time = 0;
  double bx = 0, by = 0, bvx = 0, bvy = 0;
  std::vector<ShowPlayer> players;
};

/// The server's numbers: rounded to `step` (0.0001 m, 0.001 degrees), at most 6 significant digits, no
/// trailing zeros, "-0" kept as the server's iostreams print it.
inline double quantize(double v, double step) { return std::round(v / step) * step; }

inline void append_number(std::string& out, double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  out += b;
}

/// Appends "(show T ...)\n" with all 22 slots: the given players in theirs, the rest as the server lists
/// unconnected slots (state 0, x = -3n on the left and 3n on the right, y = -37).
inline void format_show_line(std::string& out, const Show& s) {
  out += "(show ";
  out += std::to_string(s.time);
  out += " ((b) ";
  append_number(out, s.bx);
  out += ' ';
  append_number(out, s.by);
  out += ' ';
  append_number(out, s.bvx);
  out += ' ';
  append_number(out, s.bvy);
  out += ')';
  for (int side = 0; side < 2; ++side) {
    const bool keeper = side == 0;
    for (int n = 1; n <= 11; ++n) {
      const ShowPlayer* p = nullptr;
      for (const ShowPlayer& q : s.players)
        if (q.keeper == keeper && q.unum == n) p = &q;
      out += keeper ? " ((l " : " ((r ";
      out += std::to_string(n);
      out += ") 0 ";
      if (p == nullptr) {
        out += "0 ";
        out += std::to_string(keeper ? -3 * n : 3 * n);
        out += " -37 0 0 0 0 (v h 360) (s 8000 1 1 130600) (c 0 0 0 0 0 0 0 0 0 0 0))";
        continue;
      }
      char flags[16];
      std::snprintf(flags, sizeof flags, "0x%x ", static_cast<unsigned>(p->flags));
      out += flags;
      for (double v : {p->x, p->y, p->vx, p->vy, p->body_deg}) {
        append_number(out, v);
        out += ' ';
      }
      out += "0 (v h 360) (s 8000 1 1 130600) (c ";
      out += std::to_string(p->kicks) + ' ' + std::to_string(p->dashes) + ' ' + std::to_string(p->turns);
      out += " 0 0 0 0 0 0 0 0))";
    }
  }
  out += ")\n";
}

/// The show of chatrl's world after a cycle, with the observer's counters, rounded as the server writes it.
template <class S>
Show show_of(const ka::World<S>& w, const std::array<ka::RcgCounters, ka::NUM_PLAYERS>& c) {
  constexpr double M = 1e-4, DEG = 1e-3, DEG_PER_RAD = 57.295779513082320877;  // 180 / pi
  Show s;
  s.time = w.time;
  s.bx = quantize(w.ball.pos.x.to_double(), M);
  s.by = quantize(w.ball.pos.y.to_double(), M);
  s.bvx = quantize(w.ball.vel.x.to_double(), M);
  s.bvy = quantize(w.ball.vel.y.to_double(), M);
  for (int i = 0; i < ka::NUM_PLAYERS; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const ka::Body<S>& b = w.players[k];
    ShowPlayer p;
    p.keeper = i < ka::NUM_KEEPERS;
    p.unum = p.keeper ? i + 1 : i - ka::NUM_KEEPERS + 1;
    p.flags = c[k].flags;
    p.x = quantize(b.pos.x.to_double(), M);
    p.y = quantize(b.pos.y.to_double(), M);
    p.vx = quantize(b.vel.x.to_double(), M);
    p.vy = quantize(b.vel.y.to_double(), M);
    p.body_deg = quantize(b.angle.to_double() * DEG_PER_RAD, DEG);
    p.kicks = c[k].kicks;
    p.dashes = c[k].dashes;
    p.turns = c[k].turns;
    s.players.push_back(p);
  }
  return s;
}

// ---- reading ----

namespace detail {

/// A cursor over one line, with the file and line for its errors.
class Cursor {
 public:
  Cursor(std::string_view text, const std::string& file, std::size_t line) : t_(text), file_(file), line_(line) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw UsageError(file_ + ":" + std::to_string(line_) + ": error: " + what);
  }
  void skip_space() {
    while (i_ < t_.size() && t_[i_] == ' ') ++i_;
  }
  bool at(char c) {
    skip_space();
    return i_ < t_.size() && t_[i_] == c;
  }
  void expect(char c) {
    if (!at(c)) fail(std::string("expected '") + c + "' at column " + std::to_string(i_ + 1));
    ++i_;
  }
  std::string_view atom() {
    skip_space();
    const std::size_t b = i_;
    while (i_ < t_.size() && t_[i_] != ' ' && t_[i_] != '(' && t_[i_] != ')') ++i_;
    if (b == i_) fail("expected a value at column " + std::to_string(b + 1));
    return t_.substr(b, i_ - b);
  }
  void expect_word(std::string_view w) {
    const std::string_view a = atom();
    if (a != w) fail("expected '" + std::string(w) + "', got '" + std::string(a) + "'");
  }
  double number() {
    const std::string s(atom());
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) fail("bad number '" + s + "'");
    return v;
  }
  std::int64_t integer(int base = 10) {
    const std::string s(atom());
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(s.c_str(), &end, base);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) fail("bad integer '" + s + "'");
    return v;
  }
  std::uint32_t counter() {
    const std::int64_t v = integer();
    if (v < 0 || v > 0xffffffffLL) fail("bad counter " + std::to_string(v));
    return static_cast<std::uint32_t>(v);
  }
  /// Skips one balanced "( ... )" group.
  void skip_group() {
    expect('(');
    int depth = 1;
    while (i_ < t_.size() && depth > 0) {
      if (t_[i_] == '(') ++depth;
      if (t_[i_] == ')') --depth;
      ++i_;
    }
    if (depth != 0) fail("unbalanced parentheses");
  }
  bool done() {
    skip_space();
    return i_ == t_.size();
  }

 private:
  std::string_view t_;
  const std::string& file_;
  std::size_t line_;
  std::size_t i_ = 0;
};

}  // namespace detail

/// Parses one "(show T ...)" line (without its newline). Unconnected slots (state 0) are left out.
inline Show parse_show_line(std::string_view line, const std::string& file, std::size_t lineno) {
  detail::Cursor c(line, file, lineno);
  Show s;
  c.expect('(');
  c.expect_word("show");
  s.time = c.integer();
  c.expect('(');
  c.expect('(');
  c.expect_word("b");
  c.expect(')');
  s.bx = c.number();
  s.by = c.number();
  s.bvx = c.number();
  s.bvy = c.number();
  c.expect(')');
  while (c.at('(')) {
    c.expect('(');
    c.expect('(');
    const std::string_view side = c.atom();
    if (side != "l" && side != "r") c.fail("expected a team side l or r, got '" + std::string(side) + "'");
    ShowPlayer p;
    p.keeper = side == "l";
    const std::int64_t unum = c.integer();
    if (unum < 1 || unum > 11) c.fail("uniform number " + std::to_string(unum) + " outside 1..11");
    p.unum = static_cast<int>(unum);
    c.expect(')');
    (void)c.integer();  // player type
    const std::int64_t flags = c.integer(16);
    if (flags < 0 || flags > 0xffffffffLL) c.fail("bad state flags");
    p.flags = static_cast<std::uint32_t>(flags);
    p.x = c.number();
    p.y = c.number();
    p.vx = c.number();
    p.vy = c.number();
    p.body_deg = c.number();
    (void)c.number();  // neck
    // (v h 360) (s ...) and, for the counters, (c kick dash turn ...); tolerant of extra groups.
    bool have_counters = false;
    while (c.at('(')) {
      c.expect('(');
      const std::string_view tag = c.atom();
      if (tag == "c") {
        p.kicks = c.counter();
        p.dashes = c.counter();
        p.turns = c.counter();
        while (!c.at(')')) (void)c.atom();
        have_counters = true;
      } else {
        while (!c.at(')')) {
          if (c.at('(')) c.fail("nested group in (" + std::string(tag) + " ...)");
          (void)c.atom();
        }
      }
      c.expect(')');
    }
    if (!have_counters) c.fail("player without its (c ...) counters");
    c.expect(')');
    if ((p.flags & ka::RCG_ACTIVE) != 0) s.players.push_back(p);
  }
  c.expect(')');
  if (!c.done()) c.fail("text after the show line's closing parenthesis");
  return s;
}

/// A whole game log: every show line in order (the header, playmode, team and msg lines are checked by kind
/// and skipped). Show times must run 0, 1, 2, ... without gaps, as the server writes them in synch mode.
inline std::vector<Show> read_rcg(const std::string& path) {
  const std::string text = read_file_maybe_gzip(path);
  std::vector<Show> shows;
  std::size_t pos = 0, lineno = 0;
  while (pos < text.size()) {
    ++lineno;
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos)
      throw UsageError(path + ":" + std::to_string(lineno) + ": error: truncated log (last line has no newline)");
    std::string_view line(text.data() + pos, nl - pos);
    pos = nl + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (lineno == 1) {
      if (line != "ULG5")
        throw UsageError(path + ":1: error: not a version 5 text game log (expected ULG5, got '" +
                         std::string(line.substr(0, 20)) + "')");
      continue;
    }
    if (line.rfind("(show ", 0) == 0) {
      Show s = parse_show_line(line, path, lineno);
      const std::int64_t want = shows.empty() ? s.time : shows.back().time + 1;
      if (s.time != want)
        throw UsageError(path + ":" + std::to_string(lineno) + ": error: show " + std::to_string(s.time) +
                         " after show " + std::to_string(shows.back().time) + " (cycles must follow one another)");
      shows.push_back(std::move(s));
      continue;
    }
    static constexpr const char* KNOWN[] = {"(server_param ", "(player_param ", "(player_type ", "(playmode ",
                                           "(team ", "(msg "};
    bool known = false;
    for (const char* k : KNOWN) known = known || line.rfind(k, 0) == 0;
    if (!known || line.back() != ')')
      throw UsageError(path + ":" + std::to_string(lineno) + ": error: unexpected line '" +
                       std::string(line.substr(0, 40)) + "'");
  }
  if (lineno == 0) throw UsageError(path + ":1: error: empty game log");
  return shows;
}

/// One line of a .kwy episode log.
struct KwyEpisode {
  std::int64_t episode = 0, start = 0, end = 0;
  char cause = 'o';
};

/// A .kwy episode log: '#' header lines (Keepers/Takers/Region checked against `keepers`, `takers`, `region`
/// when present), then "episode start end duration o|t" lines, tab- or space-separated.
inline std::vector<KwyEpisode> read_kwy(const std::string& path, int keepers = 3, int takers = 2, int region = 20) {
  refuse_directory(path);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw UsageError(path + ": error: cannot open: " + std::strerror(errno));
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> guard(f, std::fclose);
  std::vector<KwyEpisode> out;
  char buf[512];
  std::size_t lineno = 0;
  const auto fail = [&](const std::string& what) -> void {
    throw UsageError(path + ":" + std::to_string(lineno) + ": error: " + what);
  };
  while (std::fgets(buf, sizeof buf, f) != nullptr) {
    ++lineno;
    std::string line(buf);
    if (line.empty() || line.back() != '\n') fail("truncated or overlong line");
    line.pop_back();
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '#') {
      // %d overflows undefined: a header number longer than 6 digits is refused first.
      for (std::size_t k = 0, run = 0; k < line.size(); ++k)
        if ((run = std::isdigit(static_cast<unsigned char>(line[k])) ? run + 1 : 0) > 6) fail("a header number is too long");
      int a = 0, b = 0;
      if (std::sscanf(line.c_str(), "# Keepers: %d", &a) == 1 && a != keepers)
        fail("the log has " + std::to_string(a) + " keepers, expected " + std::to_string(keepers));
      if (std::sscanf(line.c_str(), "# Takers: %d", &a) == 1 && a != takers)
        fail("the log has " + std::to_string(a) + " takers, expected " + std::to_string(takers));
      if (std::sscanf(line.c_str(), "# Region: %d x %d", &a, &b) == 2 && (a != region || b != region))
        fail("the log's region is " + std::to_string(a) + " x " + std::to_string(b) + ", expected " +
             std::to_string(region) + " x " + std::to_string(region));
      continue;
    }
    // Four whole numbers in [0, 10^15] (so that end - start cannot overflow), then o or t: strtoll, not
    // sscanf, whose %lld is undefined on a number out of range.
    std::int64_t num[4] = {};
    const char* p = line.c_str();
    bool ok = true;
    for (std::int64_t& v : num) {
      char* end = nullptr;
      errno = 0;
      const long long x = std::strtoll(p, &end, 10);
      if (end == p || errno != 0 || x < 0 || x > 1000000000000000LL || (*end != ' ' && *end != '\t')) {
        ok = false;
        break;
      }
      v = x;
      p = end;
    }
    while (ok && (*p == ' ' || *p == '\t')) ++p;
    const char cause = ok ? *p : 0;
    if (ok) ++p;
    while (ok && (*p == ' ' || *p == '\t')) ++p;
    if (!ok || (cause != 'o' && cause != 't') || *p != '\0')
      fail("expected 'episode start end duration o|t' (whole numbers 0 to 10^15), got '" + line.substr(0, 60) + "'");
    const std::int64_t e = num[0], s = num[1], t = num[2], d = num[3];
    if (t - s != d || d <= 0) fail("duration " + std::to_string(d) + " is not end - start");
    if (!out.empty() && s != out.back().end) fail("episode starts at " + std::to_string(s) + ", not at the previous end");
    out.push_back({e, s, t, cause});
  }
  if (std::ferror(f)) fail(std::string("read error: ") + std::strerror(errno));
  if (out.empty()) {
    lineno = lineno == 0 ? 1 : lineno;  // an empty file: its first line
    fail("no episodes (the header and no episode lines)");
  }
  return out;
}

// ---- writing chatrl's run ----

/// A file written as it goes, to PATH.tmp; close() flushes, fsyncs and closes it with every step checked and
/// hands it over staged (host_io::StagedFile: renamed into place with the command's other outputs, or removed).
/// Destroyed unclosed (an exception on the way), it removes PATH.tmp. Write errors are kept and reported by close().
class StreamingFile {
 public:
  explicit StreamingFile(const std::string& path)
      : path_(path), tmp_(path + ".tmp"), guard_(std::make_unique<chatrl::host_io::detail::InterruptGuard>(
                                              tmp_, "chat-bench", path)) {
    errno = 0;
    f_ = std::fopen(tmp_.c_str(), "wb");
    if (f_ == nullptr) throw UsageError(path_ + ": error: cannot create " + tmp_ + ": " + std::strerror(errno));
  }
  StreamingFile(const StreamingFile&) = delete;
  StreamingFile& operator=(const StreamingFile&) = delete;
  ~StreamingFile() {
    if (f_ != nullptr) {
      std::fclose(f_);
      std::remove(tmp_.c_str());
    }
  }
  void write(const std::string& s) {
    if (f_ != nullptr && std::fwrite(s.data(), 1, s.size(), f_) != s.size() && err_ == 0) err_ = errno != 0 ? errno : EIO;
  }
  /// The file, complete in PATH.tmp; throws UsageError (PATH.tmp removed) if any write failed.
  chatrl::host_io::StagedFile close() {
    const int err = chatrl::host_io::detail::close_checked(f_, err_);
    f_ = nullptr;
    if (err != 0) {
      std::remove(tmp_.c_str());
      throw UsageError(path_ + ": error: write failed: " + std::strerror(err) + " (" + path_ + " untouched)");
    }
    return chatrl::host_io::StagedFile(path_, std::move(guard_));
  }

 private:
  std::string path_, tmp_;
  std::unique_ptr<chatrl::host_io::detail::InterruptGuard> guard_;
  std::FILE* f_ = nullptr;
  int err_ = 0;
};

/// The header lines of chatrl's game log: the parameters chatrl models, in the server's own (name value) form.
template <class S>
std::string rcg_header(const ka::Rules<S>& r) {
  using P = ka::Phys<S>;
  const auto num = [](S v) {
    std::string s;
    append_number(s, quantize(v.to_double(), 1e-4));
    return s;
  };
  std::string h = "ULG5\n(server_param (ball_accel_max " + num(P::BALL_ACCEL_MAX) + ")(ball_decay " +
                  num(P::BALL_DECAY) + ")(ball_rand " + num(P::BALL_RAND) + ")(ball_size " + num(P::BALL_SIZE_M) +
                  ")(ball_speed_max " + num(r.ball_speed_max) + ")(game_log_version 5)(inertia_moment " +
                  num(P::INERTIA_MOMENT) + ")(keepaway 1)(keepaway_length 20)(keepaway_width 20)(kick_power_rate " +
                  num(P::KICK_POWER_RATE) + ")(kick_rand " + num(r.kick_rand) + ")(kickable_margin " +
                  num(P::KICKABLE_MARGIN_M) + ")(player_accel_max " + num(P::PLAYER_ACCEL_MAX) + ")(player_decay " +
                  num(P::PLAYER_DECAY) + ")(player_rand " + num(P::PLAYER_RAND) + ")(player_size " +
                  num(P::PLAYER_SIZE_M) + ")(player_speed_max " + num(r.player_speed_max) +
                  ")(simulator_step 100)(synch_mode 1))\n";
  h += "(player_param (player_types 1))\n";
  h += "(player_type (id 0)(player_speed_max " + num(r.player_speed_max) + ")(player_decay " + num(P::PLAYER_DECAY) +
       ")(inertia_moment " + num(P::INERTIA_MOMENT) + ")(dash_power_rate " + num(P::DASH_POWER_RATE) +
       ")(player_size " + num(P::PLAYER_SIZE_M) + ")(kickable_margin " + num(P::KICKABLE_MARGIN_M) + ")(kick_rand " +
       num(r.kick_rand) + ")(kick_power_rate " + num(P::KICK_POWER_RATE) + "))\n";
  h += "(playmode 0 play_on)\n(team 0 keepers takers 0 0)\n";
  return h;
}

/// What a chatrl run gives per cycle: the show of the new cycle, and where episodes end.
template <class S>
class ShowObserver {
 public:
  /// Game::cycle is noexcept: an exception of on_show (an allocation, a parse) is kept and rethrown by check(),
  /// and the observer ignores the cycles after it.
  void cycle(const ka::World<S>& before, const ka::Commands<S>& cmds, const ka::World<S>& after, ka::EndCause c) noexcept {
    counters_.cycle(before, cmds, after, c);
    if (failure_) return;
    try {
      on_show(show_of(after, counters_.counters()), c);
    } catch (...) {
      failure_ = std::current_exception();
    }
  }
  virtual ~ShowObserver() = default;
  /// Rethrows the first exception a cycle kept.
  void check() const {
    if (failure_) std::rethrow_exception(failure_);
  }

 protected:
  /// The show after a cycle; `c` != none when the cycle ended an episode (the show is then the next start).
  virtual void on_show(Show s, ka::EndCause c) = 0;

 private:
  ka::ShowCounters<S> counters_;
  std::exception_ptr failure_;
};

/// Streams a run's game log: the header and show 0 at construction (the world before the first cycle), one
/// show line per cycle after; finish() writes the closing team line and returns the file staged, to be
/// published with the run's other outputs.
template <class S>
class RcgWriter : public ShowObserver<S> {
 public:
  RcgWriter(const std::string& path, const ka::World<S>& start, const ka::Rules<S>& rules) : file_(path) {
    std::string h = rcg_header(rules);
    format_show_line(h, show_of(start, ka::ShowCounters<S>{}.counters()));
    file_.write(h);
    last_time_ = start.time;
  }
  chatrl::host_io::StagedFile finish() {
    this->check();
    file_.write("(team " + std::to_string(last_time_) + " keepers takers 0 0)\n");
    return file_.close();
  }

 protected:
  void on_show(Show s, ka::EndCause) override {
    line_.clear();
    format_show_line(line_, s);
    file_.write(line_);
    last_time_ = s.time;
  }

 private:
  StreamingFile file_;
  std::string line_;
  std::int64_t last_time_ = 0;
};

}  // namespace chatrl::bench::rcg
