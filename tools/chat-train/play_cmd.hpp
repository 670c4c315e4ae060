// SPDX-License-Identifier: MIT
// play_cmd.hpp: `chat-train play --domain keepaway|mario --out F [--keys FILE]`: a human demonstrates through the
// terminal (CHAT section 4.3: "collected from a human participant via a visualizer"), and every decision is a
// row of the same demonstration format `record` writes (same columns, same simulators, Q16.16).
//   Keepaway  an ASCII top view of the 20 m x 20 m region and the 13 state variables; whenever K1 (the keeper
//             with the ball) decides, h / 1 / 2 choose Hold / Pass1 / Pass2. Interactive: real time (10 cycles
//             a second, --speed scales it); a decision takes the last key pressed since the previous decision,
//             Hold when none was (a held ball needs no key every 100 ms).
//   Mario     the ASCII camera view of render.hpp; 12 keys for the 12 actions (a grid: q w e jumps, a s d
//             walk/none, z x c fire, u i o jump+fire). Interactive: 15 ticks a second (one mario-second); a
//             terminal reports no key releases, so the last key pressed holds until another one is pressed.
//   --label STATES  no game: the states of a demonstration file (chat-bench experiment --ask-log writes the ones a
//             learner asked its demonstrator about) shown one by one, the 13 / 27 variables and the action the file
//             holds; the key pressed is the person's action for that state (Keepaway h 1 2, Mario the 12 keys).
//             --base DEMO puts DEMO's rows first (the labelled rows become its next episode), so the output is
//             the demonstration to fit or run with (`chat-bench experiment --demo OUT`). q / Q keeps the rows
//             labelled so far; a key file that runs out first is an error (nothing written).
//   --keys FILE replays key presses: one key per decision (Keepaway) or per tick (Mario), no waiting, no frames
//             (unless --show). Keys are separated by blanks or line ends, `K*N` repeats K N times, `#` starts a
//             comment. Quit: q (Keepaway) / Q (Mario) keeps the finished episodes; a key file that ends inside
//             an episode ends the recording there (that episode is dropped). Ctrl-C aborts, nothing written.
// Bad key files follow the bad-input rules (file:line:col, exit 2, nothing written). Host-only.
#pragma once

#include "args.hpp"
#include "record_cmd.hpp"
#include "terminal.hpp"

#include "chatrl/train/demo.hpp"
#include "chatrl/train/error.hpp"
#include "chatrl/domains/keepaway/features.hpp"
#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/domains/mario/features.hpp"
#include "chatrl/domains/mario/render.hpp"

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

namespace chat_train {

namespace play {

using S = record::S;

inline constexpr const char* KEEPAWAY_KEYS = "h12q";            ///< Hold, Pass1, Pass2, quit
inline constexpr const char* MARIO_KEYS = "sadwxqezciuoQ";      ///< the 12 actions in id order, then quit
inline constexpr long long MAX_REPEAT = 1000000;
inline constexpr std::size_t MAX_KEYS = 10000000;  ///< a whole key file: 3,000 Mario episodes of 3,000 ticks

/// Mario action of key k (MARIO_KEYS order = action ids 0..11), or -1.
inline int mario_action_of(int k) {
  for (int a = 0; a < 12; ++a)
    if (MARIO_KEYS[a] == k) return a;
  return -1;
}

struct KeyPress {
  char key = 0;
  std::size_t line = 0, col = 0;
};

/// Reads a key file: tokens `K` or `K*N` separated by blanks, `#` comments; every key must be in `valid`.
inline std::vector<KeyPress> read_keys(const std::string& path, const char* valid, const std::string& domain,
                                       std::size_t& lines) {
  detail::LineReader in(path);
  std::vector<KeyPress> keys;
  std::string text;
  std::string list;
  for (const char* p = valid; *p != '\0'; ++p) list += std::string(list.empty() ? "" : " ") + *p;
  while (in.next(text)) {
    const std::size_t ln = in.line_number();
    detail::check_bytes(path, ln, text);
    std::size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && detail::is_blank(text[i])) ++i;
      if (i >= text.size() || text[i] == '#') break;
      const std::size_t start = i;
      while (i < text.size() && !detail::is_blank(text[i]) && text[i] != '#') ++i;
      const std::string tok = text.substr(start, i - start);
      const std::size_t col = start + 1;
      if (std::strchr(valid, tok[0]) == nullptr)
        throw Error(path, ln, col, "unknown key '" + tok.substr(0, 1) + "' for " + domain + " (keys: " + list + ")");
      long long count = 1;
      if (tok.size() > 1) {
        if (tok[1] != '*' || tok.size() == 2)
          throw Error(path, ln, col, "expected a key or KEY*COUNT, got '" + tok + "'");
        detail::Field f{tok.substr(2), col + 2, false};
        count = detail::parse_integer(path, ln, f, 1, MAX_REPEAT, "repeat count");
      }
      if (static_cast<std::size_t>(count) > MAX_KEYS - keys.size())
        throw Error(path, ln, col, "more than " + std::to_string(MAX_KEYS) + " key presses in one file");
      for (long long n = 0; n < count; ++n) keys.push_back({tok[0], ln, col});
    }
  }
  lines = in.line_number();
  return keys;
}

