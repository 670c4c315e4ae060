// SPDX-License-Identifier: MIT
// keepaway_compare.cpp: `chat-bench compare --domain keepaway --real DIR`: chatrl's Keepaway beside the real
// rcssserver 19 + keepaway framework output in DIR (the layout of ../shared/data/keepaway-real: episodes.csv,
// runs.csv, the game logs and their .kwy files; see its README). For each benchmark policy in DIR, chatrl plays
// the same policy under the same rules and the two are compared:
//   - episode durations: mean, median, quantiles, the two-sample Kolmogorov-Smirnov D against the real runs
//     pooled (every optimised-build episode but each run's first, as the data README pools them) and its
//     asymptotic p-value, beside the real system's own spread: each real run's D against the pool of the
//     policy's other runs (leave one out), and the median of those;
//   - the takeover share and the real per-run means;
//   - the data README's per-episode statistics, computed by the same code (keepaway_rcg_stats.hpp) from the real game
//     log and from chatrl's shows (formatted and parsed again, so both are rounded alike).
// Output: a Markdown report on stdout (--md FILE also writes it), --json FILE, --svg PREFIX (PREFIX_<policy>.svg:
// the two duration CDFs). Nothing is written before everything is computed.
#include "commands.hpp"
#include "io.hpp"
#include "keepaway_rcg_stats.hpp"
#include "keepaway_real.hpp"
#include "report.hpp"
#include "stats.hpp"
#include "svg.hpp"

