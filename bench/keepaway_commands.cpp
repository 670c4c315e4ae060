// SPDX-License-Identifier: MIT
// keepaway_commands.cpp: `chat-bench eval --domain keepaway` (the framework's benchmark keeper policies,
// research notes 3.5 and 6.1) and `chat-bench learn --domain keepaway` (SMDP SARSA keepers, notes 5; the
// curves of notes 6.1/6.3 and the paper's Table 3 areas). Simulation runs in Q16.16 (the MCU path) by default
// or in the double reference (--scalar double). Trials run in parallel threads; progress goes to stderr,
// JSON to stdout; --kwy FILE writes the framework's episode log (first trial) via FILE.tmp and a rename, and
// --rcg FILE the soccer server's game log of the same run (keepaway_rcg.hpp; 3v2 on 20 m), streamed the same way.
#include "commands.hpp"
#include "io.hpp"
#include "keepaway_rcg.hpp"
#include "keepaway_real.hpp"
#include "report.hpp"
#include "runner.hpp"
#include "stats.hpp"
#include "svg.hpp"

#include "chatrl/train/learned_policy.hpp"
#include "chatrl/domains/keepaway/demonstrators.hpp"
#include "chatrl/domains/keepaway/agent.hpp"
#include "chatrl/domains/keepaway/kwy.hpp"
#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/domains/keepaway/policies.hpp"
#include "chatrl/host/real.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <type_traits>
#include <climits>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace chatrl::bench {
namespace {

namespace ka = chatrl::domains::keepaway;

ka::Era parse_era(const Args& args) {
  return args.choice("era", "v19", {"v19", "2003"}) == "2003" ? ka::Era::y2003 : ka::Era::v19;
}

void append_kwy(std::string& log, const ka::EpisodeRecord& r) {
  char line[ka::KWY_LINE_MAX];
  const std::size_t n = ka::format_kwy_line(r, line, sizeof line);
  log.append(line, n);
}

/// What the players perceive (--vision, --see): see spec.hpp Rules and domains/keepaway/README.md, "Perception".
struct Perception {
  std::string vision = "quantised";  // exact | quantised (the ball) | all (the ball, and the players for the holder)
  bool see_150ms = true;
  bool held_ball_belief = false;  // --held-ball-belief on: spec.hpp Rules::held_ball_belief
  template <class S>
  void apply(ka::Rules<S>& r) const {
    r.quantised_vision = vision != "exact";
    r.see_players = vision == "all";
    r.see_cadence = see_150ms;
    r.held_ball_belief = held_ball_belief;
  }
};

Perception parse_perception(const Args& args) {
  Perception p;
  p.vision = args.choice("vision", "quantised", {"quantised", "exact", "all"});
  p.see_150ms = args.choice("see", "150ms", {"cycle", "150ms"}) == "150ms";
  p.held_ball_belief = args.choice("held-ball-belief", "off", {"off", "on"}) == "on";
  if (p.held_ball_belief && !p.see_150ms)
    throw UsageError("--held-ball-belief on needs the see cadence (--see 150ms): with a see every cycle there is no unseen cycle");
  return p;
}

/// --keepers N --takers M --region L: the game's sizes, one of the compiled teams (with_team).
struct TeamSize {
  int keepers = 3, takers = 2, region = 20;
  bool is_default() const { return keepers == 3 && takers == 2 && region == 20; }
  /// The JSON fields naming a game other than 3v2 on 20 m (none for 3v2: its output stays as it was).
  std::string json() const {
    if (is_default()) return "";
    return "\"keepers\": " + std::to_string(keepers) + ", \"takers\": " + std::to_string(takers) +
           ", \"region_m\": " + std::to_string(region) + ", ";
  }
};

TeamSize parse_team(const Args& args) {
  TeamSize t;
  t.keepers = static_cast<int>(args.integer("keepers", 3, 3, 5));
  t.takers = static_cast<int>(args.integer("takers", t.keepers - 1, 2, 4));
  t.region = args.choice("region", "20", {"20", "30"}) == "30" ? 30 : 20;
  if (t.takers != t.keepers - 1)
    throw UsageError("--keepers " + std::to_string(t.keepers) + " --takers " + std::to_string(t.takers) +
                     ": the compiled games are 3v2, 4v3 and 5v4");
  return t;
}

/// "3v2", "4v3 (30 m)", ...
std::string team_name(const TeamSize& t) {
  return std::to_string(t.keepers) + "v" + std::to_string(t.takers) +
         (t.region == 20 ? "" : " (" + std::to_string(t.region) + " m)");
}

// This file is compiled twice: on its own for 3v2 on 20 m, and by keepaway_teams.cpp with
// CHATRL_BENCH_KEEPAWAY_TEAMS defined for the other sizes (one unit with every size cost the 3v2 path 1.3 % more
// host instructions per cycle: GCC's unit-wide inlining then compiles its simulator differently).
#ifdef CHATRL_BENCH_KEEPAWAY_TEAMS
inline constexpr bool OTHER_TEAMS = true;
#else
inline constexpr bool OTHER_TEAMS = false;
#endif

/// Calls f(T{}) for the Team of `t`, of this unit's sizes (OTHER_TEAMS): each size is its own instantiation, so
/// 3v2 on 20 m keeps its constants.
template <class F>
decltype(auto) with_team(const TeamSize& t, F&& f) {
  if constexpr (OTHER_TEAMS) {
    if (t.region == 30) {
      if (t.keepers == 4) return f(ka::Team<4, 3, 30>{});
      if (t.keepers == 5) return f(ka::Team<5, 4, 30>{});
      return f(ka::Team<3, 2, 30>{});
    }
    if (t.keepers == 4) return f(ka::Team<4, 3>{});
    return f(ka::Team<5, 4>{});
  } else {
    return f(ka::Team3v2{});
  }
}

struct EvalResult {
  std::vector<double> durations_s;
  std::size_t taken = 0;
  double wall_s = 0;
  std::string kwy;
  std::shared_ptr<chatrl::host_io::StagedFile> rcg;  ///< --rcg: the game log, written, published by report()
};

/// The game log of a run, for 3v2 on 20 m (the other sizes refuse --rcg when parsing); null without --rcg.
template <class S, class T>
std::unique_ptr<rcg::RcgWriter<S>> open_rcg(const std::string& path, const ka::Game<S, T>& game) {
  if constexpr (std::is_same_v<T, ka::Team3v2>) {
    if (!path.empty()) return std::make_unique<rcg::RcgWriter<S>>(path, game.world(), game.sim().rules());
  }
  return nullptr;
}

/// One episode, through the RcgWriter when the run writes a game log.
template <class S, class T, class Brain>
ka::EpisodeRecord play_episode(ka::Game<S, T>& game, Brain& brain, rcg::RcgWriter<S>* log) {
  if constexpr (std::is_same_v<T, ka::Team3v2>) {
    if (log != nullptr) return game.episode(brain, *log);
  }
  return game.episode(brain);
}

/// --rcg FILE writes 3v2 on 20 m only.
void check_rcg(const std::string& path, const TeamSize& team) {
  if (!path.empty() && !team.is_default()) throw UsageError("--rcg: the game log is written for 3v2 on 20 m only");
}

template <class S, class Brain>
EvalResult run_eval_with(Brain& brain, std::int64_t episodes, std::uint64_t seed, ka::Era era, const Perception& pc,
                         bool want_kwy, const std::string& rcg_path) {
  ka::Game<S, typename Brain::Team> game(era, seed);
  pc.apply(game.sim().rules_mut());
  EvalResult r;
  if (want_kwy) r.kwy = ka::kwy_header<typename Brain::Team>();
  const auto log = open_rcg(rcg_path, game);
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t e = 0; e < episodes; ++e) {
    const ka::EpisodeRecord rec = play_episode(game, brain, log.get());
    r.durations_s.push_back(rec.duration() / 10.0);
    if (rec.cause == ka::EndCause::taken) ++r.taken;
    if (want_kwy) append_kwy(r.kwy, rec);
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (log) r.rcg = std::make_shared<chatrl::host_io::StagedFile>(log->finish());
  return r;
}

/// Benchmark policies (random, hold, hand) and the scripted Table 1 demonstrators (demonstrators.hpp).
template <class S, class T = ka::Team3v2>
EvalResult run_eval(const std::string& policy, std::int64_t episodes, std::uint64_t seed, ka::Era era,
                    const Perception& pc, bool want_kwy, double learned_hours, const std::string& rcg_path) {
  if (policy == "learned-policy") {
    if constexpr (!std::is_same_v<T, ka::Team3v2>) {
      throw UsageError("--policy learned-policy is 3v2 on 20 m only");
    } else if constexpr (std::is_same_v<S, Q16_16>) {
      // chat-train record's learned demonstrator: framework-parameter SARSA, its best checkpoint played greedily.
      chat_train::record::LearnedSpec spec;
      spec.hours = learned_hours;
      auto keepers = chat_train::record::train_keepers(spec, seed, era, &std::cerr);
      return run_eval_with<S>(*keepers, episodes, seed, era, pc, want_kwy, rcg_path);
    } else {
      throw UsageError("--policy learned-policy runs on the fixed-point path only (--scalar fixed)");
    }
  }
  if (policy == "simple-response" || policy == "complex-strategy" || policy == "novice") {
    ka::Demonstrator<S, T> brain(policy == "simple-response"    ? ka::DemonstratorKind::simple_response
                                 : policy == "complex-strategy" ? ka::DemonstratorKind::complex_strategy
                                                                : ka::DemonstratorKind::novice,
                                 seed);
    return run_eval_with<S>(brain, episodes, seed, era, pc, want_kwy, rcg_path);
  }
  ka::BenchmarkPolicy<S, T> brain(policy == "random" ? ka::PolicyKind::random
                                  : policy == "hold" ? ka::PolicyKind::hold
                                                     : ka::PolicyKind::hand,
                                  seed);
  return run_eval_with<S>(brain, episodes, seed, era, pc, want_kwy, rcg_path);
}

// ---- learning ----

struct LearnOptions {
  double hours;
  std::int64_t trials, threads;
  std::uint64_t seed;
  ka::ParamSet params;
  ka::Era era;
  Perception perception;
  bool fixed;
  ka::KeeperTables tables;
  std::size_t memory;  ///< weights per action in each table (--memory; 3v2 only below the default)
  std::string kwy_path, svg_path, rcg_path;
  std::string real_dir;
  std::vector<RealHour> real_hours;  ///< --real DIR: the real server's learning run
  bool json;
  TeamSize team;
};

struct Trial {
  std::vector<double> start_h, duration_s;  // per episode: cumulative training time at its start, duration
  std::size_t taken = 0;
  double wall_s = 0, sim_h = 0;
  std::string kwy;
  std::shared_ptr<chatrl::host_io::StagedFile> rcg;  ///< trial 0 with --rcg: the game log, published by report()
  std::size_t keepers_bytes = 0;  ///< sizeof the keepers' learners (their weight tables and traces)
};

template <class S, class Keepers>
Trial run_learning_trial_with(const LearnOptions& o, std::int64_t trial, bool want_kwy, runner::Counter& cycles) {
  const std::uint64_t seed = o.seed * 1000003ULL + static_cast<std::uint64_t>(trial);
  auto game = std::make_unique<ka::Game<S, typename Keepers::Team>>(o.era, seed);
  o.perception.apply(game->sim().rules_mut());
  auto keepers = std::make_unique<Keepers>(Keepers::params_of(o.params), seed);  // ~0.9 MB: on the heap
  Trial t;
  t.keepers_bytes = sizeof(Keepers);
  if (want_kwy) t.kwy = ka::kwy_header<typename Keepers::Team>();
  const auto log = open_rcg(trial == 0 ? o.rcg_path : std::string(), *game);
  const auto limit = static_cast<std::int64_t>(o.hours * static_cast<double>(ka::CYCLES_PER_HOUR));
  std::int64_t elapsed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (elapsed < limit) {
    const ka::EpisodeRecord rec = play_episode(*game, *keepers, log.get());
    t.start_h.push_back(static_cast<double>(elapsed) / static_cast<double>(ka::CYCLES_PER_HOUR));
    t.duration_s.push_back(rec.duration() / 10.0);
    if (rec.cause == ka::EndCause::taken) ++t.taken;
    elapsed += rec.duration();
    cycles += rec.duration();
    if (want_kwy) append_kwy(t.kwy, rec);
  }
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.sim_h = static_cast<double>(elapsed) / static_cast<double>(ka::CYCLES_PER_HOUR);
  if (log) t.rcg = std::make_shared<chatrl::host_io::StagedFile>(log->finish());
  return t;
}

/// Memory weights per action; below the default, the smallest trace list (one state's tiles: the same bits at the
/// parameter sets' lambda = 0, less RAM), as the small-memory MCU demo has.
template <class S, class W, class T, std::size_t Memory>
Trial run_learning_trial_sized(const LearnOptions& o, std::int64_t trial, bool want_kwy, runner::Counter& cycles) {
  constexpr std::size_t TRACES = Memory == ka::DEFAULT_MEMORY ? ka::TRACE_CAPACITY : ka::ONE_STATE_TRACES<Memory, T>;
  if (o.tables == ka::KeeperTables::shared)
    return run_learning_trial_with<S, ka::LearningKeepers<W, Memory, ka::KeeperTables::shared, T, TRACES>>(
        o, trial, want_kwy, cycles);
  return run_learning_trial_with<S, ka::LearningKeepers<W, Memory, ka::KeeperTables::per_keeper, T, TRACES>>(
      o, trial, want_kwy, cycles);
}

/// The table sizes --memory offers (weights per action): the default, and three smaller ones for the small-memory
/// question of issue 22 (the MCU demos use 1,024); 3v2 only below the default, which parse() checks.
template <class S, class W, class T = ka::Team3v2>
Trial run_learning_trial(const LearnOptions& o, std::int64_t trial, bool want_kwy, runner::Counter& cycles) {
  if constexpr (std::is_same_v<T, ka::Team3v2>) {
    if (o.memory == 4096) return run_learning_trial_sized<S, W, T, 4096>(o, trial, want_kwy, cycles);
    if (o.memory == 1024) return run_learning_trial_sized<S, W, T, 1024>(o, trial, want_kwy, cycles);
    if (o.memory == 256) return run_learning_trial_sized<S, W, T, 256>(o, trial, want_kwy, cycles);
  }
  return run_learning_trial_sized<S, W, T, ka::DEFAULT_MEMORY>(o, trial, want_kwy, cycles);
}

/// Mean episode duration per simulated hour (episodes binned by their start time), hours [0, H).
std::vector<double> hourly_means(const Trial& t, int hours) {
  std::vector<double> sum(static_cast<std::size_t>(hours), 0.0), n(static_cast<std::size_t>(hours), 0.0);
  for (std::size_t e = 0; e < t.start_h.size(); ++e) {
    const auto h = static_cast<std::size_t>(t.start_h[e]);
    if (h >= sum.size()) continue;
    sum[h] += t.duration_s[e];
    n[h] += 1;
  }
  for (std::size_t h = 0; h < sum.size(); ++h) sum[h] = n[h] > 0 ? sum[h] / n[h] : std::nan("");
  return sum;
}

/// The framework's winsum 1000 0.01 curve (KA-AB tools/winsum.cc): 1,000-episode window mean, exponentially
/// filtered, against training hours after the first window; sampled every `every_h` hours.
std::vector<std::pair<double, double>> winsum_curve(const Trial& t, std::size_t window, double alpha, double every_h) {
  std::vector<std::pair<double, double>> out;
  if (t.duration_s.size() <= window) window = t.duration_s.size() / 2;
  if (window == 0) return out;
  double sum = 0;
  for (std::size_t i = 0; i < window; ++i) sum += t.duration_s[i];
  double filtered = sum, x_h = 0, next_x = 0;
  for (std::size_t e = window; e < t.duration_s.size(); ++e) {
    if (x_h >= next_x) {
      out.emplace_back(x_h, filtered / static_cast<double>(window));
      next_x += every_h;
    }
    sum += t.duration_s[e] - t.duration_s[e - window];
    x_h += t.duration_s[e] / 3600.0;
    filtered = (1 - alpha) * filtered + alpha * sum;
  }
  return out;
}

std::string fmt1(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

/// `chat-bench learn --domain keepaway` for the runner: one job per trial (seed S * 1000003 + t); the first trial
/// keeps the .kwy log when --kwy asks for it.
struct KeepawayLearn {
  using Options = LearnOptions;
  using Trial = bench::Trial;
  static const char* help() {
    return
        "usage: chat-bench learn --domain keepaway --method no-prior [--hours H=20] [--trials K=5] [--seed S=1]\n"
        "         [--params paper|framework] [--era v19|2003] [--vision quantised|exact|all] [--see cycle|150ms=150ms]\n"
        "         [--held-ball-belief off|on=off] [--scalar fixed|double] [--tables per-keeper|shared=per-keeper]\n"
        "         [--memory 16384|4096|1024|256=16384] [--threads T=2] [--kwy FILE] [--rcg FILE] [--svg FILE]\n"
        "         [--real DIR] [--json] [--keepers 3|4|5=3 --takers N-1 --region 20|30=20]\n"
        "SMDP SARSA keepers (13 variables x 32 tilings; N v M: 4N + 2M - 3); paper: alpha 0.05, epsilon 0.1; framework: alpha 0.125,\n"
        "epsilon 0.01; gamma 1, lambda 0. --tables shared: one weight table for the three keepers (the framework's\n"
        "hive mind). --memory: weights per action in each table (3v2 only below 16384; the MCU demos use 1024). Curves: mean duration per simulated hour, and the winsum 1000 0.01 curve. --rcg FILE: the first\n"
        "trial's soccer-server game log (3v2; about 2 KB per cycle, 1.4 GB for 20 h). --real DIR: the real server's learning run (DIR/learning_by_hour.csv) on\n"
        "the plot and in the JSON.\n";
  }
  static Options parse(const Args& args) {
    (void)args.choice("method", "no-prior", {"no-prior"});
    LearnOptions o{};
    o.hours = args.real("hours", 20.0, 0.01, 10000.0);
    o.trials = args.integer("trials", 5, 1, 10000);
    o.threads = args.integer("threads", 2, 1, 256);
    o.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, INT64_MAX / 2000000));
    o.params = args.choice("params", "paper", {"paper", "framework"}) == "framework" ? ka::ParamSet::framework
                                                                                    : ka::ParamSet::paper;
    o.era = parse_era(args);
    o.perception = parse_perception(args);
    o.fixed = args.choice("scalar", "fixed", {"fixed", "double"}) == "fixed";
    o.tables = args.choice("tables", "per-keeper", {"per-keeper", "shared"}) == "shared" ? ka::KeeperTables::shared
                                                                                          : ka::KeeperTables::per_keeper;
    o.memory = static_cast<std::size_t>(std::stoull(args.choice("memory", "16384", {"16384", "4096", "1024", "256"})));
    o.kwy_path = args.output("kwy");
    o.rcg_path = args.output("rcg");
    o.svg_path = args.output("svg");
    o.real_dir = args.str("real", "");
    o.json = args.flag("json");
    o.team = parse_team(args);
    check_rcg(o.rcg_path, o.team);
    if (o.memory != ka::DEFAULT_MEMORY && !o.team.is_default())
      throw UsageError("--memory " + std::to_string(o.memory) +
                       ": smaller tables are built for 3v2 only (--keepers 3)");
    if (!o.real_dir.empty()) o.real_hours = read_real_learning(o.real_dir);  // checked before the run
    args.reject_unused();
    return o;
  }
  static std::int64_t jobs(const Options& o) { return o.trials; }
  static std::int64_t threads(const Options& o) { return o.threads; }
  static std::string progress_label(const Options&) { return "keepaway learn simulated cycles"; }
  static std::size_t units(const Options& o) {
    return static_cast<std::size_t>(o.hours * static_cast<double>(ka::CYCLES_PER_HOUR)) *
           static_cast<std::size_t>(o.trials);
  }
  static Trial run_trial(const Options& o, std::int64_t t, runner::Counter& cycles) {
    const bool kwy = !o.kwy_path.empty() && t == 0;
    return with_team(o.team, [&](auto team) {
      using T = decltype(team);
      return o.fixed ? run_learning_trial<Q16_16, Q16_16, T>(o, t, kwy, cycles)
                     : run_learning_trial<RealD, RealD, T>(o, t, kwy, cycles);
    });
  }