/// Where key presses come from: a key file, or the terminal in raw mode.
class Keys {
 public:
  Keys(std::vector<KeyPress> file_keys, std::size_t file_lines)
      : file_(std::move(file_keys)), lines_(file_lines), from_file_(true) {}
  explicit Keys(RawTerminal& t) : term_(&t) {}

  bool from_file() const { return from_file_; }
  /// File: the next key, 0 when the file is used up. Terminal: every key waiting (the last valid one wins),
  /// `fallback` when none; Ctrl-C aborts.
  int next(const char* valid, int fallback) {
    if (from_file_) return next_ < file_.size() ? file_[next_++].key : 0;
    int k = fallback;
    for (int c = term_->poll_key(); c >= 0; c = term_->poll_key()) {
      if (c == 3) throw Error("interrupted (Ctrl-C): nothing written");
      if (c != 0 && std::strchr(valid, c) != nullptr) k = c;
    }
    return k;
  }
  /// One key, in order (labelling: every key press is one state's answer, none dropped). File: the next key, 0
  /// when used up. Terminal: blocks for the next valid key; -1 at the end of input; Ctrl-C aborts.
  int next_one(const char* valid) {
    if (from_file_) return next_ < file_.size() ? file_[next_++].key : 0;
    for (;;) {
      const int c = term_->wait_key();
      if (c < 0) return -1;
      if (c == 3) throw Error("interrupted (Ctrl-C): nothing written");
      if (c != 0 && std::strchr(valid, c) != nullptr) return c;
    }
  }
  std::size_t used() const { return next_; }
  std::size_t lines() const { return lines_; }

 private:
  std::vector<KeyPress> file_;
  std::size_t lines_ = 0, next_ = 0;
  RawTerminal* term_ = nullptr;
  bool from_file_ = false;
};

// ------------------------------------------------------------------------------------------------ Keepaway

inline constexpr int FIELD_COLS = 41, FIELD_ROWS = 21;  ///< 0.5 m a column, 1 m a row

/// The top view: border, takers 'T', the ball 'o', K1 'K', and its Pass1 / Pass2 receivers '1' / '2'.
inline std::string keepaway_frame(const ka::World<S>& w) {
  std::vector<std::string> g(FIELD_ROWS + 2, std::string(FIELD_COLS + 2, ' '));
  for (int c = 0; c < FIELD_COLS + 2; ++c) g[0][static_cast<std::size_t>(c)] = g[FIELD_ROWS + 1][static_cast<std::size_t>(c)] = '-';
  for (int r = 0; r < FIELD_ROWS + 2; ++r) {
    g[static_cast<std::size_t>(r)][0] = g[static_cast<std::size_t>(r)][FIELD_COLS + 1] = r == 0 || r == FIELD_ROWS + 1 ? '+' : '|';
  }
  auto plot = [&](ka::Vec2<S> p, char ch) {
    const long c = std::lround((p.x.to_double() + 10.0) * 2.0), r = std::lround(10.0 - p.y.to_double());
    if (c >= 0 && c < FIELD_COLS && r >= 0 && r < FIELD_ROWS) g[static_cast<std::size_t>(r + 1)][static_cast<std::size_t>(c + 1)] = ch;
  };
  const ka::Roles roles = ka::roles_of(w);
  plot(w.ball.pos, 'o');
  for (int t : roles.t) plot(w.players[static_cast<std::size_t>(t)].pos, 'T');
  plot(w.players[static_cast<std::size_t>(roles.k[2])].pos, '2');
  plot(w.players[static_cast<std::size_t>(roles.k[1])].pos, '1');
  plot(w.players[static_cast<std::size_t>(roles.k[0])].pos, 'K');
  std::string s;
  for (const auto& row : g) s += row + "\n";
  return s;
}

