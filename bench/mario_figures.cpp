// SPDX-License-Identifier: MIT
// mario_figures.cpp: `chat-bench figure --domain mario --fig 2|3|4`, the Mario figures of CHAT section 5
// beside Figure 1 (`chat-bench experiment --domain mario`). Same level, demonstrator, learner and PPR as there.
//   2  validation (section 5.1): every --every learning episodes, a frozen copy of the learner plays
//      --eval-episodes greedy episodes "with prior" (the confidence model's action wherever its confidence
//      >= T, greedy on Q elsewhere; phi = 1) and "without prior" (greedy on Q only). Default method nnhat (the
//      paper's "confidence neural network"). The level and both policies are deterministic, so every
//      evaluation episode of a checkpoint scores the same: --eval-episodes 1 loses nothing (the paper: 1000).
//      The online learning score over the preceding --every episodes is reported too.
//   3  PhiD sweep (section 5.2): GPHAT learning curves for Phi0 = PhiD in --phi-values (one fit per trial,
//      shared by every value); jumpstart, total reward, last block and Welch p vs PhiD = 0.9999.
//   4  consistency (section 5.3): per trial, a no-prior learner trains --train-episodes episodes; its fixed
//      (greedy) policy plays --demo-episodes episodes as the demonstration; GPHAT is fitted on it; for each
//      threshold T in --thresholds, over the demonstration's states: the fraction where GPHAT acts
//      (confidence >= T) and, of those, the fraction where its action equals the fixed-policy agent's.
#include "commands.hpp"
#include "experiment.hpp"
#include "mario_common.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>

