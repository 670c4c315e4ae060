// SPDX-License-Identifier: MIT
// mario_experiment.cpp: `chat-bench experiment --domain mario`, CHAT section 5 (Figure 1). Each trial records
// 20 episodes of the scripted player (the paper's human, demonstrators.hpp) on the learning level, fits every
// method's model in process (chat-train's trainers; core's integer evaluators), and learns --episodes episodes
// of Q-learning (alpha 1/320, epsilon 0.1, gamma 0.9) on that level with PPR (phi0 = PhiD = 0.9999 per tick,
// default action a0 = no keys): no-prior, hat1 (J48, always followed), dthat (leaf accuracy >= 0.85), gphat
// (all 12 actions' diagonal Gaussians, posterior >= 0.8), nnhat (softmax >= 0.6), ensemble (gphat voting over
// 0.5..0.9). Same level and agent seed for every method of a trial. Performance is the episode's score;
// the jumpstart window (20 episodes) is about phi's half-life (6,931 ticks = 14 episodes of ~500 ticks).
#include "commands.hpp"
#include "experiment.hpp"
#include "merge.hpp"
#include "mario_common.hpp"
#include "models.hpp"

#include "chatrl/confidence/ensemble.hpp"
#include "chatrl/domains/mario/agent.hpp"
#include "chatrl/domains/mario/demonstrators.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

namespace chatrl::bench {
namespace {

namespace mario = chatrl::domains::mario;
namespace ex = experiment;

struct Options {
  std::vector<std::string> methods;
  std::string json_path, csv_path, svg_path, md_path;
  std::int64_t trials = 10, threads = 2, demo_episodes = 20, jumpstart_episodes = 20, episodes = 3000, block = 100;
  std::pair<std::int64_t, std::int64_t> range{0, 10};
  std::uint64_t seed = 1, level_seed = 0;
  double t_gp = 0.8, t_nn = 0.6, t_dt = 0.85, phi_decay = 0.9999;
};

using namespace mario_common;  // Agent, Env, P, record, fit_method, make_ppr, learn_episode

struct Job {
  std::int64_t trial;
  std::string method;
  ex::Curve curve;
  double demo_score = 0, accuracy = std::nan(""), depth = std::nan(""), clusters = std::nan("");
  std::uint64_t model_decisions = 0;
};

void run_job(const Options& o, const mario::Level& level, Job& job) {
  const std::uint64_t seed = o.seed * 1000003ULL + static_cast<std::uint64_t>(job.trial);
  const Demonstration demo = record(level, seed, o.demo_episodes, job.demo_score);
  const Fitted fit = fit_method(job.method, fit_data(demo), o.t_gp, o.t_nn, o.t_dt);
  job.depth = fit.depth;
  job.accuracy = fit.accuracy;
  job.clusters = fit.clusters;
  auto agent = std::make_unique<Agent>();
  auto env = std::make_unique<Env>();
  Pcg32 rng(seed, 0x61676e74ULL);
  Ppr<P, P> ppr = make_ppr(o.phi_decay, fit.threshold);
  for (std::int64_t e = 0; e < o.episodes; ++e) {
    const mario::EpisodeResult r = learn_episode(*agent, *env, level, rng, ppr, job.method, fit.model.get());
    job.curve.t.push_back(static_cast<double>(e));
    job.curve.y.push_back(r.score);
  }
  job.model_decisions = ppr.counts().model;
}

/// The options of a command line (`--help` handled by the caller).
Options parse_options(const Args& args) {
  Options o;
  o.methods = ex::parse_methods(args.str("methods", "no-prior,hat1,gphat,nnhat,dthat"));
  for (const auto& m : o.methods)
    if (m == "hat2") throw UsageError("--methods: hat2 (one-vs-all pass trees) is Keepaway's; Mario has hat1");
  o.trials = args.integer("trials", 10, 1, 100000);
  o.episodes = args.integer("episodes", 3000, 1, 10000000);
  o.block = args.integer("block", 100, 1, 10000000);
  o.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, INT64_MAX));
  o.level_seed = static_cast<std::uint64_t>(args.integer("level-seed", 0, 0, INT64_MAX));
  o.threads = args.integer("threads", 2, 1, 256);
  o.range = ex::parse_range(args.str("trial-range", ""), o.trials);
  o.demo_episodes = args.integer("demo-episodes", 20, 1, 100000);
  o.jumpstart_episodes = args.integer("jumpstart-episodes", 20, 1, 10000000);
  o.phi_decay = args.real("phi-decay", 0.9999, 0, 1);
  o.t_gp = args.real("threshold-gp", 0.8, 0, 1);
  o.t_nn = args.real("threshold-nn", 0.6, 0, 1);
  o.t_dt = args.real("threshold-dt", 0.85, 0, 1);
  o.json_path = args.str("json", "");
  o.csv_path = args.str("csv", "");
  o.svg_path = args.str("svg", "");
  o.md_path = args.str("md", "");
  args.reject_unused();
  return o;
}