  static int report(const Options& o, const std::vector<Trial>& trials, double wall) {
    OutputFiles out;  // the .kwy, the SVG and the game log: all published, or none
    if (!o.kwy_path.empty()) out.add(o.kwy_path, trials[0].kwy);

    const int hours = static_cast<int>(std::ceil(o.hours - 1e-9));
    std::vector<std::vector<double>> hourly;
    std::vector<double> area, area5, final_hour, trial_speed;
    double sim_h_total = 0, wall_total = 0;
    for (const Trial& t : trials) {
      hourly.push_back(hourly_means(t, hours));
      double a = 0, a5 = 0;
      for (int h = 0; h < hours; ++h) {
        const double m = hourly.back()[static_cast<std::size_t>(h)];
        const double width = std::min(1.0, o.hours - h);
        if (std::isfinite(m)) {
          a += m * width;
          if (h < 5) a5 += m * width;
        }
      }
      area.push_back(a);
      area5.push_back(a5);
      final_hour.push_back(hourly.back().back());
      sim_h_total += t.sim_h;
      wall_total += t.wall_s;
      trial_speed.push_back(t.wall_s > 0 ? t.sim_h / t.wall_s : std::nan(""));
    }
    std::vector<double> mean_hourly(static_cast<std::size_t>(hours), 0.0);
    for (int h = 0; h < hours; ++h) {
      std::vector<double> v;
      for (const auto& c : hourly) v.push_back(c[static_cast<std::size_t>(h)]);
      mean_hourly[static_cast<std::size_t>(h)] = stats::mean(v);
    }
    const double speed = wall_total > 0 ? sim_h_total / wall_total : std::nan("");  // per core

    if (!o.svg_path.empty()) {
      Plot plot{"Keepaway " + team_name(o.team) + ", SMDP SARSA (" + ka::to_string(o.params) + " parameters, " +
                    ka::to_string(o.era) + " rules" +
                    (o.tables == ka::KeeperTables::shared ? ", one shared table" : "") + "): mean of " +
                    std::to_string(o.trials) + " trials, 95 % CI",
                "training time (simulated hours)", "episode duration (s)", {}};
      Series s{"chatrl", {}, {}, {}, {}};
      for (int h = 0; h < hours; ++h) {
        std::vector<double> v;
        for (const auto& c : hourly) v.push_back(c[static_cast<std::size_t>(h)]);
        const double m = stats::mean(v), hw = v.size() > 1 ? stats::ci95_halfwidth(v) : 0.0;
        s.x.push_back(h + 0.5);
        s.y.push_back(m);
        s.lo.push_back(m - hw);
        s.hi.push_back(m + hw);
      }
      plot.series.push_back(s);
      if (!o.real_hours.empty()) {
        Series r{"real server, 32 h run", {}, {}, {}, {}};
        for (const RealHour& h : o.real_hours) {
          r.x.push_back(h.hour + 0.5);
          r.y.push_back(h.mean_duration_s);
        }
        plot.series.push_back(r);
      } else if (o.params == ka::ParamSet::framework && o.era == ka::Era::v19 && hours >= 20 && o.team.is_default()) {
        // The real system's trial L2 (rcssserver 19 + the framework's learner, research notes 6.1), per bin of
        // simulated hours (0, 1, 2, 3-4, 5-6, 7-9, 10-12, 13-15, 16-20) at the bins' centres.
        plot.series.push_back(Series{"real system (L2)",
                                     {0.5, 1.5, 2.5, 4.0, 6.0, 8.5, 11.5, 14.5, 18.5},
                                     {4.6, 6.1, 6.6, 7.2, 7.8, 9.0, 10.3, 10.6, 10.5},
                                     {},
                                     {}});
      }
      out.add(o.svg_path, render_svg(plot));
    }
    if (trials[0].rcg) out.adopt(std::move(*trials[0].rcg));
    out.commit();

    const Summary sa = summarize(area), sf = summarize(final_hour), s5 = summarize(area5);
    if (o.json) {
      std::string curve = "[";
      for (std::size_t i = 0; i < trials.size(); ++i) {
        curve += i ? ", [" : "[";
        for (int h = 0; h < hours; ++h)
          curve += (h ? ", [" : "[") + json_number(h + 0.5) + ", " + json_number(hourly[i][static_cast<std::size_t>(h)]) + "]";
        curve += "]";
      }
      curve += "]";
      std::string winsum = "[";
      for (std::size_t i = 0; i < trials.size(); ++i) {
        const auto w = winsum_curve(trials[i], 1000, 0.01, 0.25);
        winsum += i ? ", [" : "[";
        for (std::size_t k = 0; k < w.size(); ++k)
          winsum += (k ? ", [" : "[") + json_number(w[k].first) + ", " + json_number(w[k].second) + "]";
        winsum += "]";
      }
      winsum += "]";
      std::vector<double> episodes, takeover;
      for (const Trial& t : trials) {
        episodes.push_back(static_cast<double>(t.duration_s.size()));
        takeover.push_back(static_cast<double>(t.taken) / static_cast<double>(t.duration_s.size()));
      }
      std::printf("{\"domain\": \"keepaway\", %s\"method\": \"no-prior\", \"params\": \"%s\", \"era\": \"%s\", "
                  "\"vision\": \"%s\", \"see\": \"%s\",%s \"scalar\": \"%s\", \"tables\": \"%s\", \"memory\": %zu, "
                  "\"keepers_bytes\": %zu, \"hours\": %s, \"trials\": %lld, \"seed\": %llu,\n",
                  o.team.json().c_str(), ka::to_string(o.params), ka::to_string(o.era), o.perception.vision.c_str(), o.perception.see_150ms ? "150ms" : "cycle",
                  o.perception.held_ball_belief ? " \"held_ball_belief\": \"on\"," : "",
                  o.fixed ? "fixed" : "double", ka::to_string(o.tables), o.memory, trials[0].keepers_bytes,
                  json_number(o.hours).c_str(), static_cast<long long>(o.trials),
                  static_cast<unsigned long long>(o.seed));
      std::printf(" \"curve\": %s,\n \"curve_winsum\": %s,\n", curve.c_str(), winsum.c_str());
      std::printf(" \"mean_hourly_duration_s\": %s,\n", json_array(mean_hourly).c_str());
      std::printf(" \"total_reward_sh\": {\"per_trial\": %s, \"mean\": %s, \"std\": %s},\n", json_array(area).c_str(),
                  json_number(sa.mean).c_str(), json_number(sa.std).c_str());
      std::printf(" \"total_reward_5h_sh\": {\"per_trial\": %s, \"mean\": %s},\n", json_array(area5).c_str(),
                  json_number(s5.mean).c_str());
      std::printf(" \"final_hour_mean_s\": %s, \"final_hour_per_trial_s\": %s,\n", json_number(sf.mean).c_str(),
                  json_array(final_hour).c_str());
      if (!o.real_hours.empty()) {
        std::vector<double> rh;
        for (const RealHour& h : o.real_hours) rh.push_back(h.mean_duration_s);
        std::printf(" \"real_hourly_duration_s\": %s,\n", json_array(rh).c_str());
      }
      std::printf(" \"episodes_per_trial\": %s, \"takeover_fraction_per_trial\": %s,\n", json_array(episodes).c_str(),
                  json_array(takeover).c_str());
      std::printf(" \"simulated_hours_per_s_per_core\": %s, \"wall_s\": %s}\n", json_number(speed).c_str(),
                  json_number(wall).c_str());
    } else {
      std::printf("Keepaway %s SMDP SARSA, %s parameters, %s rules, %s tables of %zu weights per action (%zu B of "
                  "learners), %lld trials of %.1f h\n\n",
                  team_name(o.team).c_str(), ka::to_string(o.params), ka::to_string(o.era), ka::to_string(o.tables),
                  o.memory, trials[0].keepers_bytes, static_cast<long long>(o.trials), o.hours);
      std::printf("| hour | mean duration (s) |\n|---|---|\n");
      for (int h = 0; h < hours; ++h) std::printf("| %d | %s |\n", h, fmt1(mean_hourly[static_cast<std::size_t>(h)]).c_str());
      std::printf("\narea %.1f s h (sd %.1f), first 5 h %.1f s h, final hour %.2f s; %.1f simulated h/s per core\n",
                  sa.mean, sa.std, s5.mean, sf.mean, speed);
    }
    return 0;
  }
};