#include "chatrl/domains/keepaway/policies.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace chatrl::bench {
namespace {

namespace ka = chatrl::domains::keepaway;
using rcg::EpisodeStats;

// ---- the real data ----

struct RealRun {
  std::string name;
  std::vector<double> durations_s;  ///< episode >= 2
  std::size_t taken = 0;
  bool logged = false;
};

struct RealPolicy {
  std::string policy;
  std::vector<RealRun> runs;
  std::vector<double> pooled() const {
    std::vector<double> v;
    for (const RealRun& r : runs) v.insert(v.end(), r.durations_s.begin(), r.durations_s.end());
    return v;
  }
  std::size_t taken() const {
    std::size_t t = 0;
    for (const RealRun& r : runs) t += r.taken;
    return t;
  }
};

/// The optimised-build runs of every benchmark policy in episodes.csv, each run's first episode left out.
std::vector<RealPolicy> read_real_episodes(const std::string& dir) {
  const Csv runs = read_csv(dir + "/runs.csv");
  if (runs.rows.empty()) throw UsageError(runs.path + ": error: no runs (a header and no rows)");
  const std::size_t r_run = runs.col("run"), r_build = runs.col("build"), r_log = runs.col("game_log_published");
  std::map<std::string, bool> logged;
  for (std::size_t i = 0; i < runs.rows.size(); ++i)
    if (runs.rows[i][r_build] == "O2") logged[runs.rows[i][r_run]] = runs.rows[i][r_log] == "1";

  const Csv eps = read_csv(dir + "/episodes.csv");
  const std::size_t c_pol = eps.col("policy"), c_run = eps.col("run"), c_build = eps.col("build"),
                    c_ep = eps.col("episode"), c_dur = eps.col("duration_cycles"), c_end = eps.col("end");
  std::vector<RealPolicy> out;
  for (const char* policy : {"hand", "random", "hold"}) {
    RealPolicy p;
    p.policy = policy;
    std::map<std::string, std::size_t> index;
    for (std::size_t i = 0; i < eps.rows.size(); ++i) {
      const auto& row = eps.rows[i];
      if (row[c_pol] != policy || row[c_build] != "O2") continue;
      const double episode = eps.number(i, c_ep), dur = eps.number(i, c_dur);
      if (dur <= 0) eps.fail(i, "duration_cycles must be positive");
      if (row[c_end] != "o" && row[c_end] != "t") eps.fail(i, "end must be o or t, got '" + row[c_end] + "'");
      if (episode < 2) continue;
      auto it = index.find(row[c_run]);
      if (it == index.end()) {
        it = index.emplace(row[c_run], p.runs.size()).first;
        RealRun r;
        r.name = row[c_run];
        r.logged = logged.count(r.name) != 0 && logged[r.name];
        p.runs.push_back(r);
      }
      RealRun& r = p.runs[it->second];
      r.durations_s.push_back(dur / 10.0);
      if (row[c_end] == "t") ++r.taken;
    }
    if (!p.runs.empty()) out.push_back(std::move(p));
  }
  if (out.empty()) throw UsageError(dir + "/episodes.csv: error: no optimised-build (O2) hand, random or hold runs");
  return out;
}

// ---- statistics ----

struct Durations {
  std::size_t n = 0;
  double mean = 0, sd = 0, se = 0, median = 0, q10 = 0, q25 = 0, q75 = 0, q90 = 0, takeover = 0;
};

Durations describe(std::vector<double> v, std::size_t taken) {
  std::sort(v.begin(), v.end());
  Durations d;
  d.n = v.size();
  d.mean = stats::mean(v);
  d.sd = stats::stddev(v);
  d.se = d.n > 1 ? d.sd / std::sqrt(static_cast<double>(d.n)) : std::nan("");
  d.median = stats::quantile(v, 0.5);
  d.q10 = stats::quantile(v, 0.1);
  d.q25 = stats::quantile(v, 0.25);
  d.q75 = stats::quantile(v, 0.75);
  d.q90 = stats::quantile(v, 0.9);
  d.takeover = static_cast<double>(taken) / static_cast<double>(v.size());
  return d;
}

/// The data README's summary of a set of episode statistics (its "Episode statistics" table).
struct StatSummary {
  std::size_t episodes = 0;
  double duration_cycles = 0, keeper_kicks = 0, keeper_kick_cmds = 0, taker_kicks = 0, taker_kick_cmds = 0,
         passes = 0, passes_clean = 0, keeper_kickable_cycles = 0, taker_kickable_cycles = 0, free_ball_cycles = 0,
         mean_free_ball_speed = 0, min_taker_dist_to_holder = 0, mean_taker_dist_to_holder = 0;
  double passes_per_10s = 0, keeper_kicks_per_cycle = 0, keeper_kickable_per_cycle = 0, taker_share = 0;
};

StatSummary summarize_stats(const std::vector<EpisodeStats>& s) {
  StatSummary r;
  r.episodes = s.size();
  double cycles = 0, passes = 0, kk = 0, kick_cycles = 0, taker_cycles = 0;
  std::vector<double> speed, dmin, dmean;
  const auto per_episode = [&](auto get) {
    double sum = 0;
    for (const EpisodeStats& e : s) sum += static_cast<double>(get(e));
    return s.empty() ? std::nan("") : sum / static_cast<double>(s.size());
  };
  r.duration_cycles = per_episode([](const EpisodeStats& e) { return e.duration(); });
  r.keeper_kicks = per_episode([](const EpisodeStats& e) { return e.keeper_kicks; });
  r.keeper_kick_cmds = per_episode([](const EpisodeStats& e) { return e.keeper_kick_cmds; });
  r.taker_kicks = per_episode([](const EpisodeStats& e) { return e.taker_kicks; });
  r.taker_kick_cmds = per_episode([](const EpisodeStats& e) { return e.taker_kick_cmds; });
  r.passes = per_episode([](const EpisodeStats& e) { return e.passes; });
  r.passes_clean = per_episode([](const EpisodeStats& e) { return e.passes_clean; });
  r.keeper_kickable_cycles = per_episode([](const EpisodeStats& e) { return e.keeper_kickable_cycles; });
  r.taker_kickable_cycles = per_episode([](const EpisodeStats& e) { return e.taker_kickable_cycles; });
  r.free_ball_cycles = per_episode([](const EpisodeStats& e) { return e.free_ball_cycles; });
  for (const EpisodeStats& e : s) {
    cycles += static_cast<double>(e.duration());
    passes += static_cast<double>(e.passes);
    kk += static_cast<double>(e.keeper_kicks);
    kick_cycles += static_cast<double>(e.keeper_kickable_cycles);
    taker_cycles += static_cast<double>(e.taker_kickable_cycles);
    if (std::isfinite(e.mean_free_ball_speed)) speed.push_back(e.mean_free_ball_speed);
    if (std::isfinite(e.min_taker_dist_to_holder)) dmin.push_back(e.min_taker_dist_to_holder);
    if (std::isfinite(e.mean_taker_dist_to_holder)) dmean.push_back(e.mean_taker_dist_to_holder);
  }
  r.mean_free_ball_speed = stats::mean(speed);
  r.min_taker_dist_to_holder = stats::mean(dmin);
  r.mean_taker_dist_to_holder = stats::mean(dmean);
  r.passes_per_10s = 100 * passes / cycles;
  r.keeper_kicks_per_cycle = kk / cycles;
  r.keeper_kickable_per_cycle = kick_cycles / cycles;
  r.taker_share = taker_cycles / cycles;
  return r;
}

// ---- chatrl's side ----

struct ChatrlRun {
  std::vector<double> durations_s;
  std::size_t taken = 0;
  std::vector<EpisodeStats> stats;
  rcg::ContestProfile contest;
  double wall_s = 0;
};

/// chatrl's run of `policy`; with_stats: the game-log statistics too (through the show observer), else durations
/// only (the seed spread's runs).
ChatrlRun run_chatrl(const std::string& policy, std::int64_t episodes, std::uint64_t seed, bool held_ball_belief,
                     bool with_stats = true) {
  using S = Q16_16;
  ka::Game<S> game(ka::Era::v19, seed);  // eval's defaults: quantised vision, the 150 ms see cadence
  game.sim().rules_mut().held_ball_belief = held_ball_belief;
  ka::BenchmarkPolicy<S> brain(policy == "random" ? ka::PolicyKind::random
                               : policy == "hold" ? ka::PolicyKind::hold
                                                  : ka::PolicyKind::hand,
                               seed);
  rcg::StatsObserver<S> obs(game.world());
  ChatrlRun r;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t e = 0; e < episodes; ++e) {
    const ka::EpisodeRecord rec = with_stats ? game.episode(brain, obs) : game.episode(brain);
    r.durations_s.push_back(rec.duration() / 10.0);
    if (rec.cause == ka::EndCause::taken) ++r.taken;
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (with_stats) {
    r.stats = obs.stats();
    r.contest = obs.contest();
  }
  return r;
}

// ---- the seed spread: KS D at other seeds ----

/// One policy's D, mean and takeover share at each seed of the spread (durations only).
struct SeedSpread {
  std::string policy;
  std::vector<double> d, mean_s, takeover;
  double d_median = 0;
  std::size_t within = 0;  ///< seeds whose D is at most the real runs' leave-one-out median
};

/// Seeds FIRST-LAST (at most 64), or none for "".
std::vector<std::uint64_t> parse_seed_range(const std::string& v) {
  std::vector<std::uint64_t> out;
  if (v.empty()) return out;
  const std::size_t dash = v.find('-');
  char* end = nullptr;
  const auto num = [&](const std::string& t) {
    errno = 0;
    const unsigned long long x = std::strtoull(t.c_str(), &end, 10);
    if (t.empty() || t[0] == '-' || end == t.c_str() || *end != '\0' || errno != 0)
      throw UsageError("--spread-seeds expects FIRST-LAST (e.g. 101-108), got '" + v + "'");
    return static_cast<std::uint64_t>(x);
  };
  const std::uint64_t lo = num(v.substr(0, dash)), hi = dash == std::string::npos ? lo : num(v.substr(dash + 1));
  if (hi < lo || hi - lo >= 64) throw UsageError("--spread-seeds: FIRST-LAST must hold 1 to 64 seeds, got '" + v + "'");
  for (std::uint64_t x = lo; x <= hi; ++x) out.push_back(x);
  return out;
}

// ---- one policy's comparison ----

struct PolicyComparison {
  std::string policy;
  Durations real, chatrl;
  double d = 0, p = 0;
  std::vector<std::pair<std::string, double>> loo_d;  ///< each real run's D against the others' pool
  double loo_median = 0;
  double run_mean_min = 0, run_mean_max = 0;
  std::string logged_run;
  StatSummary real_stats, chatrl_stats;
  rcg::ContestProfile real_contest, chatrl_contest;
  std::vector<double> real_sorted, chatrl_sorted;
};

PolicyComparison compare_policy(const RealPolicy& real, const std::vector<EpisodeStats>& real_stats,
                                const rcg::ContestProfile& real_contest, const std::string& logged_run,
                                const ChatrlRun& ours) {
  PolicyComparison c;
  c.real_contest = real_contest;
  c.chatrl_contest = ours.contest;
  c.policy = real.policy;
  const std::vector<double> pooled = real.pooled();
  c.real = describe(pooled, real.taken());
  c.chatrl = describe(ours.durations_s, ours.taken);
  c.d = stats::ks_d(pooled, ours.durations_s);
  c.p = stats::ks_p(c.d, pooled.size(), ours.durations_s.size());
  std::vector<double> ds, means;
  for (std::size_t r = 0; r < real.runs.size(); ++r) {
    std::vector<double> others;
    for (std::size_t q = 0; q < real.runs.size(); ++q)
      if (q != r) others.insert(others.end(), real.runs[q].durations_s.begin(), real.runs[q].durations_s.end());
    means.push_back(stats::mean(real.runs[r].durations_s));
    if (others.empty()) continue;
    const double d = stats::ks_d(real.runs[r].durations_s, others);
    c.loo_d.emplace_back(real.runs[r].name, d);
    ds.push_back(d);
  }
  c.loo_median = stats::median(ds);
  c.run_mean_min = *std::min_element(means.begin(), means.end());
  c.run_mean_max = *std::max_element(means.begin(), means.end());
  c.logged_run = logged_run;
  c.real_stats = summarize_stats(real_stats);
  c.chatrl_stats = summarize_stats(ours.stats);
  c.real_sorted = pooled;
  std::sort(c.real_sorted.begin(), c.real_sorted.end());
  c.chatrl_sorted = ours.durations_s;
  std::sort(c.chatrl_sorted.begin(), c.chatrl_sorted.end());
  return c;
}

// ---- output ----

std::string f2(double v, int digits = 2) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

struct StatRow {
  const char* name;
  const char* key;  ///< the JSON key
  double StatSummary::*field;
  int digits;
};

constexpr StatRow STAT_ROWS[] = {
    {"duration (cycles)", "duration_cycles", &StatSummary::duration_cycles, 2},
    {"keeper kicks", "keeper_kicks", &StatSummary::keeper_kicks, 2},
    {"keeper kick commands", "keeper_kick_cmds", &StatSummary::keeper_kick_cmds, 2},
    {"taker kicks", "taker_kicks", &StatSummary::taker_kicks, 2},
    {"taker kick commands", "taker_kick_cmds", &StatSummary::taker_kick_cmds, 2},
    {"passes", "passes", &StatSummary::passes, 2},
    {"passes without a taker near", "passes_clean", &StatSummary::passes_clean, 2},
    {"keeper-kickable cycles", "keeper_kickable_cycles", &StatSummary::keeper_kickable_cycles, 2},
    {"taker-kickable cycles (taker contact)", "taker_kickable_cycles", &StatSummary::taker_kickable_cycles, 2},
    {"free-ball cycles", "free_ball_cycles", &StatSummary::free_ball_cycles, 2},
    {"free-ball speed (m/cycle)", "mean_free_ball_speed", &StatSummary::mean_free_ball_speed, 3},
    {"min taker distance to holder (m)", "min_taker_dist_to_holder", &StatSummary::min_taker_dist_to_holder, 3},
    {"mean taker distance to holder (m)", "mean_taker_dist_to_holder", &StatSummary::mean_taker_dist_to_holder, 3},
    {"passes per 10 s of play", "passes_per_10s", &StatSummary::passes_per_10s, 2},
    {"keeper kicks per cycle", "keeper_kicks_per_cycle", &StatSummary::keeper_kicks_per_cycle, 3},
    {"keeper-kickable share of cycles", "keeper_kickable_share", &StatSummary::keeper_kickable_per_cycle, 3},
    {"taker-kickable share of cycles", "taker_kickable_share", &StatSummary::taker_share, 3},
};

/// The gates, evaluated on the numbers (never on a target): name, met, what was measured.
struct Gate {
  std::string name;
  bool met;
  std::string measured;
};

double rel(double ours, double real) { return (ours - real) / real; }

std::vector<Gate> gates_of(const PolicyComparison& c) {
  std::vector<Gate> g;
  g.push_back({c.policy + ": KS D vs the pooled real runs <= the real runs' median leave-one-out D", c.d <= c.loo_median,
               f2(c.d, 4) + " vs " + f2(c.loo_median, 4)});
  if (c.policy == "hold") {
    g.push_back({"hold: mean inside the real per-run range", c.chatrl.mean >= c.run_mean_min && c.chatrl.mean <= c.run_mean_max,
                 f2(c.chatrl.mean, 3) + " s vs " + f2(c.run_mean_min) + "-" + f2(c.run_mean_max) + " s"});
    g.push_back({"hold: takeover share within 5 points of the pooled real one",
                 std::fabs(c.chatrl.takeover - c.real.takeover) <= 0.05,
                 f2(100 * c.chatrl.takeover, 1) + " % vs " + f2(100 * c.real.takeover, 1) + " %"});
  }
  if (c.policy == "hand" && c.real_stats.episodes > 0) {
    const auto within10 = [&](const char* what, double ours, double real, int digits) {
      g.push_back({std::string("hand: ") + what + " within 10 % of the game log", std::fabs(rel(ours, real)) <= 0.10,
                   f2(ours, digits) + " vs " + f2(real, digits) + " (" + (rel(ours, real) >= 0 ? "+" : "") +
                       f2(100 * rel(ours, real), 1) + " %)"});
    };
    within10("passes per 10 s", c.chatrl_stats.passes_per_10s, c.real_stats.passes_per_10s, 2);
    within10("keeper-kickable cycles per episode", c.chatrl_stats.keeper_kickable_cycles,
             c.real_stats.keeper_kickable_cycles, 2);
    within10("keeper-kickable share of cycles", c.chatrl_stats.keeper_kickable_per_cycle,
             c.real_stats.keeper_kickable_per_cycle, 3);
    within10("free-ball speed", c.chatrl_stats.mean_free_ball_speed, c.real_stats.mean_free_ball_speed, 3);
  }
  return g;
}

std::string markdown(const std::vector<PolicyComparison>& cs, std::int64_t episodes, std::uint64_t seed,
                     bool held_ball_belief, const std::vector<std::uint64_t>& seeds, const std::vector<SeedSpread>& spread) {
  std::ostringstream m;
  m << "# Keepaway 3v2: chatrl beside the real soccer server\n\n"
    << "chatrl: " << episodes << " episodes per policy, seed " << seed
    << ", v19 rules, eval's defaults (fixed point, quantised vision, 150 ms see cadence"
    << (held_ball_belief ? "; --held-ball-belief on" : "") << "). Real: rcssserver 19 + the "
       "keepaway framework, optimised-build runs, each run's first episode left out, pooled.\n\n"
    << "## Episode durations (s)\n\n"
    << "| policy | system | episodes | mean +- se | sd | q10 | q25 | median | q75 | q90 | takeover |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : cs) {
    for (int k = 0; k < 2; ++k) {
      const Durations& d = k == 0 ? c.real : c.chatrl;
      m << "| " << c.policy << " | " << (k == 0 ? "real (pooled)" : "chatrl") << " | " << d.n << " | " << f2(d.mean, 3)
        << " +- " << f2(d.se, 3) << " | " << f2(d.sd) << " | " << f2(d.q10, 1) << " | " << f2(d.q25, 1) << " | "
        << f2(d.median, 1) << " | " << f2(d.q75, 1) << " | " << f2(d.q90, 1) << " | " << f2(100 * d.takeover, 1)
        << " % |\n";
    }
  }
  m << "\n## Distributions: KS D against the real system's own spread\n\n"
    << "| policy | KS D chatrl vs pooled real | p | real runs | real per-run means (s) | each real run's D vs the "
       "other runs (sorted) | median |\n|---|---|---|---|---|---|---|\n";
  for (const auto& c : cs) {
    std::vector<double> ds;
    for (const auto& x : c.loo_d) ds.push_back(x.second);
    std::sort(ds.begin(), ds.end());
    std::string list;
    for (double d : ds) list += (list.empty() ? "" : " ") + f2(d, 3);
    m << "| " << c.policy << " | " << f2(c.d, 4) << " | " << (c.p < 1e-4 ? "< 1e-4" : f2(c.p, 4)) << " | "
      << c.loo_d.size() << " | " << f2(c.run_mean_min) << "-" << f2(c.run_mean_max) << " | " << list << " | "
      << f2(c.loo_median, 4) << " |\n";
  }
  m << "\nThe median is the usual one (the mean of the two middle values for an even count).\n";
  for (const auto& c : cs) {
    if (c.real_stats.episodes == 0) continue;
    m << "\n## " << c.policy << ": per-episode statistics (means per episode; " << c.logged_run << ", "
      << c.real_stats.episodes << " episodes, vs chatrl, " << c.chatrl_stats.episodes << " episodes)\n\n"
      << "| statistic | real game log | chatrl | chatrl - real |\n|---|---|---|---|\n";
    for (const StatRow& r : STAT_ROWS) {
      const double a = c.real_stats.*r.field, b = c.chatrl_stats.*r.field;
      m << "| " << r.name << " | " << f2(a, r.digits) << " | " << f2(b, r.digits) << " | " << (b - a >= 0 ? "+" : "")
        << f2(b - a, r.digits) << " (" << (b - a >= 0 ? "+" : "") << f2(100 * rel(b, a), 1) << " %) |\n";
    }
  }
  for (const auto& c : cs) {
    if (c.real_stats.episodes == 0) continue;
    m << "\n## " << c.policy << ": the contested ball, cycle by cycle\n\n"
      << "Cycles in which a keeper has the ball (within 1.085 m), by the nearest taker's distance to the ball; what "
         "the holder and that taker do in the step to the next cycle. Cycles per episode, then shares of those cycles; "
         "taker closing = how much nearer the ball it gets per cycle (m). Real | chatrl.\n\n"
      << "| nearest taker (m) | cycles per episode | holder kicks | holder turns | holder loses the ball | taker dashes "
         "| taker turns | taker closing (m) |\n|---|---|---|---|---|---|---|---|\n";
    for (int b = 0; b < rcg::ContestProfile::BINS; ++b) {
      const auto k = static_cast<std::size_t>(b);
      const auto cell = [&](const std::array<double, rcg::ContestProfile::BINS>& real_v,
                            const std::array<double, rcg::ContestProfile::BINS>& ours_v, bool per_episode, int digits) {
        const double rn = per_episode ? static_cast<double>(c.real_contest.episodes) : c.real_contest.cycles[k];
        const double on = per_episode ? static_cast<double>(c.chatrl_contest.episodes) : c.chatrl_contest.cycles[k];
        return f2(real_v[k] / rn, digits) + " \\| " + f2(ours_v[k] / on, digits);
      };
      m << "| " << rcg::ContestProfile::BIN_NAMES[b] << " | "
        << cell(c.real_contest.cycles, c.chatrl_contest.cycles, true, 2) << " | "
        << cell(c.real_contest.holder_kicks, c.chatrl_contest.holder_kicks, false, 3) << " | "
        << cell(c.real_contest.holder_turns, c.chatrl_contest.holder_turns, false, 3) << " | "
        << cell(c.real_contest.lost, c.chatrl_contest.lost, false, 3) << " | "
        << cell(c.real_contest.taker_dashes, c.chatrl_contest.taker_dashes, false, 3) << " | "
        << cell(c.real_contest.taker_turns, c.chatrl_contest.taker_turns, false, 3) << " | "
        << cell(c.real_contest.closing_m, c.chatrl_contest.closing_m, false, 3) << " |\n";
    }
  }
  if (!spread.empty()) {
    m << "\n## Seed spread: KS D at seeds " << seeds.front() << "-" << seeds.back() << "\n\n"
      << "The same runs (" << episodes << " episodes per policy) at each of " << seeds.size()
      << " other seeds, durations only: how much of D is the seed.\n\n"
      << "| policy | KS D per seed | median D | real LOO median | seeds within it | mean (s), min-max | takeover, min-max |\n"
      << "|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < spread.size(); ++i) {
      const SeedSpread& sp = spread[i];
      m << "| " << sp.policy << " |";
      for (double d : sp.d) m << " " << f2(d, 3);
      const auto [mlo, mhi] = std::minmax_element(sp.mean_s.begin(), sp.mean_s.end());
      const auto [tlo, thi] = std::minmax_element(sp.takeover.begin(), sp.takeover.end());
      m << " | " << f2(sp.d_median, 4) << " | " << f2(cs[i].loo_median, 4) << " | " << sp.within << " of " << sp.d.size()
        << " | " << f2(*mlo, 3) << "-" << f2(*mhi, 3) << " | " << f2(100 * *tlo, 1) << "-" << f2(100 * *thi, 1) << " % |\n";
    }
  }
  m << "\n## The issue's gates\n\n| gate | measured | |\n|---|---|---|\n";
  for (const auto& c : cs)
    for (const Gate& g : gates_of(c)) m << "| " << g.name << " | " << g.measured << " | " << (g.met ? "met" : "**missed**") << " |\n";
  return m.str();
}