inline std::string keepaway_variables(const ka::Features<S>& f) {
  std::string s;
  const auto& names = keepaway_feature_names();
  for (std::size_t j = 0; j < names.size(); ++j) {
    char b[64];
    std::snprintf(b, sizeof b, "%-14s %7.2f%s", names[j].c_str(), f[j].to_double(), j % 3 == 2 ? "\n" : "   ");
    s += b;
  }
  return s + "\n";
}

struct KeepawaySession {
  Keys& keys;
  std::ostream& out;
  bool show = false, interactive = false;
  const ka::Game<S>* game = nullptr;
  long long episode = 0, episodes = 0;
  bool stop = false, exhausted = false;

  void frame(const ka::Features<S>* f, const char* prompt) {
    if (!show && !interactive) return;
    std::string s = interactive ? "\x1b[H\x1b[2J" : "";
    const ka::World<S>& w = game->world();
    char head[128];
    std::snprintf(head, sizeof head, "keepaway: episode %lld/%lld, %.1f s\n", episode + 1, episodes,
                  (w.time - w.episode_start) / static_cast<double>(ka::CYCLES_PER_SECOND));
    s += head + keepaway_frame(w);
    s += f != nullptr ? keepaway_variables(*f) : "\n\n\n\n\n";
    s += prompt;
    s += "\n";
    out << s << std::flush;
  }
};

/// The human keeper: a Brain whose every decision is a key press.
struct HumanKeeper {
  KeepawaySession& s;
  std::size_t decide(const ka::Features<S>& f) {
    if (s.stop) return 0;
    s.frame(&f, "K has the ball: h Hold, 1 Pass1 (to 1), 2 Pass2 (to 2), q quit");
    const int k = s.keys.next(KEEPAWAY_KEYS, 'h');
    if (k == 0) {
      s.stop = s.exhausted = true;
      return 0;
    }
    if (k == 'q') {
      s.stop = true;
      return 0;
    }
    return k == '1' ? 1 : (k == '2' ? 2 : 0);
  }
  std::size_t start(int, const ka::Features<S>& f) { return decide(f); }
  std::size_t step(int, std::int32_t, const ka::Features<S>& f) { return decide(f); }
  void end(int, std::int32_t) {}
};

inline void truncate(Demo& d, std::size_t rows) {
  d.x.resize(rows * d.num_features());
  d.action.resize(rows);
  d.episode.resize(rows);
  d.line.resize(rows);
}

inline std::vector<double> play_keepaway(KeepawaySession& s, Demo& d, std::uint64_t seed, ka::Era era, double speed) {
  auto game = std::make_unique<ka::Game<S>>(era, seed);
  s.game = game.get();
  HumanKeeper human{s};
  record::RecordingBrain<HumanKeeper> rec{human, d, 0};
  std::vector<double> durations;
  const auto period = std::chrono::duration<double>(0.1 / speed);
  auto next = std::chrono::steady_clock::now();
  for (long long e = 0; e < s.episodes && !s.stop; ++e) {
    s.episode = rec.episode = e;
    const std::size_t first = d.rows();
    bool finished = false;
    for (std::int32_t cycle = 0; cycle < 1000000; ++cycle) {
      if (s.interactive) {
        s.frame(nullptr, "");
        next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
        std::this_thread::sleep_until(next);
      }
      const ka::EndCause c = game->cycle(rec);
      if (s.stop) break;
      if (c != ka::EndCause::none) {
        durations.push_back(game->sim().last_episode().duration() / static_cast<double>(ka::CYCLES_PER_SECOND));
        finished = true;
        break;
      }
    }
    if (!finished) truncate(d, first);
  }
  return durations;
}

