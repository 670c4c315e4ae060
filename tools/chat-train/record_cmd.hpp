// SPDX-License-Identifier: MIT
// record_cmd.hpp: `chat-train record --domain keepaway|mario|cartpole --source NAME --episodes N --seed S --out F`.
// Plays N episodes of a scripted or learned demonstrator in chatrl's own simulators (Q16.16, the MCU path) and
// writes every decision as one demonstration row (CHAT section 3 step 1; issue #6):
//   Keepaway  one row per decision of the keeper with the ball (K1): the 13 state variables in the framework's
//             order, the action (0 Hold, 1 Pass1, 2 Pass2). Sources: simple-response, complex-strategy, novice
//             (demonstrators.hpp, the paper's Table 1 humans, scripted) and learned-policy (LearningKeepers
//             trained for --train-hours simulated hours with the framework's parameters, then greedy).
//   Mario     one row per engine tick: the 27 features, the action (0..11, spec.hpp). Sources: player
//             (ScriptedPlayer, the paper's human) and learned-policy (Q-learning for --train-episodes on the same
//             level, then greedy, optionally epsilon-greedy with --play-epsilon).
//   Cartpole  one row per step: x, x_dot, theta, theta_dot (Q8.24, exact as doubles) before the step, the action
//             (0 left, 1 right). Sources: pd, mediocre (demonstrators.hpp, 5 % slips), drawing resets and slips
//             from Pcg32(S, cartpole::STREAM) exactly as run_controller_episode and `chat-bench eval` do.
// The same options give the same bytes. Progress goes to stderr; a summary (per-episode durations in seconds,
// scores in points or steps: mean, sample std) to stdout. The output goes through F.tmp and a rename. Host-only.
#pragma once

#include "args.hpp"
#include "chatrl/train/demo.hpp"
#include "chatrl/train/error.hpp"
#include "chatrl/train/learned_policy.hpp"

#include "chatrl/domains/cartpole/cartpole.hpp"
#include "chatrl/domains/cartpole/demonstrators.hpp"
#include "chatrl/domains/keepaway/agent.hpp"
#include "chatrl/domains/keepaway/demonstrators.hpp"
#include "chatrl/domains/keepaway/features.hpp"
#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/domains/mario/agent.hpp"
#include "chatrl/domains/mario/demonstrators.hpp"
#include "chatrl/domains/mario/features.hpp"
#include "chatrl/domains/mario/level.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/rng.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