/// s as a JSON string (quotes, backslashes and control characters escaped).
std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') {
      o += '\\';
      o += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(ch)));
      o += b;
    } else {
      o += ch;
    }
  }
  return o + "\"";
}

std::string json_of(const std::vector<PolicyComparison>& cs, std::int64_t episodes, std::uint64_t seed,
                    bool held_ball_belief, const std::string& dir, const std::vector<std::uint64_t>& seeds,
                    const std::vector<SeedSpread>& spread, double wall) {
  const auto list = [](const std::vector<double>& v) {
    std::string o = "[";
    for (std::size_t k = 0; k < v.size(); ++k) o += (k ? ", " : "") + json_number(v[k]);
    return o + "]";
  };
  const auto dur = [](const Durations& d) {
    return "{\"episodes\": " + std::to_string(d.n) + ", \"mean_s\": " + json_number(d.mean) +
           ", \"se_s\": " + json_number(d.se) + ", \"sd_s\": " + json_number(d.sd) + ", \"q10_s\": " + json_number(d.q10) +
           ", \"q25_s\": " + json_number(d.q25) + ", \"median_s\": " + json_number(d.median) +
           ", \"q75_s\": " + json_number(d.q75) + ", \"q90_s\": " + json_number(d.q90) +
           ", \"takeover_share\": " + json_number(d.takeover) + "}";
  };
  const auto st = [](const StatSummary& s) {
    std::string o = "{\"episodes\": " + std::to_string(s.episodes);
    for (const StatRow& r : STAT_ROWS) o += std::string(", \"") + r.key + "\": " + json_number(s.*r.field);
    return o + "}";
  };
  std::string o = "{\"domain\": \"keepaway\", \"command\": \"compare\", \"real\": " + json_string(dir) +
                  ", \"episodes\": " + std::to_string(episodes) + ", \"seed\": " + std::to_string(seed) +
                  ", \"era\": \"v19\", \"held_ball_belief\": " + (held_ball_belief ? "true" : "false") +
                  ", \"policies\": [";
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const auto& c = cs[i];
    o += i ? ",\n  " : "\n  ";
    o += "{\"policy\": " + json_string(c.policy) + ", \"real\": " + dur(c.real) + ", \"chatrl\": " + dur(c.chatrl) +
         ", \"ks_d\": " + json_number(c.d) + ", \"ks_p\": " + json_number(c.p) + ", \"real_run_mean_range_s\": [" +
         json_number(c.run_mean_min) + ", " + json_number(c.run_mean_max) + "], \"real_leave_one_out_d\": {";
    for (std::size_t k = 0; k < c.loo_d.size(); ++k)
      o += (k ? ", " : "") + json_string(c.loo_d[k].first) + ": " + json_number(c.loo_d[k].second);
    o += "}, \"real_leave_one_out_d_median\": " + json_number(c.loo_median);
    if (c.real_stats.episodes > 0)
      o += ", \"game_log\": " + json_string(c.logged_run) + ", \"stats_real\": " + st(c.real_stats) + ", \"stats_chatrl\": " +
           st(c.chatrl_stats);
    o += ", \"gates\": [";
    const auto g = gates_of(c);
    for (std::size_t k = 0; k < g.size(); ++k)
      o += std::string(k ? ", " : "") + "{\"gate\": " + json_string(g[k].name) + ", \"measured\": " +
           json_string(g[k].measured) + ", \"met\": " + (g[k].met ? "true" : "false") + "}";
    o += "]}";
  }
  o += "\n ]";
  if (!spread.empty()) {
    o += ", \"seed_spread\": {\"seeds\": [";
    for (std::size_t k = 0; k < seeds.size(); ++k) o += (k ? ", " : "") + std::to_string(seeds[k]);
    o += "], \"policies\": [";
    for (std::size_t i = 0; i < spread.size(); ++i) {
      const SeedSpread& sp = spread[i];
      o += std::string(i ? ",\n  " : "\n  ") + "{\"policy\": " + json_string(sp.policy) + ", \"ks_d\": " + list(sp.d) +
           ", \"ks_d_median\": " + json_number(sp.d_median) + ", \"within_real_leave_one_out_median\": " +
           std::to_string(sp.within) + ", \"mean_s\": " + list(sp.mean_s) + ", \"takeover_share\": " + list(sp.takeover) +
           "}";
    }
    o += "\n ]}";
  }
  o += ", \"wall_s\": " + json_number(wall) + "}\n";
  return o;
}