namespace chatrl::bench {
namespace {

using namespace mario_common;
namespace ex = experiment;

struct Options {
  int fig = 2;
  std::string method = "nnhat", json_path, csv_path, svg_path, md_path;
  std::int64_t trials = 10, threads = 2, demo_episodes = 20, jumpstart_episodes = 20, episodes = 3000, block = 100;
  std::int64_t every = 500, eval_episodes = 1, train_episodes = 3000;
  std::uint64_t seed = 1, level_seed = 0;
  double t_gp = 0.8, t_nn = 0.6, t_dt = 0.85, phi_decay = 0.9999;
  std::vector<double> phi_values, thresholds;
};

std::vector<double> parse_list(const std::string& key, const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string w;
  while (std::getline(ss, w, ',')) {
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (w.empty() || *end != '\0' || !(v >= 0 && v <= 1)) throw UsageError("--" + key + ": '" + w + "' is not in [0, 1]");
    out.push_back(v);
  }
  if (out.empty()) throw UsageError("--" + key + " is empty");
  return out;
}

std::uint64_t trial_seed(const Options& o, std::int64_t t) { return o.seed * 1000003ULL + static_cast<std::uint64_t>(t); }

double threshold_of(const Options& o, const std::string& m) {
  return m == "gphat" ? o.t_gp : m == "nnhat" ? o.t_nn : m == "dthat" ? o.t_dt : 0.0;
}

std::string stat_cell(const ex::Stat& s, const char* fmt) { return ex::cell(s.mean, fmt) + " +- " + ex::cell(s.ci95, fmt); }

struct Outputs {
  std::string md, json, csv;
  Plot plot;
};

void write(const Options& o, const Outputs& out) {
  OutputFiles files;  // every file published, or none; then the table
  if (!o.md_path.empty()) files.add(o.md_path, out.md);
  if (!o.json_path.empty()) files.add(o.json_path, out.json);
  if (!o.csv_path.empty()) files.add(o.csv_path, out.csv);
  if (!o.svg_path.empty()) files.add(o.svg_path, render_svg(out.plot));
  files.commit();
  std::fputs(out.md.c_str(), stdout);
}

std::string header_json(const Options& o, double wall) {
  return "{\"domain\": \"mario\", \"figure\": " + std::to_string(o.fig) + ", \"trials\": " + std::to_string(o.trials) +
         ", \"seed\": " + std::to_string(o.seed) + ", \"level_seed\": " + std::to_string(o.level_seed) +
         ", \"demo_episodes\": " + std::to_string(o.demo_episodes) + ", \"wall_s\": " + json_number(wall);
}

// ---- Figure 2 ------------------------------------------------------------------------------------------------

struct ValidationJob {
  std::int64_t trial = 0;
  std::vector<double> with_prior, without_prior, online, prior_share;  // one per checkpoint
};

void run_validation(const Options& o, const mario::Level& level, ValidationJob& job) {
  const std::uint64_t seed = trial_seed(o, job.trial);
  double demo_score = 0;
  const Demonstration demo = record(level, seed, o.demo_episodes, demo_score);
  const Fitted fit = fit_method(o.method, fit_data(demo), o.t_gp, o.t_nn, o.t_dt);
  auto env = std::make_unique<Env>();
  Pcg32 rng(seed, 0x61676e74ULL);
  MethodAgent agent(rng, make_ppr(o.phi_decay, fit.threshold), o.method, fit.model.get());
  double online = std::nan(""), online_sum = 0;
  std::int64_t online_n = 0;
  for (std::int64_t e = 0;; ++e) {
    if (e % o.every == 0 || e == o.episodes) {
      double w = 0, wo = 0;
      std::int64_t prior_ticks = 0, ticks = 0;
      for (std::int64_t k = 0; k < o.eval_episodes; ++k) {
        const auto rw = eval_episode(agent, *env, level, fit.model.get(), fit.threshold, prior_ticks);
        ticks += rw.ticks;
        w += rw.score;
        std::int64_t unused = 0;
        wo += eval_episode(agent, *env, level, nullptr, 0, unused).score;
      }
      const double n = static_cast<double>(o.eval_episodes);
      job.with_prior.push_back(w / n);
      job.without_prior.push_back(wo / n);
      job.prior_share.push_back(ticks ? static_cast<double>(prior_ticks) / static_cast<double>(ticks) : 0.0);
      if (online_n > 0) online = online_sum / static_cast<double>(online_n);
      job.online.push_back(online);
      online_sum = 0;
      online_n = 0;
    }
    if (e == o.episodes) break;
    online_sum += agent.episode(*env, level, rng).score;
    ++online_n;
  }
}

Outputs validation(const Options& o, const std::vector<ValidationJob>& jobs, double wall) {
  std::vector<std::int64_t> at;
  for (std::int64_t e = 0;; e += o.every) {
    at.push_back(std::min(e, o.episodes));
    if (e >= o.episodes) break;
  }
  if (at.size() >= 2 && at[at.size() - 1] == at[at.size() - 2]) at.pop_back();
  Outputs out;
  out.csv = "trial,episode,with_prior,without_prior,online_previous_interval,prior_share\n";
  Series sw{"with prior (confident prior, else greedy Q)", {}, {}, {}, {}}, so{"without prior (greedy Q)", {}, {}, {}, {}},
      sl{"online learning (previous interval)", {}, {}, {}, {}};
  std::string rows_json;
  std::string table = "| episode | with prior | without prior | p (Welch) | prior decides (share of ticks) | online (previous "
                      "interval) |\n|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < at.size(); ++k) {
    std::vector<double> w, wo, on, sh;
    for (const auto& j : jobs) {
      w.push_back(j.with_prior[k]);
      wo.push_back(j.without_prior[k]);
      if (std::isfinite(j.online[k])) on.push_back(j.online[k]);
      sh.push_back(j.prior_share[k]);
      out.csv += std::to_string(j.trial) + "," + std::to_string(at[k]) + "," + json_number(j.with_prior[k]) + "," +
                 json_number(j.without_prior[k]) + "," + json_number(j.online[k]) + "," + json_number(j.prior_share[k]) +
                 "\n";
    }
    ex::Stat a = ex::stat_of(w), b = ex::stat_of(wo), s = ex::stat_of(sh);
    ex::Stat c = on.empty() ? ex::Stat{std::nan(""), std::nan(""), std::nan("")} : ex::stat_of(on);
    a.p_no_prior = stats::welch(w, wo).p;
    const double x = static_cast<double>(at[k]);
    for (auto [series, st] : {std::pair<Series*, ex::Stat*>{&sw, &a}, {&so, &b}, {&sl, &c}}) {
      if (!std::isfinite(st->mean)) continue;
      series->x.push_back(x);
      series->y.push_back(st->mean);
      series->lo.push_back(st->mean - st->ci95);
      series->hi.push_back(st->mean + st->ci95);
    }
    rows_json += std::string(k ? ",\n  " : "\n  ") + "{\"episode\": " + std::to_string(at[k]) +
                 ", \"with_prior\": " + ex::stat_json(a, w) + ",\n   \"without_prior\": " + ex::stat_json(b, wo) +
                 ",\n   \"prior_share\": " + ex::stat_json(s, sh) + ",\n   \"online_previous_interval\": " +
                 ex::stat_json(c, on) + "}";
    table += "| " + std::to_string(at[k]) + " | " + stat_cell(a, "%.0f") + " | " + stat_cell(b, "%.0f") + " | " +
             ex::cell(a.p_no_prior, "%.2g") + " | " + ex::cell(s.mean * 100, "%.1f %%") + " | " +
             stat_cell(c, "%.0f") + " |\n";
  }
  out.json = header_json(o, wall) + ", \"method\": \"" + o.method + "\", \"threshold\": " +
             json_number(threshold_of(o, o.method)) + ", \"phi_decay\": " + json_number(o.phi_decay) +
             ", \"episodes\": " + std::to_string(o.episodes) + ", \"every\": " + std::to_string(o.every) +
             ", \"eval_episodes\": " + std::to_string(o.eval_episodes) +
             ",\n \"note\": \"p_vs_no_prior of with_prior is Welch's test of with vs without prior at that checkpoint\""
             ",\n \"checkpoints\": [" + rows_json + "]}\n";
  char head[512];
  std::snprintf(head, sizeof head,
                "Mario, Figure 2 (validation): %s (T = %.2g, PhiD = %.6g), greedy evaluation every %lld of %lld "
                "episodes, %lld eval episode(s), %lld trials, %.1f s wall\n\n",
                o.method.c_str(), threshold_of(o, o.method), o.phi_decay, static_cast<long long>(o.every),
                static_cast<long long>(o.episodes), static_cast<long long>(o.eval_episodes),
                static_cast<long long>(o.trials), wall);
  out.md = std::string(head) + table;
  out.plot = Plot{"Mario: greedy validation with and without the prior (" + o.method + ", " + std::to_string(o.trials) +
                      " trials, 95 % CI)",
                  "learning episodes", "score", {sw, so, sl}};
  return out;
}

// ---- Figure 3 ------------------------------------------------------------------------------------------------

struct SweepJob {
  std::int64_t trial = 0;
  std::vector<ex::Curve> curves;  // one per phi value
};

void run_sweep(const Options& o, const mario::Level& level, SweepJob& job) {
  const std::uint64_t seed = trial_seed(o, job.trial);
  double demo_score = 0;
  const Demonstration demo = record(level, seed, o.demo_episodes, demo_score);
  const Fitted fit = fit_method(o.method, fit_data(demo), o.t_gp, o.t_nn, o.t_dt);
  for (double phi : o.phi_values) {
    auto env = std::make_unique<Env>();
    Pcg32 rng(seed, 0x61676e74ULL);
    MethodAgent agent(rng, make_ppr(phi, fit.threshold), o.method, fit.model.get());
    ex::Curve c;
    for (std::int64_t e = 0; e < o.episodes; ++e) {
      c.t.push_back(static_cast<double>(e));
      c.y.push_back(agent.episode(*env, level, rng).score);
    }
    job.curves.push_back(std::move(c));
  }
}

Outputs sweep(const Options& o, const std::vector<SweepJob>& jobs, double wall) {
  const auto nbins = static_cast<std::size_t>((o.episodes + o.block - 1) / o.block);
  const double width = static_cast<double>(o.block);
  const std::size_t nv = o.phi_values.size();
  std::vector<std::vector<double>> js(nv), area(nv), last(nv);
  std::vector<std::vector<std::vector<double>>> bins(nv);
  Outputs out;
  out.csv = "phi_decay,trial,block_start_episode,mean_score\n";
  for (const auto& j : jobs)
    for (std::size_t v = 0; v < nv; ++v) {
      const auto b = ex::binned(j.curves[v], width, nbins);
      bins[v].push_back(b);
      js[v].push_back(ex::first_mean(j.curves[v], static_cast<std::size_t>(o.jumpstart_episodes)));
      area[v].push_back(ex::area(b, width, static_cast<double>(o.episodes)));
      last[v].push_back(b.back());
      for (std::size_t k = 0; k < nbins; ++k)
        out.csv += json_number(o.phi_values[v]) + "," + std::to_string(j.trial) + "," +
                   std::to_string(k * static_cast<std::size_t>(o.block)) + "," + json_number(b[k]) + "\n";
    }
  std::size_t ref = nv;
  for (std::size_t v = 0; v < nv; ++v)
    if (std::fabs(o.phi_values[v] - 0.9999) < 1e-12) ref = v;
  out.plot = Plot{"Mario: Phi0 = PhiD sweep (" + o.method + ", " + std::to_string(o.trials) + " trials, 95 % CI)",
                  "episode", "score (block mean)", {}};
  std::string vals;
  std::string table = "| PhiD | phi half-life (ticks) | initial score (first " + std::to_string(o.jumpstart_episodes) +
                      " ep.) | total reward (points x episodes) | p vs 0.9999 | last block |\n|---|---|---|---|---|---|\n";
  for (std::size_t v = 0; v < nv; ++v) {
    char name[32];
    std::snprintf(name, sizeof name, "PhiD = %.6g", o.phi_values[v]);
    ex::Stat sj = ex::stat_of(js[v]), sa = ex::stat_of(area[v]), sl = ex::stat_of(last[v]);
    if (ref < nv && v != ref) {
      sj.p_no_prior = stats::welch(js[v], js[ref]).p;
      sa.p_no_prior = stats::welch(area[v], area[ref]).p;
      sl.p_no_prior = stats::welch(last[v], last[ref]).p;
    }
    const ex::MeanCurve curve = ex::mean_curve(name, bins[v], nbins, width);
    out.plot.series.push_back(curve.series);
    const double half = o.phi_values[v] > 0 && o.phi_values[v] < 1 ? std::log(0.5) / std::log(o.phi_values[v]) : std::nan("");
    vals += std::string(v ? ",\n  " : "\n  ") + "{\"phi_decay\": " + json_number(o.phi_values[v]) +
            ", \"half_life_ticks\": " + json_number(half) + ",\n   \"initial_score\": " + ex::stat_json(sj, js[v]) +
            ",\n   \"total_reward\": " + ex::stat_json(sa, area[v]) + ",\n   \"last_block_score\": " +
            ex::stat_json(sl, last[v]) + ",\n   \"curve\": {\"block_start_episode\": " + json_array(curve.bin_start) +
            ", \"mean\": " + json_array(curve.mean) + ", \"ci95\": " + json_array(curve.ci95) + "}}";
    table += "| " + ex::cell(o.phi_values[v], "%.6g") + " | " + ex::cell(half, "%.0f") + " | " + stat_cell(sj, "%.0f") +
             " | " + stat_cell(sa, "%.0f") + " | " + ex::cell(sa.p_no_prior, "%.2g") + " | " + stat_cell(sl, "%.0f") +
             " |\n";
  }
  out.json = header_json(o, wall) + ", \"method\": \"" + o.method + "\", \"threshold\": " +
             json_number(threshold_of(o, o.method)) + ", \"episodes\": " + std::to_string(o.episodes) +
             ", \"block\": " + std::to_string(o.block) + ", \"jumpstart_episodes\": " +
             std::to_string(o.jumpstart_episodes) +
             ",\n \"note\": \"p_vs_no_prior holds Welch's test against PhiD = 0.9999 (null if absent)\""
             ",\n \"values\": [" + vals + "]}\n";
  char head[512];
  std::snprintf(head, sizeof head,
                "Mario, Figure 3 (Phi0 = PhiD sweep): %s (T = %.2g), %lld trials x %lld episodes, %.1f s wall\n\n",
                o.method.c_str(), threshold_of(o, o.method), static_cast<long long>(o.trials),
                static_cast<long long>(o.episodes), wall);
  out.md = std::string(head) + table;
  return out;
}

// ---- Figure 4 ------------------------------------------------------------------------------------------------

struct ConsistencyJob {
  std::int64_t trial = 0;
  double agent_score = 0, states = 0;
  std::vector<double> acts, consistent;  // per threshold: states where GPHAT acts, and of those, matching
};

void run_consistency(const Options& o, const mario::Level& level, ConsistencyJob& job) {
  const std::uint64_t seed = trial_seed(o, job.trial);
  auto env = std::make_unique<Env>();
  Pcg32 rng(seed, 0x61676e74ULL);
  using Plain = MethodAgent::Plain;
  auto agent = std::make_unique<Plain>(mario::default_params<Q16_16>(), mario::default_selector<Q16_16>(), rng);
  for (std::int64_t e = 0; e < o.train_episodes; ++e) mario::run_episode(*env, level, *agent);
  const Demonstration demo = record_with(
      level, o.demo_episodes, [] {}, [&](const Env& en) { return agent->greedy_action(en.state()); },
      job.agent_score);
  const chat_train::FitData f = fit_data(demo);
  const Fitted fit = fit_method(o.method, f, o.t_gp, o.t_nn, o.t_dt);
  const std::size_t rows = demo.rows();
  std::vector<std::size_t> act(rows);
  std::vector<std::int32_t> conf(rows);
  for (std::size_t r = 0; r < rows; ++r) fit.model->predict_raw(f.raw.data() + r * mario::NUM_FEATURES, act[r], conf[r]);
  job.states = static_cast<double>(rows);
  for (double t : o.thresholds) {
    const std::int32_t t_raw = P::from_double(t).raw();
    double n = 0, same = 0;
    for (std::size_t r = 0; r < rows; ++r)
      if (conf[r] >= t_raw) {
        n += 1;
        if (static_cast<int>(act[r]) == demo.action[r]) same += 1;
      }
    job.acts.push_back(n);
    job.consistent.push_back(same);
  }
}

Outputs consistency(const Options& o, const std::vector<ConsistencyJob>& jobs, double wall) {
  Outputs out;
  out.csv = "threshold,trial,states,gphat_actions,consistent_actions\n";
  Series share{"share of states where " + o.method + " acts (confidence >= T)", {}, {}, {}, {}},
      rate{"consistency with the fixed-policy agent (of those)", {}, {}, {}, {}};
  std::vector<double> scores, states;
  for (const auto& j : jobs) scores.push_back(j.agent_score), states.push_back(j.states);
  std::string vals;
  std::string table = "| T | actions by " + o.method + " (per demonstration) | share of states | consistency |\n|---|---|---|---|\n";
  for (std::size_t k = 0; k < o.thresholds.size(); ++k) {
    std::vector<double> n, sh, c;
    for (const auto& j : jobs) {
      n.push_back(j.acts[k]);
      sh.push_back(j.acts[k] / j.states);
      if (j.acts[k] > 0) c.push_back(j.consistent[k] / j.acts[k]);
      out.csv += json_number(o.thresholds[k]) + "," + std::to_string(j.trial) + "," + json_number(j.states) + "," +
                 json_number(j.acts[k]) + "," + json_number(j.consistent[k]) + "\n";
    }
    const ex::Stat sn = ex::stat_of(n), ss = ex::stat_of(sh);
    const ex::Stat sc = c.empty() ? ex::Stat{std::nan(""), std::nan(""), std::nan("")} : ex::stat_of(c);
    for (auto [series, st] : {std::pair<Series*, const ex::Stat*>{&share, &ss}, {&rate, &sc}}) {
      if (!std::isfinite(st->mean)) continue;
      series->x.push_back(o.thresholds[k]);
      series->y.push_back(st->mean);
      series->lo.push_back(st->mean - st->ci95);
      series->hi.push_back(st->mean + st->ci95);
    }
    vals += std::string(k ? ",\n  " : "\n  ") + "{\"threshold\": " + json_number(o.thresholds[k]) +
            ", \"actions\": " + ex::stat_json(sn, n) + ",\n   \"share_of_states\": " + ex::stat_json(ss, sh) +
            ",\n   \"consistency\": " + ex::stat_json(sc, c) + "}";
    table += "| " + ex::cell(o.thresholds[k], "%.2g") + " | " + stat_cell(sn, "%.0f") + " | " +
             ex::cell(ss.mean * 100, "%.1f %%") + " | " + ex::cell(sc.mean * 100, "%.1f %%") + " +- " +
             ex::cell(sc.ci95 * 100, "%.1f") + " |\n";
  }
  const ex::Stat sa = ex::stat_of(scores), st = ex::stat_of(states);
  out.json = header_json(o, wall) + ", \"method\": \"" + o.method + "\", \"train_episodes\": " +
             std::to_string(o.train_episodes) + ",\n \"fixed_policy_score\": " + ex::stat_json(sa, scores) +
             ",\n \"demonstration_states\": " + ex::stat_json(st, states) +
             ",\n \"note\": \"consistency per trial = matching / actions where actions > 0; the fixed policy is "
             "greedy on a deterministic level, so its demonstration episodes repeat one episode\""
             ",\n \"thresholds\": [" + vals + "]}\n";
  char head[512];
  std::snprintf(head, sizeof head,
                "Mario, Figure 4 (consistency): %s fitted on %lld episodes of a fixed-policy agent (Q-learning, %lld "
                "episodes; greedy score %.0f), %.0f states per demonstration, %lld trials, %.1f s wall\n\n",
                o.method.c_str(), static_cast<long long>(o.demo_episodes), static_cast<long long>(o.train_episodes),
                sa.mean, st.mean, static_cast<long long>(o.trials), wall);
  out.md = std::string(head) + table;
  out.plot = Plot{"Mario: " + o.method + " vs a fixed-policy agent by confidence threshold (" +
                      std::to_string(o.trials) + " trials, 95 % CI)",
                  "confidence threshold T", "fraction", {share, rate}};
  return out;
}

}  // namespace