namespace chat_train {

namespace ka = chatrl::domains::keepaway;
namespace mario = chatrl::domains::mario;
namespace cp = chatrl::domains::cartpole;

/// Column names of the demonstration files, in the simulators' feature order.
inline const std::vector<std::string>& keepaway_feature_names() {
  // features.hpp Var: K1_C, K1_K2, K1_K3, K1_T1, K1_T2, K2_C, K3_C, T1_C, T2_C, K2_T_MIN, K3_T_MIN, K2_ANG, K3_ANG
  static const std::vector<std::string> n = {"dist_k1_c",     "dist_k1_k2",    "dist_k1_k3", "dist_k1_t1", "dist_k1_t2",
                                             "dist_k2_c",     "dist_k3_c",     "dist_t1_c",  "dist_t2_c",  "min_dist_k2_t",
                                             "min_dist_k3_t", "min_ang_k2",    "min_ang_k3"};
  return n;
}
inline const std::vector<std::string>& keepaway_action_names() {
  static const std::vector<std::string> n = {"hold", "pass1", "pass2"};
  return n;
}
inline const std::vector<std::string>& mario_feature_names() {
  static const std::vector<std::string> n = [] {
    std::vector<std::string> v = {"mode", "direction", "stuck", "on_ground", "can_jump", "collided"};
    for (int i = 0; i < 8; ++i) v.push_back("enemy_near_" + std::to_string(i));
    for (int i = 0; i < 8; ++i) v.push_back("enemy_mid_" + std::to_string(i));
    for (const char* s : {"killed_by_stomp", "killed_by_fire", "obstacle_ahead_below", "obstacle_ahead_feet",
                          "obstacle_ahead_head"})
      v.emplace_back(s);
    return v;
  }();
  return n;
}
inline const std::vector<std::string>& mario_action_names() {
  static const std::vector<std::string> n = {"none",       "left",       "right",     "jump",
                                             "fire",       "left_jump",  "right_jump", "left_fire",
                                             "right_fire", "jump_fire",  "left_jump_fire", "right_jump_fire"};
  return n;
}

/// Cartpole's columns: CartPole<S>::observation() order, and its two actions (cartpole.hpp).
inline const std::vector<std::string>& cartpole_feature_names() {
  static const std::vector<std::string> n = {"x", "x_dot", "theta", "theta_dot"};
  return n;
}
inline const std::vector<std::string>& cartpole_action_names() {
  static const std::vector<std::string> n = {"left", "right"};
  return n;
}

namespace record {

using S = chatrl::Q16_16;  ///< the simulators' scalar: the MCU path

/// An empty demonstration of a domain, with its columns, labels and meta words.
inline Demo empty_demo(const std::string& domain, const std::vector<std::pair<std::string, std::string>>& meta) {
  Demo d;
  d.domain = domain;
  d.has_episode = true;
  if (domain == "keepaway") {
    d.feature_names = keepaway_feature_names();
    d.action_names = keepaway_action_names();
  } else if (domain == "cartpole") {
    d.feature_names = cartpole_feature_names();
    d.action_names = cartpole_action_names();
  } else {
    d.feature_names = mario_feature_names();
    d.action_names = mario_action_names();
  }
  d.num_actions = d.action_names.size();
  d.extra_meta = meta;
  return d;
}

/// Appends one row: Q16.16 features (exact as doubles), the action, the episode.
template <class T, std::size_t N>
void add_row(Demo& d, const std::array<T, N>& f, std::size_t action, long long episode) {
  for (const T& v : f) {
    if constexpr (std::is_integral_v<T>) {
      d.x.push_back(static_cast<double>(v));
    } else {
      d.x.push_back(static_cast<double>(v.raw()) / 65536.0);
    }
  }
  d.action.push_back(static_cast<int>(action));
  d.episode.push_back(episode);
  d.line.push_back(0);
}

/// A Keepaway Brain that forwards to `inner` and records every decision (start and step) as a row.
template <class Inner>
struct RecordingBrain {
  Inner& inner;
  Demo& demo;
  long long episode = 0;