/// Every option that changes a result, as canonical strings: what merge compares and re-parses.
std::string settings_of(const Options& o) {
  std::string methods;
  for (const auto& m : o.methods) methods += (methods.empty() ? "" : ",") + m;
  return settings_json({{"methods", methods},
                        {"trials", std::to_string(o.trials)},
                        {"episodes", std::to_string(o.episodes)},
                        {"block", std::to_string(o.block)},
                        {"seed", std::to_string(o.seed)},
                        {"level-seed", std::to_string(o.level_seed)},
                        {"demo-episodes", std::to_string(o.demo_episodes)},
                        {"jumpstart-episodes", std::to_string(o.jumpstart_episodes)},
                        {"phi-decay", exact_number(o.phi_decay)},
                        {"threshold-gp", exact_number(o.t_gp)},
                        {"threshold-nn", exact_number(o.t_nn)},
                        {"threshold-dt", exact_number(o.t_dt)}});
}

/// One (trial, method) run reduced to what the statistics need; merge reads these back from "raw".
struct Row {
  std::int64_t trial = 0;
  std::string method;
  std::vector<double> bins;
  double js = 0, area = 0, last = 0, acc = 0, depth = 0, clusters = 0, decisions = 0, demo = 0;
};

std::size_t num_bins(const Options& o) { return static_cast<std::size_t>((o.episodes + o.block - 1) / o.block); }

Row row_of(const Options& o, const Job& j) {
  const double width = static_cast<double>(o.block);
  Row r;
  r.trial = j.trial;
  r.method = j.method;
  r.bins = ex::binned(j.curve, width, num_bins(o));
  r.js = ex::first_mean(j.curve, static_cast<std::size_t>(o.jumpstart_episodes));
  r.area = ex::area(r.bins, width, static_cast<double>(o.episodes));
  r.last = r.bins.back();
  r.acc = j.accuracy;
  r.depth = j.depth;
  r.clusters = j.clusters;
  r.decisions = static_cast<double>(j.model_decisions);
  r.demo = j.demo_score;
  return r;
}

std::string raw_json(const std::vector<Row>& rows) {
  std::string s = "[";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    s += std::string(i ? ",\n  " : "\n  ") + "{\"trial\": " + std::to_string(r.trial) + ", \"method\": \"" + r.method +
         "\", \"jumpstart\": " + exact_number(r.js) + ", \"area\": " + exact_number(r.area) + ", \"last\": " +
         exact_number(r.last) + ", \"accuracy\": " + exact_number(r.acc) + ", \"depth\": " + exact_number(r.depth) +
         ", \"clusters\": " + exact_number(r.clusters) + ", \"model_decisions\": " + exact_number(r.decisions) +
         ", \"demo_score\": " + exact_number(r.demo) + ", \"bins\": " + exact_array(r.bins) + "}";
  }
  return s + "]";
}