// --------------------------------------------------------------------------------------------------- Mario

inline std::vector<double> play_mario(Keys& keys, std::ostream& out, bool show, bool interactive, Demo& d,
                                      long long episodes, std::uint64_t level_seed, double speed, bool& exhausted) {
  auto level = std::make_unique<mario::Level>();
  record::make_level(*level, level_seed);
  auto env = std::make_unique<mario::Env<mario::Px>>();
  std::vector<double> scores;
  const auto period = std::chrono::duration<double>(1.0 / (15.0 * speed));
  auto next = std::chrono::steady_clock::now();
  std::array<char, mario::RENDER_BUFFER_BYTES> buf{};
  bool stop = false;
  int held = 's';
  for (long long e = 0; e < episodes && !stop; ++e) {
    const std::size_t first = d.rows();
    env->reset(*level);
    held = 's';
    for (std::int32_t t = 0; t < mario::TIME_LIMIT_TICKS + 1 && !env->done(); ++t) {
      if (show || interactive) {
        const std::size_t n = mario::render(env->engine(), buf.data(), buf.size());
        char head[96];
        std::snprintf(head, sizeof head, "mario: episode %lld/%lld\n", e + 1, episodes);
        out << (interactive ? "\x1b[H\x1b[2J" : "") << head << std::string(buf.data(), n)
            << "keys: q w e jump (left/-/right), a s d (left/none/right), z x c fire, u i o jump+fire, Q quit\n"
            << std::flush;
      }
      if (interactive) {
        next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
        std::this_thread::sleep_until(next);
      }
      const int k = keys.next(MARIO_KEYS, held);
      if (k == 0) {
        stop = exhausted = true;
        break;
      }
      if (k == 'Q') {
        stop = true;
        break;
      }
      held = k;
      const auto a = static_cast<std::size_t>(mario_action_of(k));
      record::add_row(d, env->features(), a, e);
      env->step(a);
    }
    if (stop) {
      truncate(d, first);
    } else {
      scores.push_back(env->score());
    }
  }
  return scores;
}

// ---------------------------------------------------------------------------------------------- Labelling

/// One state of `states` as text: its variables, three to a line, and the action the file holds.
inline std::string state_text(const Demo& states, std::size_t r) {
  std::string s;
  for (std::size_t j = 0; j < states.num_features(); ++j) {
    char b[80];
    std::snprintf(b, sizeof b, "%-20s %8.2f%s", states.feature_names[j].c_str(), states.at(r, j),
                  j % 3 == 2 ? "\n" : "   ");
    s += b;
  }
  const auto a = static_cast<std::size_t>(states.action[r]);
  s += "\nthe file's action: " + (a < states.action_names.size() ? states.action_names[a] : std::to_string(a)) + "\n";
  return s;
}

/// Labels every row of `states` with a key; `out_rows` receives the labelled rows (features as in states).
/// Returns false when the person quit (the rows labelled so far are kept).
inline bool label_states(const Demo& states, bool keepaway, Keys& keys, std::ostream& out, bool show,
                         bool interactive, Demo& labelled, long long episode, bool& exhausted) {
  const char* valid = keepaway ? KEEPAWAY_KEYS : MARIO_KEYS;
  for (std::size_t r = 0; r < states.rows(); ++r) {
    if (show || interactive) {
      char head[96];
      std::snprintf(head, sizeof head, "label: state %zu/%zu\n", r + 1, states.rows());
      out << (interactive ? "\x1b[H\x1b[2J" : "") << head << state_text(states, r)
          << (keepaway ? "your action: h Hold, 1 Pass1, 2 Pass2, q quit"
                       : "your action: q w e jump (left/-/right), a s d (left/none/right), z x c fire, u i o jump+fire, Q quit")
          << "\n" << std::flush;
    }
    const int k = keys.next_one(valid);
    if (k == 0) {
      exhausted = true;
      return false;
    }
    if (k < 0 || k == (keepaway ? 'q' : 'Q')) return false;  // a quit, or the terminal's input ended
    const int a = keepaway ? (k == '1' ? 1 : (k == '2' ? 2 : 0)) : mario_action_of(k);
    labelled.x.insert(labelled.x.end(), states.row(r), states.row(r) + states.num_features());
    labelled.action.push_back(a);
    labelled.episode.push_back(episode);
    labelled.line.push_back(0);
  }
  return true;
}

}  // namespace play