  std::size_t start(int keeper, const ka::Features<S>& f) {
    const std::size_t a = inner.start(keeper, f);
    add_row(demo, f, a, episode);
    return a;
  }
  std::size_t step(int keeper, std::int32_t reward_cycles, const ka::Features<S>& f) {
    const std::size_t a = inner.step(keeper, reward_cycles, f);
    add_row(demo, f, a, episode);
    return a;
  }
  void end(int keeper, std::int32_t reward_cycles) { inner.end(keeper, reward_cycles); }
};

struct Stats {
  double mean = 0, std = 0, min = 0, max = 0;
  std::size_t n = 0;
};

/// Mean, sample standard deviation (n - 1; 0 for one value), min, max.
inline Stats stats_of(const std::vector<double>& v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  s.min = s.max = v[0];
  double sum = 0;
  for (double x : v) {
    sum += x;
    s.min = x < s.min ? x : s.min;
    s.max = x > s.max ? x : s.max;
  }
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  return s;
}

inline std::string fmt(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

/// Progress lines on err: every tenth of the run (and the last episode).
inline void progress(std::ostream& err, const char* what, long long done, long long total) {
  const long long step = total >= 10 ? total / 10 : 1;
  if (done % step == 0 || done == total) err << "record: " << what << " " << done << "/" << total << "\n";
}

struct KeepawayOptions {
  std::string source;  ///< simple-response | complex-strategy | novice | learned-policy
  long long episodes = 20;
  std::uint64_t seed = 1;
  ka::Era era = ka::Era::v19;
  double train_hours = 40.0;
};

template <class Brain>
std::vector<double> play_keepaway(Brain& brain, Demo& d, long long episodes, std::uint64_t seed, ka::Era era,
                                  std::ostream& err) {
  auto game = std::make_unique<ka::Game<S>>(era, seed);
  RecordingBrain<Brain> rec{brain, d, 0};
  std::vector<double> durations;
  for (long long e = 0; e < episodes; ++e) {
    rec.episode = e;
    const ka::EpisodeRecord r = game->episode(rec);
    durations.push_back(r.duration() / static_cast<double>(ka::CYCLES_PER_SECOND));
    progress(err, "episode", e + 1, episodes);
  }
  return durations;
}

/// Records a Keepaway demonstration; `durations` receives each episode's duration in seconds.
inline Demo record_keepaway(const KeepawayOptions& o, std::vector<double>& durations, std::ostream& err) {
  std::vector<std::pair<std::string, std::string>> meta = {
      {"source", o.source}, {"seed", std::to_string(o.seed)}, {"era", ka::to_string(o.era)}};
  if (o.source == "learned-policy") meta.emplace_back("train_hours", fmt(o.train_hours, 2));
  Demo d = empty_demo("keepaway", meta);
  if (o.source == "learned-policy") {
    LearnedSpec spec;
    spec.hours = o.train_hours;
    LearnedReport report;
    auto keepers = train_keepers(spec, o.seed, o.era, &err, &report);
    d.extra_meta.emplace_back("best_checkpoint_h", fmt(report.best_hour, 2));
    durations = play_keepaway(*keepers, d, o.episodes, o.seed, o.era, err);
  } else {
    const ka::DemonstratorKind kind = o.source == "simple-response"    ? ka::DemonstratorKind::simple_response
                                      : o.source == "complex-strategy" ? ka::DemonstratorKind::complex_strategy
                                                                       : ka::DemonstratorKind::novice;
    ka::Demonstrator<S> brain(kind, o.seed);
    durations = play_keepaway(brain, d, o.episodes, o.seed, o.era, err);
  }
  return d;
}

struct MarioOptions {
  std::string source;  ///< player | learned-policy
  long long episodes = 20;
  std::uint64_t seed = 1;
  std::uint64_t level_seed = 0;
  long long train_episodes = 2000;
  double play_epsilon = 0.0;
};

inline constexpr std::uint64_t MARIO_AGENT_STREAM = 0x6167656e74ULL;  // chat-bench's agent stream ("agent")
using MarioLearner = mario::Agent<chatrl::Q16_16, std::size_t{1} << 16>;

inline void make_level(mario::Level& level, std::uint64_t level_seed) {
  mario::LevelConfig c;
  c.seed = level_seed;
  c.difficulty = 0;
  mario::generate_level(level, c);
}

/// Plays one Mario episode with `choose(features, state_id)` deciding each tick, recording every tick.
template <class Choose>
std::int32_t mario_episode(mario::Env<mario::Px>& env, const mario::Level& level, Demo& d, long long episode,
                           Choose&& choose) {
  env.reset(level);
  for (std::int32_t t = 0; t < mario::TIME_LIMIT_TICKS + 1 && !env.done(); ++t) {
    const std::size_t a = choose(env.features(), env.state());
    add_row(d, env.features(), a, episode);
    env.step(a);
  }
  return env.score();
}

/// Records a Mario demonstration; `scores` receives each episode's score (points).
inline Demo record_mario(const MarioOptions& o, std::vector<double>& scores, std::ostream& err) {
  std::vector<std::pair<std::string, std::string>> meta = {
      {"source", o.source}, {"seed", std::to_string(o.seed)}, {"level_seed", std::to_string(o.level_seed)}};
  if (o.source == "learned-policy") {
    meta.emplace_back("train_episodes", std::to_string(o.train_episodes));
    meta.emplace_back("play_epsilon", detail::format_double(o.play_epsilon));
  }
  Demo d = empty_demo("mario", meta);
  auto level = std::make_unique<mario::Level>();
  make_level(*level, o.level_seed);
  auto env = std::make_unique<mario::Env<mario::Px>>();
  if (o.source == "player") {
    mario::ScriptedPlayer player(o.seed);
    for (long long e = 0; e < o.episodes; ++e) {
      player.reset();
      scores.push_back(mario_episode(*env, *level, d, e, [&](const mario::Features& f, std::uint32_t) {
        return player.act(f);
      }));
      progress(err, "episode", e + 1, o.episodes);
    }
    return d;
  }
  chatrl::Pcg32 rng(training_seed(o.seed), MARIO_AGENT_STREAM);
  auto agent = std::make_unique<MarioLearner>(mario::default_params<chatrl::Q16_16>(),
                                              mario::default_selector<chatrl::Q16_16>(), rng);
  for (long long e = 0; e < o.train_episodes; ++e) {
    mario::run_episode(*env, *level, *agent);
    progress(err, "training learned-policy, episode", e + 1, o.train_episodes);
  }
  chatrl::Pcg32 play(o.seed, MARIO_AGENT_STREAM);
  const auto eps = MarioLearner::Unit::from_double(o.play_epsilon);
  for (long long e = 0; e < o.episodes; ++e) {
    scores.push_back(mario_episode(*env, *level, d, e, [&](const mario::Features&, std::uint32_t s) {
      if (o.play_epsilon > 0 && play.uniform01<MarioLearner::Unit>() < eps)
        return static_cast<std::size_t>(play.below(static_cast<std::uint32_t>(mario::NUM_ACTIONS)));
      return agent->greedy_action(s);
    }));
    progress(err, "episode", e + 1, o.episodes);
  }
  return d;
}

struct CartpoleOptions {
  std::string source;  ///< pd | mediocre
  long long episodes = 20;
  std::uint64_t seed = 1;
};

/// Appends one Cartpole row: the Q8.24 state as doubles (raw / 2^24: exact, and to_chars writes it back exactly).
inline void add_cartpole_row(Demo& d, const cp::CartPole<cp::State>::Observation& s, std::size_t action,
                             long long episode) {
  for (const cp::State& v : s) d.x.push_back(std::ldexp(static_cast<double>(v.raw()), -cp::State::FRAC_BITS));
  d.action.push_back(static_cast<int>(action));
  d.episode.push_back(episode);
  d.line.push_back(0);
}

/// Records a Cartpole demonstration in fixed point (the MCU path); `steps` receives each episode's steps (its
/// return). The loop is run_controller_episode's, draw for draw, with a row before every step.
inline Demo record_cartpole(const CartpoleOptions& o, std::vector<double>& steps, std::ostream& err) {
  Demo d = empty_demo("cartpole", {{"source", o.source}, {"seed", std::to_string(o.seed)}});
  const cp::Demonstrator who = o.source == "pd" ? cp::Demonstrator::pd : cp::Demonstrator::mediocre;
  const cp::LinearController<cp::State> controller(who);
  chatrl::Pcg32 rng(o.seed, cp::STREAM);
  cp::CartPole<cp::State> env;
  for (long long e = 0; e < o.episodes; ++e) {
    env.reset(rng);
    while (env.steps() < cp::MAX_EPISODE_STEPS) {
      const auto s = env.observation();
      const std::size_t a = controller.act(s, rng);
      add_cartpole_row(d, s, a, e);
      if (env.step(a)) break;
    }
    steps.push_back(static_cast<double>(env.steps()));
    progress(err, "episode", e + 1, o.episodes);
  }
  return d;
}

}  // namespace record

inline const std::vector<OptionSpec>& record_options() {
  static const std::vector<OptionSpec> o = {
      {"domain", false, "keepaway | mario | cartpole"},
      {"source", false,
       "keepaway: simple-response | complex-strategy | novice | learned-policy; mario: player | learned-policy; "
       "cartpole: pd | mediocre"},
      {"episodes", false, "episodes to record (default 20, the paper's demonstrations)"},
      {"seed", false, "run seed: simulator, demonstrator and learner streams (default 1)"},
      {"out", false, "output demonstration (.csv chatrl-demo v1, or .arff); written via OUT.tmp, then renamed"},
      {"era", false, "keepaway: v19 (default) | 2003 rules"},
      {"train-hours", false, "keepaway learned-policy: simulated hours of SARSA training, the best hourly checkpoint kept (default 40)"},
      {"level-seed", false, "mario: level seed, difficulty 0 (default 0, the learning level)"},
      {"train-episodes", false, "mario learned-policy: Q-learning episodes first (default 2000)"},
      {"play-epsilon", false, "mario learned-policy: random action probability while recording (default 0: greedy)"},
  };
  return o;
}

/// Keepaway era from an option value.
inline ka::Era parse_era(const std::string& v) {
  if (v == "v19") return ka::Era::v19;
  if (v == "2003") return ka::Era::y2003;
  throw Error("option '--era' must be v19 or 2003, got '" + v + "'");
}

/// Fails early (before minutes of simulation and any progress line) when OUT.tmp cannot be created.
inline void check_writable(const std::string& path) {
  if (const std::string why = chatrl::host_io::output_path_problem(path); !why.empty()) throw Error(path, 1, 1, why);
  const std::string tmp = path + ".tmp";
  errno = 0;
  {
    std::ofstream probe(tmp, std::ios::binary | std::ios::trunc);
    if (!probe) throw Error(path, 1, 1, std::string("cannot write file: ") + std::strerror(errno));
  }
  std::remove(tmp.c_str());
}

inline int cmd_record(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  const Args args(argv, record_options());
  if (args.help()) {
    out << usage_text("chat-train record --domain keepaway|mario|cartpole --source NAME --episodes N --seed S --out F",
                      "Records a demonstration from a scripted or learned demonstrator (one row per decision).",
                      record_options());
    return 0;
  }
  const std::string domain = args.required("domain");
  const std::string source = args.required("source");
  const std::string path = args.required("out");
  const long long episodes = args.integer("episodes", 20, 1, 1000000);
  const auto seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, (1LL << 62)));
  auto only = [&](const char* opt, const char* where) {
    if (args.has(opt)) throw Error(std::string("option '--") + opt + "' applies to " + where + " only");
  };
  Demo d;
  std::vector<double> per_episode;
  std::string unit;