/// Tables, JSON, CSV and SVG from the rows (trial order, then method order), for a run or a merge.
MergeOutputs summarize(const Options& o, const std::vector<Row>& rows, double wall) {
  const std::size_t nbins = num_bins(o);
  const double width = static_cast<double>(o.block);
  struct PerMethod {
    std::vector<double> js, area, last, acc, depth, clusters, decisions, demo;
    std::vector<std::vector<double>> bins;
  };
  std::map<std::string, PerMethod> pm;
  for (const Row& r : rows) {
    PerMethod& p = pm[r.method];
    p.bins.push_back(r.bins);
    p.js.push_back(r.js);
    p.area.push_back(r.area);
    p.last.push_back(r.last);
    p.acc.push_back(r.acc);
    p.depth.push_back(r.depth);
    p.clusters.push_back(r.clusters);
    p.decisions.push_back(r.decisions);
    p.demo.push_back(r.demo);
  }
  using ex::cell;
  using ex::nanmean;
  const bool have_np = pm.count("no-prior") != 0;
  const double np_js = have_np ? stats::mean(pm["no-prior"].js) : std::nan("");
  const bool have_hat = pm.count("hat1") != 0;
  std::string json = "{\"domain\": \"mario\", \"episodes\": " + std::to_string(o.episodes) + ", \"block\": " +
                     std::to_string(o.block) + ", \"level_seed\": " + std::to_string(o.level_seed) +
                     ", \"trials\": [" + std::to_string(o.range.first) + ", " + std::to_string(o.range.second) +
                     "], \"seed\": " + std::to_string(o.seed) + ", \"wall_s\": " + json_number(wall) +
                     ",\n \"demonstration\": {\"episodes\": " + std::to_string(o.demo_episodes) +
                     ", \"mean_score\": " + json_number(nanmean(pm[o.methods.front()].demo)) + "},\n \"methods\": {";
  std::string table =
      "| method | jumpstart (points) | p vs no-prior | p vs HAT | total reward (points x episodes) | p vs no-prior | "
      "p vs HAT | last block | accuracy | model decisions |\n|---|---|---|---|---|---|---|---|---|---|\n";
  Plot plot{"Mario: CHAT methods (scripted player demonstration, " + std::to_string(o.range.second - o.range.first) +
                " trials, 95 % CI)",
            "episode", "score (block mean)", {}};
  std::string csv = "method,trial,block_start_episode,mean_score\n";
  bool first = true;
  for (const auto& m : o.methods) {
    PerMethod& p = pm[m];
    ex::Stat js = ex::stat_of(p.js), a = ex::stat_of(p.area), last = ex::stat_of(p.last);
    js.mean -= np_js;
    if (have_np && m != "no-prior") {
      js.p_no_prior = stats::welch(p.js, pm["no-prior"].js).p;
      a.p_no_prior = stats::welch(p.area, pm["no-prior"].area).p;
    }
    if (have_hat && m != "hat1") {
      js.p_hat = stats::welch(p.js, pm["hat1"].js).p;
      a.p_hat = stats::welch(p.area, pm["hat1"].area).p;
    }
    std::vector<double> js_rel;
    for (double v : p.js) js_rel.push_back(v - np_js);
    const ex::MeanCurve curve = ex::mean_curve(m, p.bins, nbins, width);
    plot.series.push_back(curve.series);
    for (std::size_t t = 0; t < p.bins.size(); ++t)
      for (std::size_t k = 0; k < nbins; ++k)
        csv += m + "," + std::to_string(o.range.first + static_cast<std::int64_t>(t)) + "," +
               std::to_string(k * static_cast<std::size_t>(o.block)) + "," + json_number(p.bins[t][k]) + "\n";
    json += std::string(first ? "" : ",") + "\n  \"" + m + "\": {\"jumpstart\": " + ex::stat_json(js, js_rel) +
            ",\n   \"initial_score\": " + ex::stat_json(ex::stat_of(p.js), p.js) +
            ",\n   \"total_reward\": " + ex::stat_json(a, p.area) + ",\n   \"last_block_score\": " +
            ex::stat_json(last, p.last) + ",\n   \"accuracy\": " + json_number(nanmean(p.acc)) +
            ", \"tree_depth\": " + json_number(nanmean(p.depth)) + ", \"clusters_per_action\": " +
            json_number(nanmean(p.clusters)) + ", \"model_decisions\": " + json_number(nanmean(p.decisions)) +
            ",\n   \"curve\": {\"block_start_episode\": " + json_array(curve.bin_start) + ", \"mean\": " +
            json_array(curve.mean) + ", \"ci95\": " + json_array(curve.ci95) + "}}";
    first = false;
    table += "| " + m + " | " + cell(js.mean, "%+.0f") + " +- " + cell(js.ci95, "%.0f") + " | " +
             cell(js.p_no_prior, "%.2g") + " | " + cell(js.p_hat, "%.2g") + " | " + cell(a.mean, "%.0f") + " +- " +
             cell(a.ci95, "%.0f") + " | " + cell(a.p_no_prior, "%.2g") + " | " + cell(a.p_hat, "%.2g") + " | " +
             cell(last.mean, "%.0f") + " | " + cell(nanmean(p.acc) * 100, "%.1f %%") + " | " +
             cell(nanmean(p.decisions), "%.0f") + " |\n";
  }
  json += "\n },\n \"trials_total\": " + std::to_string(o.trials) + ", \"settings\": " + settings_of(o) +
          ",\n \"raw\": " + raw_json(rows) + "}\n";
  char head[1024];
  std::snprintf(head, sizeof head, "Mario, CHAT (scripted player, %lld demonstration episodes, mean %.0f points), level seed %llu, "
              "%lld trials x %lld episodes, %.1f s wall\n\n",
              static_cast<long long>(o.demo_episodes), nanmean(pm[o.methods.front()].demo),
              static_cast<unsigned long long>(o.level_seed), static_cast<long long>(o.range.second - o.range.first),
              static_cast<long long>(o.episodes), wall);
  MergeOutputs out;
  out.md = std::string(head) + table;
  out.json = json;
  out.csv = csv;
  out.svg = render_svg(plot);
  return out;
}