std::string cdf_svg(const PolicyComparison& c) {
  Plot plot{"Keepaway 3v2, " + c.policy + " keepers: episode-duration CDF, chatrl (" + std::to_string(c.chatrl.n) +
                " episodes) vs the real server (" + std::to_string(c.real.n) + " pooled), KS D " + f2(c.d, 3),
            "episode duration (s)", "share of episodes <= x", {}};
  for (int k = 0; k < 2; ++k) {
    const std::vector<double>& v = k == 0 ? c.real_sorted : c.chatrl_sorted;
    Series s{k == 0 ? "real server (pooled runs)" : "chatrl", {}, {}, {}, {}};
    const double hi = stats::quantile(k == 0 ? c.real_sorted : c.chatrl_sorted, 0.99);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i + 1 < v.size() && v[i + 1] == v[i]) continue;  // one point per distinct value: the step's top
      if (v[i] > hi) break;
      s.x.push_back(v[i]);
      s.y.push_back(static_cast<double>(i + 1) / static_cast<double>(v.size()));
    }
    plot.series.push_back(s);
  }
  return render_svg(plot);
}

const char* HELP =
    "usage: chat-bench compare --domain keepaway --real DIR [--episodes N=2000] [--seed S=31] [--threads T=2]\n"
    "         [--held-ball-belief off|on=off] [--spread-seeds FIRST-LAST] [--md FILE] [--json FILE] [--svg PREFIX]\n"
    "chatrl's Keepaway 3v2 beside the real rcssserver 19 + keepaway framework output in DIR (episodes.csv, runs.csv,\n"
    "v19-<policy>-log.rcg[.gz] and .kwy; ../shared/data/keepaway-real): for hand, random and hold, duration\n"
    "distributions (KS D against the pooled real runs and the real runs' own leave-one-out D), takeover shares, and\n"
    "the per-episode statistics of both game logs. --svg PREFIX writes PREFIX_<policy>.svg (duration CDFs).\n"
    "--spread-seeds 101-108 re-runs each policy at those seeds (durations only) and reports D per seed and its median.\n";

}  // namespace