int mario_figure(const Args& args) {
  if (args.flag("help")) {
    std::printf(
        "usage: chat-bench figure --domain mario --fig 2|3|4 [--trials K=10] [--seed S=1] [--level-seed L=0]\n"
        "         [--threads T=2] [--demo-episodes 20] [--method M] [--threshold-gp 0.8] [--threshold-nn 0.6]\n"
        "         [--threshold-dt 0.85] [--json F] [--csv F] [--svg F] [--md F]\n"
        "  --fig 2 validation  [--method nnhat] [--episodes 3000] [--every 500] [--eval-episodes 1] [--phi-decay 0.9999]\n"
        "  --fig 3 PhiD sweep  [--method gphat] [--episodes 3000] [--block 100] [--jumpstart-episodes 20]\n"
        "                      [--phi-values 0.9991,0.9993,0.9995,0.9997,0.9999]\n"
        "  --fig 4 consistency [--method gphat] [--train-episodes 3000] [--thresholds 0.1,0.2,...,0.9,0.95,0.99]\n"
        "Figure 2: greedy episodes of the frozen learner, with the prior (its action where confidence >= T, else\n"
        "greedy Q) and without it (greedy Q), every --every learning episodes. Figure 3: learning curves per\n"
        "Phi0 = PhiD. Figure 4: share of a fixed-policy agent's states where the model acts, and its agreement.\n");
    return 0;
  }
  Options o;
  o.fig = static_cast<int>(args.integer("fig", 2, 2, 4));
  o.method = args.choice("method", o.fig == 2 ? "nnhat" : "gphat", {"hat1", "dthat", "gphat", "nnhat"});
  o.trials = args.integer("trials", 10, 1, 100000);
  o.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, INT64_MAX));
  o.level_seed = static_cast<std::uint64_t>(args.integer("level-seed", 0, 0, INT64_MAX));
  o.threads = args.integer("threads", 2, 1, 256);
  o.demo_episodes = args.integer("demo-episodes", 20, 1, 100000);
  o.t_gp = args.real("threshold-gp", 0.8, 0, 1);
  o.t_nn = args.real("threshold-nn", 0.6, 0, 1);
  o.t_dt = args.real("threshold-dt", 0.85, 0, 1);
  if (o.fig != 4) o.episodes = args.integer("episodes", 3000, 1, 10000000);
  if (o.fig == 2) {
    o.every = args.integer("every", 500, 1, 10000000);
    o.eval_episodes = args.integer("eval-episodes", 1, 1, 100000);
    o.phi_decay = args.real("phi-decay", 0.9999, 0, 1);
  }
  if (o.fig == 3) {
    o.block = args.integer("block", 100, 1, 10000000);
    o.jumpstart_episodes = args.integer("jumpstart-episodes", 20, 1, 10000000);
    o.phi_values = parse_list("phi-values", args.str("phi-values", "0.9991,0.9993,0.9995,0.9997,0.9999"));
  }
  if (o.fig == 4) {
    o.train_episodes = args.integer("train-episodes", 3000, 0, 10000000);
    o.thresholds = parse_list("thresholds", args.str("thresholds", "0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,0.95,0.99"));
  }
  o.json_path = args.output("json");
  o.csv_path = args.output("csv");
  o.svg_path = args.output("svg");
  o.md_path = args.output("md");
  args.reject_unused();

  auto level = std::make_unique<mario::Level>();
  mario::generate_level(*level, {o.level_seed, 0, mario::MAX_LENGTH_TILES, true});
  const auto t0 = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  if (o.fig == 2) {
    std::vector<ValidationJob> jobs(static_cast<std::size_t>(o.trials));
    for (std::size_t t = 0; t < jobs.size(); ++t) jobs[t].trial = static_cast<std::int64_t>(t);
    ex::run_parallel(jobs, o.threads, "mario figure 2 trials", [&](ValidationJob& j) { run_validation(o, *level, j); });
    write(o, validation(o, jobs, wall()));
  } else if (o.fig == 3) {
    std::vector<SweepJob> jobs(static_cast<std::size_t>(o.trials));
    for (std::size_t t = 0; t < jobs.size(); ++t) jobs[t].trial = static_cast<std::int64_t>(t);
    ex::run_parallel(jobs, o.threads, "mario figure 3 trials", [&](SweepJob& j) { run_sweep(o, *level, j); });
    write(o, sweep(o, jobs, wall()));
  } else {
    std::vector<ConsistencyJob> jobs(static_cast<std::size_t>(o.trials));
    for (std::size_t t = 0; t < jobs.size(); ++t) jobs[t].trial = static_cast<std::int64_t>(t);
    ex::run_parallel(jobs, o.threads, "mario figure 4 trials", [&](ConsistencyJob& j) { run_consistency(o, *level, j); });
    write(o, consistency(o, jobs, wall()));
  }
  return 0;
}

}  // namespace chatrl::bench