void write_outputs(const MergeOutputs& paths, const MergeOutputs& out) {
  std::fputs(out.md.c_str(), stdout);
  if (!paths.md.empty()) write_file_atomic(paths.md, out.md);
  if (!paths.json.empty()) write_file_atomic(paths.json, out.json);
  if (!paths.csv.empty()) write_file_atomic(paths.csv, out.csv);
  if (!paths.svg.empty()) write_file_atomic(paths.svg, out.svg);
}

}  // namespace

int mario_experiment(const Args& args) {
  if (args.flag("help")) {
    std::printf(
        "usage: chat-bench experiment --domain mario [--methods LIST=no-prior,hat1,gphat,nnhat,dthat]\n"
        "         [--trials K=10] [--episodes N=3000] [--block B=100] [--seed S=1] [--level-seed L=0]\n"
        "         [--threads T=2] [--trial-range A:B] [--demo-episodes 20] [--jumpstart-episodes 20]\n"
        "         [--phi-decay 0.9999] [--threshold-gp 0.8] [--threshold-nn 0.6] [--threshold-dt 0.85]\n"
        "         [--json F] [--csv F] [--svg F] [--md F]\n"
        "Jumpstart: mean score of the first --jumpstart-episodes episodes minus no-prior's; total reward: area\n"
        "under score vs episodes (block means x block width).\n");
    return 0;
  }
  const Options o = parse_options(args);

  auto level = std::make_unique<mario::Level>();
  mario::generate_level(*level, {o.level_seed, 0, mario::MAX_LENGTH_TILES, true});
  std::vector<Job> jobs;
  for (std::int64_t t = o.range.first; t < o.range.second; ++t)
    for (const auto& m : o.methods) jobs.push_back(Job{t, m, {}});
  const auto t0 = std::chrono::steady_clock::now();
  ex::run_parallel(jobs, o.threads, "mario experiment (trial, method) runs", [&](Job& j) { run_job(o, *level, j); });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<Row> rows;
  for (const Job& j : jobs) rows.push_back(row_of(o, j));
  write_outputs({o.json_path, o.csv_path, o.svg_path, o.md_path}, summarize(o, rows, wall));
  return 0;
}

int mario_merge(const std::vector<MergeSlice>& slices, const MergeOutputs& paths) {
  const Options o = merged_options<Options>(slices, parse_options);
  double wall = 0;
  const std::vector<Row> rows = merged_rows<Row>(
      slices, o, num_bins(o),
      [](const json::Reader& r, const json::Value& v, Row& row) {
        row.js = r.number(v, "jumpstart");
        row.area = r.number(v, "area");
        row.last = r.number(v, "last");
        row.acc = r.number(v, "accuracy");
        row.depth = r.number(v, "depth");
        row.clusters = r.number(v, "clusters");
        row.decisions = r.number(v, "model_decisions");
        row.demo = r.number(v, "demo_score");
      },
      wall);
  write_outputs(paths, summarize(o, rows, wall));
  return 0;
}

}  // namespace chatrl::bench