int keepaway_compare(const Args& args) {
  if (args.flag("help")) {
    std::fputs(HELP, stdout);
    return 0;
  }
  const std::string dir = args.str("real", "");
  const std::int64_t episodes = args.integer("episodes", 2000, 10, 10000000);
  const auto seed = static_cast<std::uint64_t>(args.integer("seed", 31, 0, INT64_MAX));
  const std::int64_t threads = args.integer("threads", 2, 1, 256);
  const bool held = args.choice("held-ball-belief", "off", {"off", "on"}) == "on";
  const std::vector<std::uint64_t> seeds = parse_seed_range(args.str("spread-seeds", ""));
  const std::string md_path = args.output("md"), json_path = args.output("json"), svg_prefix = args.str("svg", "");
  args.reject_unused();
  if (!svg_prefix.empty())  // PREFIX_<policy>.svg for every policy that may be written
    for (const char* policy : {"hand", "random", "hold"}) args.check_output("svg", svg_prefix + "_" + policy + ".svg");
  if (dir.empty()) throw UsageError("compare: --real DIR is required (the real server's data folder)");
  if (std::error_code ec; !std::filesystem::is_directory(dir, ec)) throw UsageError(dir + ": error: not a directory");

  const auto t0 = std::chrono::steady_clock::now();
  // Everything of the real side is read and checked before chatrl runs.
  const std::vector<RealPolicy> real = read_real_episodes(dir);
  std::vector<std::vector<EpisodeStats>> real_stats(real.size());
  std::vector<rcg::ContestProfile> real_contest(real.size());
  std::vector<std::string> logged(real.size());
  for (std::size_t i = 0; i < real.size(); ++i) {
    for (const RealRun& r : real[i].runs) {
      if (!r.logged) continue;
      std::string rcg_path = dir + "/" + r.name + ".rcg.gz";
      if (!std::filesystem::exists(rcg_path)) rcg_path = dir + "/" + r.name + ".rcg";
      std::fprintf(stderr, "compare: reading %s\n", rcg_path.c_str());
      const auto shows = rcg::read_rcg(rcg_path);
      const auto eps = rcg::read_kwy(dir + "/" + r.name + ".kwy");
      real_stats[i] = rcg::log_stats(shows, eps, true, rcg_path);
      real_contest[i] = rcg::log_contest(shows, eps, true, rcg_path);
      logged[i] = r.name;
      break;
    }
  }

  // chatrl's runs, one per policy, `threads` at a time.
  std::vector<ChatrlRun> ours(real.size());
  for (std::size_t b = 0; b < real.size(); b += static_cast<std::size_t>(threads)) {
    std::vector<std::future<ChatrlRun>> fs;
    for (std::size_t i = b; i < real.size() && i < b + static_cast<std::size_t>(threads); ++i) {
      std::fprintf(stderr, "compare: chatrl %s, %lld episodes, seed %llu\n", real[i].policy.c_str(),
                   static_cast<long long>(episodes), static_cast<unsigned long long>(seed));
      fs.push_back(std::async(std::launch::async, run_chatrl, real[i].policy, episodes, seed, held, true));
    }
    for (std::size_t k = 0; k < fs.size(); ++k) ours[b + k] = fs[k].get();
  }

  std::vector<PolicyComparison> cs;
  for (std::size_t i = 0; i < real.size(); ++i) cs.push_back(compare_policy(real[i], real_stats[i], real_contest[i], logged[i], ours[i]));

  // The seed spread: every (policy, seed) pair, `threads` at a time.
  std::vector<SeedSpread> spread;
  if (!seeds.empty()) {
    std::fprintf(stderr, "compare: seed spread, seeds %llu-%llu\n", static_cast<unsigned long long>(seeds.front()),
                 static_cast<unsigned long long>(seeds.back()));
    const std::size_t jobs = real.size() * seeds.size();
    std::vector<ChatrlRun> runs(jobs);
    for (std::size_t b = 0; b < jobs; b += static_cast<std::size_t>(threads)) {
      std::vector<std::future<ChatrlRun>> fs;
      for (std::size_t j = b; j < jobs && j < b + static_cast<std::size_t>(threads); ++j)
        fs.push_back(std::async(std::launch::async, run_chatrl, real[j / seeds.size()].policy, episodes,
                                seeds[j % seeds.size()], held, false));
      for (std::size_t k = 0; k < fs.size(); ++k) runs[b + k] = fs[k].get();
    }
    for (std::size_t i = 0; i < real.size(); ++i) {
      SeedSpread sp;
      sp.policy = real[i].policy;
      const std::vector<double> pooled = real[i].pooled();
      for (std::size_t k = 0; k < seeds.size(); ++k) {
        const ChatrlRun& r = runs[i * seeds.size() + k];
        sp.d.push_back(stats::ks_d(pooled, r.durations_s));
        sp.mean_s.push_back(stats::mean(r.durations_s));
        sp.takeover.push_back(static_cast<double>(r.taken) / static_cast<double>(r.durations_s.size()));
        if (sp.d.back() <= cs[i].loo_median) ++sp.within;
      }
      sp.d_median = stats::median(sp.d);
      spread.push_back(sp);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::string md = markdown(cs, episodes, seed, held, seeds, spread);
  OutputFiles out;  // every file published, or none
  if (!md_path.empty()) out.add(md_path, md);
  if (!json_path.empty()) out.add(json_path, json_of(cs, episodes, seed, held, dir, seeds, spread, wall));
  if (!svg_prefix.empty())
    for (const auto& c : cs) out.add(svg_prefix + "_" + c.policy + ".svg", cdf_svg(c));
  out.commit();
  std::fputs(md.c_str(), stdout);
  std::fprintf(stderr, "compare: %.1f s wall\n", wall);
  return 0;
}

}  // namespace chatrl::bench

namespace chatrl::bench {

namespace {

const char* KS_HELP =
    "usage: chat-bench ks --domain keepaway --a F.kwy[,F.kwy...] --b G.kwy[,G.kwy...] [--label-a A=a] [--label-b B=b]\n"
    "         [--json FILE]\n"
    "Two sets of Keepaway episode logs (.kwy: the real server's, or chatrl's `eval --kwy`), each set's durations\n"
    "pooled: episodes, mean, takeover share, and the two-sample KS D and p between the sets with the 5 % critical D.\n"
    "Whether two builds give the same distribution: bench/keepaway_distribution_check.sh runs both and calls this.\n";

struct KwySet {
  std::string label;
  std::vector<std::string> files;
  std::vector<double> durations_s;
  std::size_t taken = 0;
};

KwySet read_kwy_set(const std::string& label, const std::string& list) {
  KwySet s;
  s.label = label;
  std::stringstream ss(list);
  for (std::string f; std::getline(ss, f, ',');) {
    if (f.empty()) throw UsageError("ks: an empty file name in '" + list + "'");
    s.files.push_back(f);
  }
  if (s.files.empty()) throw UsageError("ks: --a and --b each need at least one .kwy file");
  for (const std::string& f : s.files)  // every file read and checked before anything is printed
    for (const rcg::KwyEpisode& e : rcg::read_kwy(f)) {
      s.durations_s.push_back(static_cast<double>(e.end - e.start) / 10.0);
      if (e.cause == 't') ++s.taken;
    }
  return s;
}

}  // namespace

int keepaway_ks(const Args& args) {
  if (args.flag("help")) {
    std::fputs(KS_HELP, stdout);
    return 0;
  }
  const std::string a_list = args.str("a", ""), b_list = args.str("b", "");
  const std::string la = args.str("label-a", "a"), lb = args.str("label-b", "b");
  const std::string json_path = args.output("json");
  args.reject_unused();
  if (a_list.empty() || b_list.empty()) throw UsageError("ks: --a and --b are required (comma-separated .kwy files)");
  const std::array<KwySet, 2> sets = {read_kwy_set(la, a_list), read_kwy_set(lb, b_list)};
  const std::size_t n = sets[0].durations_s.size(), m = sets[1].durations_s.size();
  const double d = stats::ks_d(sets[0].durations_s, sets[1].durations_s), p = stats::ks_p(d, n, m);
  const double crit = 1.36 * std::sqrt(static_cast<double>(n + m) / (static_cast<double>(n) * static_cast<double>(m)));
  std::string md = "| set | logs | episodes | mean (s) | takeover |\n|---|---|---|---|---|\n";
  std::string js = "{\"sets\": [";
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const KwySet& s = sets[k];
    const double mean = stats::mean(s.durations_s);
    const double share = static_cast<double>(s.taken) / static_cast<double>(s.durations_s.size());
    char row[256];
    std::snprintf(row, sizeof row, "| %s | %zu | %zu | %.3f | %.1f %% |\n", s.label.c_str(), s.files.size(),
                  s.durations_s.size(), mean, 100 * share);
    md += row;
    js += std::string(k ? ", " : "") + "{\"label\": " + json_string(s.label) +
          ", \"logs\": " + std::to_string(s.files.size()) + ", \"episodes\": " + std::to_string(s.durations_s.size()) +
          ", \"mean_s\": " + json_number(mean) + ", \"takeover\": " + json_number(share) + "}";
  }
  char line[256];
  std::snprintf(line, sizeof line, "\nKS D %.4f, p %.3g; 5 %% critical D %.4f: %s at 5 %%\n", d, p, crit,
                d > crit ? "the distributions differ" : "no difference");
  md += line;
  js += "], \"ks_d\": " + json_number(d) + ", \"ks_p\": " + json_number(p) +
        ", \"critical_d_05\": " + json_number(crit) + ", \"differ_05\": " + (d > crit ? "true" : "false") + "}\n";
  OutputFiles out;
  if (!json_path.empty()) out.add(json_path, js);
  out.commit();
  std::fputs(md.c_str(), stdout);
  return 0;
}

}  // namespace chatrl::bench