inline const std::vector<OptionSpec>& play_options() {
  static const std::vector<OptionSpec> o = {
      {"domain", false, "keepaway | mario"},
      {"out", false, "output demonstration (.csv chatrl-demo v1, or .arff); written via OUT.tmp, then renamed"},
      {"keys", false, "replay key presses from FILE (one per decision / tick) instead of the terminal"},
      {"episodes", false, "episodes to play (default 20, the paper's demonstrations)"},
      {"seed", false, "keepaway: simulator seed (default 1)"},
      {"era", false, "keepaway: v19 (default) | 2003 rules"},
      {"level-seed", false, "mario: level seed, difficulty 0 (default 0, the learning level)"},
      {"speed", false, "interactive pace relative to real time (default 1; 0.5 = half speed)"},
      {"show", true, "with --keys: print every frame (no pacing)"},
      {"label", false, "label the states of FILE (a demonstration, e.g. chat-bench's --ask-log) instead of playing"},
      {"base", false, "with --label: DEMO's rows first, the labelled ones as its next episode"},
  };
  return o;
}

/// A demonstration file of `domain` for --label / --base: its domain and features must be the domain's.
inline Demo read_domain_demo(const std::string& file, const std::string& domain) {
  Demo d = read_demo(file);
  const std::size_t nf = domain == "keepaway" ? keepaway_feature_names().size() : mario_feature_names().size();
  if (d.domain != domain || d.num_features() != nf)
    throw Error(file, 1, 1, "a " + domain + " demonstration has domain=" + domain + " and " + std::to_string(nf) +
                                " features, got domain=" + d.domain + " and " + std::to_string(d.num_features()));
  return d;
}

/// `chat-train play --label STATES`: the person's action for every state of STATES (after --base's rows).
inline int label_command(const Args& args, const std::string& domain, const std::string& path, play::Keys& keys,
                         std::unique_ptr<RawTerminal>& term, const std::string& keys_path, bool interactive,
                         std::ostream& out, std::ostream& err) {
  const std::string states_path = args.get("label");
  const Demo states = read_domain_demo(states_path, domain);
  if (states.rows() == 0) throw Error(states_path, 1, 1, "no states to label (a header and no rows)");
  Demo d = record::empty_demo(domain, {{"source", "human-label"}, {"states", states_path}});
  long long episode = 0;
  if (args.has("base")) {
    const Demo base = read_domain_demo(args.get("base"), domain);
    d.x = base.x;
    d.action = base.action;
    d.line.assign(base.rows(), 0);
    d.episode = base.has_episode ? base.episode : std::vector<long long>(base.rows(), 0);
    for (long long e : d.episode) episode = e + 1 > episode ? e + 1 : episode;
  }
  const std::size_t before = d.rows();
  bool exhausted = false;
  play::label_states(states, domain == "keepaway", keys, out, args.has("show"), interactive, d, episode, exhausted);
  term.reset();  // restore the terminal before the report
  if (exhausted)
    throw Error(keys_path, keys.lines() + 1, 1, "the key file ends after " + std::to_string(keys.used()) + " of " +
                                                    std::to_string(states.rows()) + " states: nothing written");
  if (d.rows() == before) throw Error("quit before the first state was labelled: nothing written");
  write_demo(d, path);
  out << domain << " human labels: " << d.rows() - before << " of " << states.rows() << " states, " << d.rows()
      << " rows -> " << path << "\n";
  (void)err;
  return 0;
}