  if (domain == "keepaway") {
    if (source != "simple-response" && source != "complex-strategy" && source != "novice" && source != "learned-policy")
      throw Error("unknown keepaway source '" + source +
                  "' (sources: simple-response, complex-strategy, novice, learned-policy)");
    only("level-seed", "--domain mario");
    only("train-episodes", "--domain mario");
    only("play-epsilon", "--domain mario");
    if (source != "learned-policy") only("train-hours", "--source learned-policy");
    record::KeepawayOptions o;
    o.source = source;
    o.episodes = episodes;
    o.seed = seed;
    o.era = parse_era(args.get("era", "v19"));
    o.train_hours = args.number("train-hours", 40.0);
    if (!(o.train_hours > 0 && o.train_hours <= 1000)) throw Error("option '--train-hours' must be in (0, 1000]");
    check_writable(path);
    d = record::record_keepaway(o, per_episode, err);
    unit = "duration (s)";
  } else if (domain == "mario") {
    if (source != "player" && source != "learned-policy")
      throw Error("unknown mario source '" + source + "' (sources: player, learned-policy)");
    only("era", "--domain keepaway");
    only("train-hours", "--domain keepaway");
    if (source != "learned-policy") {
      only("train-episodes", "--source learned-policy");
      only("play-epsilon", "--source learned-policy");
    }
    record::MarioOptions o;
    o.source = source;
    o.episodes = episodes;
    o.seed = seed;
    o.level_seed = static_cast<std::uint64_t>(args.integer("level-seed", 0, 0, (1LL << 62)));
    o.train_episodes = args.integer("train-episodes", 2000, 0, 10000000);
    o.play_epsilon = args.number("play-epsilon", 0.0);
    if (!(o.play_epsilon >= 0 && o.play_epsilon <= 1)) throw Error("option '--play-epsilon' must be in [0, 1]");
    check_writable(path);
    d = record::record_mario(o, per_episode, err);
    unit = "score (points)";
  } else if (domain == "cartpole") {
    if (source != "pd" && source != "mediocre")
      throw Error("unknown cartpole source '" + source + "' (sources: pd, mediocre)");
    for (const char* opt : {"era", "train-hours"}) only(opt, "--domain keepaway");
    for (const char* opt : {"level-seed", "train-episodes", "play-epsilon"}) only(opt, "--domain mario");
    record::CartpoleOptions o;
    o.source = source;
    o.episodes = episodes;
    o.seed = seed;
    check_writable(path);
    d = record::record_cartpole(o, per_episode, err);
    unit = "steps";
  } else {
    throw Error("unknown domain '" + domain + "' (domains: keepaway, mario, cartpole)");
  }
  write_demo(d, path);
  const record::Stats s = record::stats_of(per_episode);
  const int dec = domain == "keepaway" ? 2 : 1;  // cartpole's steps: one decimal, as Mario's points
  out << domain << " " << source << ": " << s.n << " episodes, " << d.rows() << " rows -> " << path << "\n"
      << "episode " << unit << ": mean " << record::fmt(s.mean, dec) << ", std " << record::fmt(s.std, dec) << ", min "
      << record::fmt(s.min, dec) << ", max " << record::fmt(s.max, dec) << "\n";
  return 0;
}

}  // namespace chat_train
