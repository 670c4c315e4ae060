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

constexpr std::size_t MEMORY = std::size_t{1} << 16;
using Agent = mario::Agent<Q16_16, MEMORY>;
using P = Probability;
using Ref = ModelRef<P, mario::NUM_FEATURES, mario::NUM_ACTIONS>;

Demonstration record(const mario::Level& level, std::uint64_t seed, std::int64_t episodes, double& mean_score) {
  Demonstration d;
  d.domain = "mario";
  d.num_actions = mario::NUM_ACTIONS;
  for (std::size_t i = 0; i < mario::NUM_FEATURES; ++i) d.feature_names.push_back("f" + std::to_string(i));
  auto env = std::make_unique<mario::Env<mario::Px>>();
  mario::ScriptedPlayer player(seed);
  double total = 0;
  for (std::int64_t e = 0; e < episodes; ++e) {
    env->reset(level);
    player.reset();
    for (std::int32_t t = 0; t < mario::TIME_LIMIT_TICKS + 1 && !env->done(); ++t) {
      const auto& f = env->features();
      const std::size_t a = player.act(f);
      for (auto v : f) d.x.push_back(static_cast<double>(v));
      d.action.push_back(static_cast<int>(a));
      d.episode.push_back(e);
      env->step(a);
    }
    total += env->score();
  }
  mean_score = total / static_cast<double>(episodes);
  return d;
}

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
  const chat_train::FitData f = fit_data(demo);
  std::unique_ptr<HostModel> model;
  double threshold = 0;
  if (job.method == "hat1" || job.method == "dthat") {
    auto t = std::make_unique<TreeModel>(f, -1, mario::NUM_FEATURES);
    job.depth = static_cast<double>(t->depth());
    job.accuracy = t->accuracy();
    threshold = job.method == "dthat" ? o.t_dt : 0.0;
    model = std::move(t);
  } else if (job.method == "gphat" || job.method == "ensemble") {
    chat_train::GaussianFitOptions go;
    go.full_covariance = false;  // Weka EM's own diagonal Gaussians: rare actions have fewer rows than 27 + 1
    auto g = std::make_unique<GaussianHostModel>(f, go);
    double k = 0, n = 0;
    for (auto c : g->fit().clusters_per_action)
      if (c > 0) k += static_cast<double>(c), n += 1;
    job.clusters = n > 0 ? k / n : 0;
    job.accuracy = g->fit().training_accuracy;
    threshold = job.method == "gphat" ? o.t_gp : 0.0;
    model = std::move(g);
  } else if (job.method == "nnhat") {
    model = std::make_unique<MlpHostModel>(f, chat_train::MlpFitOptions{});
    threshold = o.t_nn;
  }
  auto agent = std::make_unique<Agent>();
  auto env = std::make_unique<mario::Env<mario::Px>>();
  Pcg32 rng(seed, 0x61676e74ULL);
  auto pp = PprParams<P, P>{P::from_double(o.phi_decay), P::from_double(o.phi_decay), P::from_double(threshold),
                            mario::ACTION_NONE, P::from_ratio(1, 10)};
  Ppr<P, P> ppr(pp);
  const std::array<P, 5> ts = {P::from_ratio(5, 10), P::from_ratio(6, 10), P::from_ratio(7, 10), P::from_ratio(8, 10),
                               P::from_ratio(9, 10)};
  for (std::int64_t e = 0; e < o.episodes; ++e) {
    mario::EpisodeResult r;
    if (!model) {
      r = agent->run_episode(*env, level, rng);
    } else if (job.method == "ensemble") {
      const confidence::ThresholdEnsemble<Ref, 5> ens(Ref(model.get()), ts, mario::ACTION_NONE);
      r = agent->run_episode_ppr(*env, level, rng, ppr, ens);
    } else {
      r = agent->run_episode_ppr(*env, level, rng, ppr, Ref(model.get()));
    }
    job.curve.t.push_back(static_cast<double>(e));
    job.curve.y.push_back(r.score);
  }
  job.model_decisions = ppr.counts().model;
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

  auto level = std::make_unique<mario::Level>();
  mario::generate_level(*level, {o.level_seed, 0, mario::MAX_LENGTH_TILES, true});
  std::vector<Job> jobs;
  for (std::int64_t t = o.range.first; t < o.range.second; ++t)
    for (const auto& m : o.methods) jobs.push_back(Job{t, m, {}});
  const auto t0 = std::chrono::steady_clock::now();
  ex::run_parallel(jobs, o.threads, "mario experiment (trial, method) runs", [&](Job& j) { run_job(o, *level, j); });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const auto nbins = static_cast<std::size_t>((o.episodes + o.block - 1) / o.block);
  const double width = static_cast<double>(o.block);
  struct PerMethod {
    std::vector<double> js, area, last, acc, depth, clusters, decisions, demo;
    std::vector<std::vector<double>> bins;
  };
  std::map<std::string, PerMethod> pm;
  for (const Job& j : jobs) {
    PerMethod& p = pm[j.method];
    const auto b = ex::binned(j.curve, width, nbins);
    p.bins.push_back(b);
    p.js.push_back(ex::first_mean(j.curve, static_cast<std::size_t>(o.jumpstart_episodes)));
    p.area.push_back(ex::area(b, width, static_cast<double>(o.episodes)));
    p.last.push_back(b.back());
    p.acc.push_back(j.accuracy);
    p.depth.push_back(j.depth);
    p.clusters.push_back(j.clusters);
    p.decisions.push_back(static_cast<double>(j.model_decisions));
    p.demo.push_back(j.demo_score);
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
  json += "\n }}\n";
  char head[1024];
  std::snprintf(head, sizeof head, "Mario, CHAT (scripted player, %lld demonstration episodes, mean %.0f points), level seed %llu, "
              "%lld trials x %lld episodes, %.1f s wall\n\n",
              static_cast<long long>(o.demo_episodes), nanmean(pm[o.methods.front()].demo),
              static_cast<unsigned long long>(o.level_seed), static_cast<long long>(o.range.second - o.range.first),
              static_cast<long long>(o.episodes), wall);
  const std::string md = std::string(head) + table;
  std::fputs(md.c_str(), stdout);
  if (!o.md_path.empty()) write_file_atomic(o.md_path, md);
  if (!o.json_path.empty()) write_file_atomic(o.json_path, json);
  if (!o.csv_path.empty()) write_file_atomic(o.csv_path, csv);
  if (!o.svg_path.empty()) write_file_atomic(o.svg_path, render_svg(plot));
  return 0;
}

}  // namespace chatrl::bench