/// `chat-bench eval --domain keepaway`: a keeper policy's episodes against the hand-coded takers.
struct KeepawayEval {
  struct Options {
    std::string policy;
    std::int64_t episodes;
    std::uint64_t seed;
    double learned_hours;
    ka::Era era;
    Perception perception;
    bool fixed, json;
    std::string kwy_path, rcg_path;
    TeamSize team;
  };
  using Result = EvalResult;
  static const char* help() {
    return
        "usage: chat-bench eval --domain keepaway --policy random|hold|hand|simple-response|complex-strategy|novice|\n"
        "         learned-policy [--learned-hours H=40]\n"
        "         [--episodes N=2000] [--seed S=1]\n"
        "         [--era v19|2003] [--vision quantised|exact|all] [--see cycle|150ms=150ms] [--scalar fixed|double] [--kwy FILE]\n"
        "         [--held-ball-belief off|on=off] [--rcg FILE] [--json]\n"
        "         [--keepers 3|4|5=3 --takers N-1 --region 20|30=20]\n"
        "Runs the framework's benchmark keeper policy against the hand-coded takers; reports episode durations.\n"
        "--kwy FILE: the episode log; --rcg FILE: the soccer server's game log (3v2: every cycle's positions,\n"
        "velocities, body angles, kick flags and counters; replays in the standard soccer monitor).\n";
  }
  static Options parse(const Args& args) {
    Options o;
    o.policy = args.choice(
        "policy", "hand", {"random", "hold", "hand", "simple-response", "complex-strategy", "novice", "learned-policy"});
    o.episodes = args.integer("episodes", 2000, 1, 100000000);
    o.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, INT64_MAX));
    o.learned_hours = o.policy == "learned-policy" ? args.real("learned-hours", 40, 0.01, 1000) : 0;
    o.era = parse_era(args);
    o.perception = parse_perception(args);
    o.fixed = args.choice("scalar", "fixed", {"fixed", "double"}) == "fixed";
    o.kwy_path = args.output("kwy");
    o.rcg_path = args.output("rcg");
    o.json = args.flag("json");
    o.team = parse_team(args);
    check_rcg(o.rcg_path, o.team);
    args.reject_unused();
    return o;
  }
  static Result run(const Options& o) {
    const bool kwy = !o.kwy_path.empty();
    return with_team(o.team, [&](auto team) {
      using T = decltype(team);
      return o.fixed ? run_eval<Q16_16, T>(o.policy, o.episodes, o.seed, o.era, o.perception, kwy, o.learned_hours, o.rcg_path)
                     : run_eval<RealD, T>(o.policy, o.episodes, o.seed, o.era, o.perception, kwy, o.learned_hours, o.rcg_path);
    });
  }
  static int report(const Options& o, const Result& r, double) {
    OutputFiles out;  // the .kwy and the game log: both published, or neither
    if (!o.kwy_path.empty()) out.add(o.kwy_path, r.kwy);
    if (r.rcg) out.adopt(std::move(*r.rcg));
    out.commit();
    const Summary s = summarize(r.durations_s);
    const double se = s.n > 1 ? s.std / std::sqrt(static_cast<double>(s.n)) : std::nan("");
    const double take = static_cast<double>(r.taken) / static_cast<double>(o.episodes);
    double total_s = 0;
    for (double d : r.durations_s) total_s += d;
    const double sim_h_per_s = r.wall_s > 0 ? total_s / 3600.0 / r.wall_s : std::nan("");
    std::fprintf(stderr, "keepaway eval: %lld episodes of %s in %.2f s wall (%.1f simulated h/s)\n",
                 static_cast<long long>(o.episodes), o.policy.c_str(), r.wall_s, sim_h_per_s);
    if (o.json) {
      std::printf("{\"domain\": \"keepaway\", %s\"policy\": \"%s\", \"era\": \"%s\", \"vision\": \"%s\", \"see\": \"%s\",%s \"scalar\": \"%s\", "
                  "\"seed\": %llu, \"episodes\": %lld, \"mean_duration_s\": %s, \"std_duration_s\": %s, "
                  "\"stderr_duration_s\": %s, \"median_duration_s\": %s, \"takeover_fraction\": %s, "
                  "\"simulated_hours_per_s\": %s%s}\n",
                  o.team.json().c_str(), o.policy.c_str(), ka::to_string(o.era), o.perception.vision.c_str(),
                  o.perception.see_150ms ? "150ms" : "cycle",
                  o.perception.held_ball_belief ? " \"held_ball_belief\": \"on\"," : "", o.fixed ? "fixed" : "double",
                  static_cast<unsigned long long>(o.seed), static_cast<long long>(o.episodes), json_number(s.mean).c_str(),
                  json_number(s.std).c_str(), json_number(se).c_str(), json_number(stats::median(r.durations_s)).c_str(),
                  json_number(take).c_str(), json_number(sim_h_per_s).c_str(),
                  o.policy == "learned-policy" ? (", \"learned_hours\": " + json_number(o.learned_hours)).c_str() : "");
    } else {
      std::printf("keepaway %s%s (%s rules): %lld episodes, mean %.2f s (sd %.2f, se %.2f, median %.1f), takeover %.1f %%\n",
                  o.team.is_default() ? "" : (team_name(o.team) + " ").c_str(), o.policy.c_str(), ka::to_string(o.era),
                  static_cast<long long>(o.episodes), s.mean, s.std, se,
                  stats::median(r.durations_s), 100 * take);
    }
    return 0;
  }
};

}  // namespace

#ifdef CHATRL_BENCH_KEEPAWAY_TEAMS
int keepaway_team_eval(const Args& args) { return runner::eval<KeepawayEval>(args); }

int keepaway_team_learn(const Args& args) { return runner::learn<KeepawayLearn>(args); }
#else
int keepaway_team_eval(const Args& args);   // keepaway_teams.cpp
int keepaway_team_learn(const Args& args);  // keepaway_teams.cpp

int keepaway_eval(const Args& args) {
  if (!args.flag("help") && !parse_team(args).is_default()) return keepaway_team_eval(args);
  return runner::eval<KeepawayEval>(args);
}

int keepaway_learn(const Args& args) {
  if (!args.flag("help") && !parse_team(args).is_default()) return keepaway_team_learn(args);
  return runner::learn<KeepawayLearn>(args);
}
#endif

}  // namespace chatrl::bench