inline int cmd_play(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  const Args args(argv, play_options());
  if (args.help()) {
    out << usage_text("chat-train play --domain keepaway|mario --out F [--keys FILE] [--label STATES [--base DEMO]]",
                      "Records a demonstration played by a human in the terminal (or replayed from a key file); with\n"
                      "--label, the human's action for each state of STATES instead.",
                      play_options());
    return 0;
  }
  const std::string domain = args.required("domain");
  const std::string path = args.required("out");
  if (domain != "keepaway" && domain != "mario") throw Error("unknown domain '" + domain + "' (domains: keepaway, mario)");
  const long long episodes = args.integer("episodes", 20, 1, 1000000);
  const double speed = args.number("speed", 1.0);
  if (!(speed >= 0.01 && speed <= 100)) throw Error("option '--speed' must be in [0.01, 100]");
  const bool keepaway = domain == "keepaway";
  if (keepaway && args.has("level-seed")) throw Error("option '--level-seed' applies to --domain mario only");
  if (!keepaway && (args.has("seed") || args.has("era")))
    throw Error(std::string("option '--") + (args.has("seed") ? "seed" : "era") + "' applies to --domain keepaway only");
  if (args.has("show") && !args.has("keys")) throw Error("option '--show' needs --keys (interactive play always shows)");
  if (args.has("base") && !args.has("label")) throw Error("option '--base' needs --label");
  if (args.has("label"))
    for (const char* opt : {"episodes", "seed", "era", "level-seed", "speed"})
      if (args.has(opt)) throw Error(std::string("option '--") + opt + "' does not apply to --label (no game is played)");
  const auto seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, (1LL << 62)));
  const ka::Era era = parse_era(args.get("era", "v19"));
  const auto level_seed = static_cast<std::uint64_t>(args.integer("level-seed", 0, 0, (1LL << 62)));

  check_writable(path);
  std::unique_ptr<play::Keys> keys;
  std::unique_ptr<RawTerminal> term;
  std::string keys_path;
  if (args.has("keys")) {
    keys_path = args.get("keys");
    std::size_t lines = 0;
    auto k = play::read_keys(keys_path, keepaway ? play::KEEPAWAY_KEYS : play::MARIO_KEYS, domain, lines);
    keys = std::make_unique<play::Keys>(std::move(k), lines);
  } else {
    term = std::make_unique<RawTerminal>();
    if (!term->available()) throw Error("play needs an interactive terminal on stdin, or --keys FILE");
    keys = std::make_unique<play::Keys>(*term);
  }
  const bool interactive = !keys->from_file();
  if (args.has("label")) return label_command(args, domain, path, *keys, term, keys_path, interactive, out, err);
  std::vector<std::pair<std::string, std::string>> meta = {{"source", "human"}};
  if (keepaway) {
    meta.emplace_back("seed", std::to_string(seed));
    meta.emplace_back("era", ka::to_string(era));
  } else {
    meta.emplace_back("level_seed", std::to_string(level_seed));
  }
  Demo d = record::empty_demo(domain, meta);
  std::vector<double> per_episode;
  bool exhausted = false;
  if (keepaway) {
    play::KeepawaySession s{*keys, out};
    s.show = args.has("show");
    s.interactive = interactive;
    s.episodes = episodes;
    per_episode = play::play_keepaway(s, d, seed, era, speed);
    exhausted = s.exhausted;
  } else {
    per_episode = play::play_mario(*keys, out, args.has("show"), interactive, d, episodes, level_seed, speed, exhausted);
  }
  term.reset();  // restore the terminal before the report
  if (per_episode.empty()) {
    if (exhausted)
      throw Error(keys_path, keys->lines() + 1, 1, "the key file ends before the first episode is over (" +
                                                       std::to_string(keys->used()) + " keys used): nothing written");
    throw Error("quit before the first episode was over: nothing written");
  }
  if (exhausted)
    err << "play: " << keys_path << " ends inside episode " << per_episode.size() + 1 << "; recorded "
        << per_episode.size() << " finished episodes\n";
  write_demo(d, path);
  const record::Stats st = record::stats_of(per_episode);
  const int dec = keepaway ? 2 : 1;
  out << domain << " human: " << st.n << " episodes, " << d.rows() << " rows -> " << path << "\n"
      << "episode " << (keepaway ? "duration (s)" : "score (points)") << ": mean " << record::fmt(st.mean, dec)
      << ", std " << record::fmt(st.std, dec) << ", min " << record::fmt(st.min, dec) << ", max "
      << record::fmt(st.max, dec) << "\n";
  return 0;
}

}  // namespace chat_train
