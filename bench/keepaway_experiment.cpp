// SPDX-License-Identifier: MIT
// keepaway_experiment.cpp: `chat-bench experiment --domain keepaway`, CHAT section 6. Each trial records its
// own demonstration (20 episodes of a Table 1 demonstrator from the trial's seed, or --demo FILE), fits every
// method's model in process with chat-train's trainers, and learns for --hours simulated hours with SMDP
// SARSA keepers whose decisions go through PPR (Algorithm 1): no-prior (phi0 = 0), hat1 (one J48, always
// followed), hat2 (two one-vs-all J48s), dthat (J48 leaf accuracy >= 0.85), gphat (Gaussians on Pass1/Pass2,
// posterior >= 0.9), nnhat (2x50 softmax >= 0.6) and ensemble (gphat voting over thresholds 0.5..0.9). Every
// method of a trial plays the same simulator seed (common random numbers), so differences are the methods'.
// K1 decides every cycle it holds the ball, so phi (0.999 per decision) halves in about 5 episodes: the
// jumpstart window defaults to the first 10 episodes.
#include "asking.hpp"
#include "commands.hpp"
#include "experiment.hpp"
#include "merge.hpp"
#include "models.hpp"
#include "reuse.hpp"
#include "runner.hpp"

#include "chatrl/confidence/ensemble.hpp"
#include "chatrl/domains/keepaway/chat_agent.hpp"
#include "chatrl/domains/keepaway/demonstrators.hpp"
#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/host/real.hpp"
#include "chatrl/train/demo.hpp"
#include "chatrl/train/learned_policy.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace chatrl::bench {
namespace {

namespace ka = chatrl::domains::keepaway;
namespace ex = experiment;

struct Options {
  std::vector<std::string> methods;
  std::string source, demo_path, json_path, csv_path, svg_path, md_path;
  std::int64_t trials = 10, threads = 2, demo_episodes = 20, jumpstart_episodes = 10;
  std::pair<std::int64_t, std::int64_t> range{0, 10};
  double hours = 20, learned_hours = 40, bin_h = 1;
  double t_gp = 0.9, t_nn = 0.6, t_dt = 0.85, phi_decay = 0.999;
  confidence::GaussianConfidence gp_mode = confidence::GaussianConfidence::posterior_cluster;
  std::int64_t gp_background_clusters = 3;
  std::uint64_t seed = 1;
  bool fixed = true;
  ka::ParamSet params = ka::ParamSet::paper;
  ka::Era era = ka::Era::v19;
  std::shared_ptr<const Demonstration> demo;  ///< --demo's rows, read and checked once before any run
  ex::ReuseOptions reuse{};
  std::vector<std::string> teachers;  ///< --teachers: the drop-* methods' priors, one demonstration each
  std::string ask_log;                ///< --ask-log: the states the first -ask method asked about in the first trial
};

std::uint64_t trial_seed(const Options& o, std::int64_t t) { return o.seed * 1000003ULL + static_cast<std::uint64_t>(t); }

/// Wraps a Brain and keeps K1's decisions (the 13 variables and the action) as demonstration rows.
template <class S, class Inner>
struct Recorder {
  Inner& inner;
  Demonstration& out;
  long long episode = 0;
  std::size_t start(int k, const ka::Features<S>& f) { return keep(f, inner.start(k, f)); }
  std::size_t step(int k, std::int32_t r, const ka::Features<S>& f) { return keep(f, inner.step(k, r, f)); }
  void end(int k, std::int32_t r) { inner.end(k, r); }
  std::size_t keep(const ka::Features<S>& f, std::size_t a) {
    for (const auto& v : f) out.x.push_back(v.to_double());
    out.action.push_back(static_cast<int>(a));
    out.episode.push_back(episode);
    return a;
  }
};

struct DemoStats {
  double mean_duration_s = 0;
  std::size_t rows = 0;
};

Demonstration empty_demo() {
  Demonstration d;
  d.domain = "keepaway";
  d.num_actions = ka::NUM_ACTIONS;
  d.feature_names = {"dist_k1_c", "dist_k1_k2", "dist_k1_k3", "dist_k1_t1", "dist_k1_t2", "dist_k2_c", "dist_k3_c",
                     "dist_t1_c", "dist_t2_c", "min_dist_k2_t", "min_dist_k3_t", "min_ang_k2", "min_ang_k3"};
  return d;
}

/// The scripted demonstrator named `source` (simple-response, complex-strategy, novice).
ka::DemonstratorKind kind_of(const std::string& source) {
  return source == "simple-response"    ? ka::DemonstratorKind::simple_response
         : source == "complex-strategy" ? ka::DemonstratorKind::complex_strategy
                                        : ka::DemonstratorKind::novice;
}

/// The trial's demonstration: episodes of `source`, played on the fixed-point simulator.
Demonstration record(const Options& o, const std::string& source, std::uint64_t seed, DemoStats& st) {
  using S = Q16_16;
  Demonstration d = empty_demo();
  auto game = std::make_unique<ka::Game<S>>(o.era, seed ^ 0xdeadbeefULL);
  double total = 0;
  auto play = [&](auto& brain) {
    Recorder<S, std::remove_reference_t<decltype(brain)>> rec{brain, d, 0};
    for (std::int64_t e = 0; e < o.demo_episodes; ++e) {
      rec.episode = e;
      total += game->episode(rec).duration() / 10.0;
    }
  };
  if (source == "learned-policy") {
    chat_train::record::LearnedSpec spec;  // chat-train record's learned demonstrator: the best checkpoint
    spec.hours = o.learned_hours;
    play(*chat_train::record::train_keepers(spec, seed, o.era, nullptr));
  } else {
    ka::Demonstrator<S> demo(kind_of(source), seed);
    play(demo);
  }
  st.mean_duration_s = total / static_cast<double>(o.demo_episodes);
  st.rows = d.rows();
  return d;
}

/// Demonstration from a chatrl CSV (the same rows for every trial); a malformed file throws chat_train::Error.
Demonstration load_demo(const std::string& path) {
  const chat_train::Demo in = chat_train::read_demo(path);
  if (in.num_features() != ka::NUM_STATE_VARS || in.num_actions != ka::NUM_ACTIONS)
    throw chat_train::Error(path, 1, 1, "a Keepaway demonstration has 13 features and 3 actions, got " +
                                            std::to_string(in.num_features()) + " and " + std::to_string(in.num_actions));
  Demonstration d = empty_demo();
  d.x = in.x;
  d.action = in.action;
  d.episode = in.has_episode ? in.episode : std::vector<long long>(in.rows(), 0);
  return d;
}

struct ModelStats {
  double depth = std::nan(""), accuracy = std::nan(""), clusters = std::nan("");
};

/// The method's model and its PPR threshold; nullptr for no-prior.
std::unique_ptr<HostModel> make_base_model(const std::string& m, const chat_train::FitData& f, const Options& o,
                                           double& threshold, ModelStats& ms) {
  threshold = 0;
  if (m == "no-prior") return nullptr;
  if (m == "hat1" || m == "dthat") {
    auto t = std::make_unique<TreeModel>(f, -1, ka::NUM_STATE_VARS);
    ms.depth = static_cast<double>(t->depth());
    ms.accuracy = t->accuracy();
    threshold = m == "dthat" ? o.t_dt : 0.0;
    return t;
  }
  if (m == "hat2") {
    auto p = std::make_unique<OneVsAllPair>(f, std::vector<int>{1, 2}, ka::NUM_STATE_VARS, ka::HOLD);
    ms.depth = p->mean_depth();
    ms.accuracy = p->mean_accuracy();
    return p;
  }
  if (m == "gphat" || m == "ensemble") {
    chat_train::GaussianFitOptions g;
    g.actions = {1, 2};  // section 4.3: classifiers for Pass1 and Pass2 only; Hold is a0
    g.mode = o.gp_mode;
    // Hold's rows only form the posterior's background: by default a fixed 3 clusters instead of Weka's CV
    // search over ~1,000-4,000 rows (up to 50 s per fit; --gp-background-clusters -1 runs it); Pass1 and Pass2
    // keep the CV choice (the paper's 2-3 clusters).
    g.background_clusters = static_cast<int>(o.gp_background_clusters);
    // A full 13 x 13 covariance needs 14 rows per action; a demonstration that rarely passes (the learned
    // policy's 20 episodes can hold 11 Pass1 rows) falls back to EM's own diagonal Gaussians, as chat-train
    // suggests, and a pass seen once gets no classifier.
    g.diagonal_if_sparse = true;
    g.skip_sparse_actions = true;
    auto p = std::make_unique<GaussianHostModel>(f, g);
    std::size_t selectable = 0;
    for (std::size_t k = 1; k < p->fit().clusters_per_action.size(); ++k) selectable += p->fit().clusters_per_action[k];
    ms.clusters = static_cast<double>(selectable) / 2.0;
    ms.accuracy = p->fit().training_accuracy;
    threshold = m == "gphat" ? o.t_gp : 0.0;
    return p;
  }
  threshold = o.t_nn;
  return std::make_unique<MlpHostModel>(f, chat_train::MlpFitOptions{});
}

/// make_base_model for a method name that may carry its own threshold (gphat@0.7).
std::unique_ptr<HostModel> make_model(const std::string& method, const chat_train::FitData& f, const Options& o,
                                      double& threshold, ModelStats& ms) {
  const ex::MethodSpec spec = ex::split_method(method);
  auto model = make_base_model(spec.base, f, o, threshold, ms);
  if (spec.threshold >= 0) threshold = spec.threshold;  // gphat@T and the like
  return model;
}

/// Nothing between episodes (play's default).
struct NoHook {
  void operator()() const {}
};

template <class S, class Keepers, class Between = NoHook>
ex::Curve play(const Options& o, Keepers& keepers, std::uint64_t seed, chatrl::PprCounts& counts,
               Between between = {});

template <class S, class W, class Model>
ex::Curve learn(const Options& o, const Model& model, double threshold, double phi0, std::uint64_t seed,
                chatrl::PprCounts& counts) {
  using K = ka::ChatKeepers<W, Model>;
  using P = typename K::P;
  auto pp = K::ppr_params(P::from_double(threshold), convert<P>(K::params_of(o.params).epsilon));
  pp.phi0 = P::from_double(phi0);
  pp.phi_decay = P::from_double(o.phi_decay);
  pp.decay = o.reuse.decay;
  pp.low_confidence = o.reuse.low;
  auto keepers = std::make_unique<K>(K::params_of(o.params), pp, model, seed);
  return play<S>(o, *keepers, seed, counts);
}

/// --hours of learning by `keepers` on the trial's simulator seed: each episode's start (hours) and duration;
/// `between` runs after every episode (the -ask methods' refit).
template <class S, class Keepers, class Between>
ex::Curve play(const Options& o, Keepers& keepers, std::uint64_t seed, chatrl::PprCounts& counts, Between between) {
  auto game = std::make_unique<ka::Game<S>>(o.era, seed);
  ex::Curve c;
  const auto limit = static_cast<std::int64_t>(o.hours * static_cast<double>(ka::CYCLES_PER_HOUR));
  for (std::int64_t elapsed = 0; elapsed < limit;) {
    const auto rec = game->episode(keepers);
    c.t.push_back(static_cast<double>(elapsed) / static_cast<double>(ka::CYCLES_PER_HOUR));
    c.y.push_back(rec.duration() / 10.0);
    elapsed += rec.duration();
    between();
  }
  counts = keepers.counts();
  return c;
}

/// DRoP keepers (a drop-* method) over the priors; with an Ask hook (-ask methods) the keepers ask through it and
/// `between` refits the model between episodes.
template <class S, class W, class Model, std::size_t NP, class Ask = NoAsk, class Between = NoHook>
ex::Curve learn_drop(const Options& o, const std::array<const Model*, NP>& priors, const std::string& method,
                     std::uint64_t seed, chatrl::PprCounts& counts, Ask* ask = nullptr, Between between = {}) {
  using K = ka::DropKeepers<W, Model, NP, ka::DEFAULT_MEMORY, Ask>;
  const ex::DropMethod d = ex::drop_method(method);
  auto dp = K::drop_params(o.params, d.rule, d.update);
  if (o.reuse.drop_beta >= 0) dp.beta = K::Unit::from_double(o.reuse.drop_beta);
  dp.bootstrap = o.reuse.bootstrap;
  dp.own = o.reuse.own;
  if (o.reuse.drop_explore >= 0) dp.explore = K::Unit::from_double(o.reuse.drop_explore);
  auto keepers = std::make_unique<K>(K::params_of(o.params), dp, priors, seed, ask);  // over 1.3 MB: on the heap
  if (o.reuse.drop_optimism > 0) keepers->optimistic_start(W::from_double(o.reuse.drop_optimism));
  return play<S>(o, *keepers, seed, counts, between);
}

/// The -ask methods' demonstrator: the trial's scripted source answering from the 13 state variables, its slips
/// and mistakes included (a stream of its own), and the features as rows.
template <class S>
struct KeepawayAsk {
  struct Persona {
    ka::Demonstrator<S> demo;
    std::size_t answer(const ka::Features<S>& f) { return demo.act(f); }
  };
  static void row(const ka::Features<S>& f, std::vector<double>& out) {
    for (const auto& v : f) out.push_back(v.to_double());
  }
};

struct Job {
  std::int64_t trial = 0;
  std::string method;
  ex::Curve curve;
  ModelStats ms;
  DemoStats ds;
  chatrl::PprCounts counts;
  std::int64_t asked = 0;  ///< -ask methods: pairs the demonstrator gave
  Demonstration asked_log;  ///< --ask-log's job: those pairs, as demonstration rows
};

/// Whether this job's asked pairs are --ask-log's: the first trial of the range, the first -ask method.
bool logs_asks(const Options& o, const Job& job) {
  if (o.ask_log.empty() || job.trial != o.range.first) return false;
  for (const auto& m : o.methods)
    if (ex::drop_method(m).ask) return m == job.method;
  return false;
}

template <class S, class W>
void run_job(const Options& o, Job& job) {
  using P = probability_t<W>;
  using Ref = ModelRef<P, ka::NUM_STATE_VARS, ka::NUM_ACTIONS>;
  const std::uint64_t seed = trial_seed(o, job.trial);
  Demonstration demo = o.demo ? *o.demo : record(o, o.source, seed, job.ds);
  const ex::DropMethod dm = ex::drop_method(job.method);
  if (dm.more) {
    // -more: the demonstrator's next episodes (the recording is sequential), cut to --ask-budget extra rows.
    const std::size_t want = demo.rows() + static_cast<std::size_t>(o.reuse.ask_budget);
    Options more = o;
    while (demo.rows() < want) {
      more.demo_episodes *= 2;  // the trial's own episodes first, then as many again, and so on
      DemoStats ignored;
      demo = record(more, o.source, seed, ignored);
    }
    demo.x.resize(want * ka::NUM_STATE_VARS);
    demo.action.resize(want);
    demo.episode.resize(want);
  }
  job.ds.rows = demo.rows();
  const chat_train::FitData f = fit_data(demo);
  double threshold = 0;
  const bool drop = dm.is_drop;
  auto model = make_model(drop ? o.reuse.drop_model : job.method, f, o, threshold, job.ms);
  if (drop && !o.teachers.empty()) {
    // --teachers: one demonstration and one --drop-model fit per teacher (the trial's seed for each).
    std::vector<std::unique_ptr<HostModel>> models;
    std::vector<Ref> refs;
    for (const auto& t : o.teachers) {
      DemoStats ts;
      const Demonstration d = record(o, t, seed, ts);
      double th = 0;
      ModelStats ms;
      models.push_back(make_model(o.reuse.drop_model, fit_data(d), o, th, ms));
    }
    for (const auto& m : models) refs.emplace_back(m.get());
    if (refs.size() == 1) {
      job.curve = learn_drop<S, W, Ref, 1>(o, {&refs[0]}, job.method, seed, job.counts);
    } else if (refs.size() == 2) {
      job.curve = learn_drop<S, W, Ref, 2>(o, {&refs[0], &refs[1]}, job.method, seed, job.counts);
    } else {
      job.curve = learn_drop<S, W, Ref, 3>(o, {&refs[0], &refs[1], &refs[2]}, job.method, seed, job.counts);
    }
  } else if (drop && dm.ask) {
    // -ask: the model behind a RefitModel; the pairs the demonstrator gives join the demonstration and the model is
    // refitted between episodes (asking.hpp).
    runner::RefitModel refit(std::move(model));
    const Ref ref(&refit);
    using Asker = runner::Asker<KeepawayAsk<S>, Ref>;
    Asker asker(runner::ask_options(o.reuse.ask_budget, o.reuse.ask_fraction), refit, threshold,
                {ka::Demonstrator<S>(kind_of(o.source), seed ^ 0x61736b73ULL)});  // "asks"
    job.curve = learn_drop<S, W, Ref, 1>(o, {&ref}, job.method, seed, job.counts, &asker, [&] {
      if (!asker.refit_due()) return;
      asker.drain_into(demo, static_cast<long long>(o.demo_episodes + asker.refits()));
      double th = 0;
      ModelStats ms;
      refit.replace(make_model(o.reuse.drop_model, fit_data(demo), o, th, ms));
    });
    job.asked = asker.asked();
    if (logs_asks(o, job)) {
      job.asked_log = empty_demo();
      job.asked_log.x = asker.asked_x();
      job.asked_log.action = asker.asked_actions();
      job.asked_log.episode.assign(job.asked_log.action.size(), 0);
    }
  } else if (drop) {
    const Ref ref(model.get());
    job.curve = learn_drop<S, W, Ref, 1>(o, {&ref}, job.method, seed, job.counts);
  } else if (!model) {
    job.curve = learn<S, W>(o, ka::NoModel<P>{}, 1.0, 0.0, seed, job.counts);
  } else if (job.method == "ensemble") {
    const std::array<P, 5> ts = {P::from_ratio(5, 10), P::from_ratio(6, 10), P::from_ratio(7, 10),
                                 P::from_ratio(8, 10), P::from_ratio(9, 10)};
    const confidence::ThresholdEnsemble<Ref, 5> ens(Ref(model.get()), ts, ka::HOLD);
    job.curve = learn<S, W>(o, ens, 0.0, o.phi_decay, seed, job.counts);
  } else {
    job.curve = learn<S, W>(o, Ref(model.get()), threshold, o.phi_decay, seed, job.counts);
  }
}

/// The options of a command line (`--help` handled by the caller).
Options parse_options(const Args& args) {
  Options o;
  o.methods = ex::parse_methods(args.str("methods", "no-prior,hat1,hat2,gphat"));
  o.demo_path = args.str("demo", "");
  o.source = args.choice("source", "simple-response", {"simple-response", "complex-strategy", "novice", "learned-policy"});
  o.trials = args.integer("trials", 10, 1, 100000);
  o.hours = args.real("hours", 20, 0.01, 10000);
  o.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, INT64_MAX));
  o.threads = args.integer("threads", 2, 1, 256);
  o.range = ex::parse_range(args.str("trial-range", ""), o.trials);
  o.fixed = args.choice("scalar", "fixed", {"fixed", "float"}) == "fixed";
  o.params = args.choice("params", "paper", {"paper", "framework"}) == "paper" ? ka::ParamSet::paper : ka::ParamSet::framework;
  o.era = args.choice("era", "v19", {"v19", "2003"}) == "v19" ? ka::Era::v19 : ka::Era::y2003;
  o.demo_episodes = args.integer("demo-episodes", 20, 1, 100000);
  o.jumpstart_episodes = args.integer("jumpstart-episodes", 10, 1, 1000000);
  o.learned_hours = args.real("learned-hours", 40, 0.01, 1000);
  o.phi_decay = args.real("phi-decay", 0.999, 0, 1);
  // DRoP's prior: the J48 with leaf accuracy (a policy over Hold and both passes; GPHAT's classifiers cover the
  // passes only, Hold being CHAT's a0), chosen on held-out seeds (bench/README.md).
  o.reuse = ex::parse_reuse(args, LowConfidence::default_action, "dthat");
  o.teachers = ex::parse_teachers(
      args.str("teachers", ""),
      [](const std::string& t) {
        return t == "simple-response" || t == "complex-strategy" || t == "novice" || t == "learned-policy";
      },
      "keepaway", "simple-response,complex-strategy,novice,learned-policy", 3);
  for (const auto& m : o.methods) {
    const ex::DropMethod d = ex::drop_method(m);
    if ((d.ask || d.more) && (!o.demo_path.empty() || !o.teachers.empty()))
      throw UsageError("--methods: " + m + " records the demonstrator itself (no --demo, no --teachers)");
    if (d.ask && o.source == "learned-policy")
      throw UsageError("--methods: " + m + " asks a scripted demonstrator (simple-response, complex-strategy, novice)");
  }
  o.t_gp = args.real("threshold-gp", 0.9, 0, 1);
  o.t_nn = args.real("threshold-nn", 0.6, 0, 1);
  o.t_dt = args.real("threshold-dt", 0.85, 0, 1);
  o.gp_background_clusters = args.integer("gp-background-clusters", 3, -1, 64);
  if (o.gp_background_clusters == 0) throw UsageError("--gp-background-clusters must be -1 (Weka's CV) or 1..64");
  const std::string gpc = args.choice("gp-confidence", "posterior-cluster", {"posterior-cluster", "posterior-action"});
  o.gp_mode = gpc == "posterior-action" ? confidence::GaussianConfidence::posterior_action
                                        : confidence::GaussianConfidence::posterior_cluster;
  o.json_path = args.output("json");
  o.csv_path = args.output("csv");
  o.svg_path = args.output("svg");
  o.ask_log = args.output("ask-log");
  if (!o.ask_log.empty() && std::none_of(o.methods.begin(), o.methods.end(),
                                         [](const std::string& m) { return ex::drop_method(m).ask; }))
    throw UsageError("--ask-log FILE needs a drop-*-ask method in --methods");
  o.md_path = args.output("md");
  args.reject_unused();
  return o;
}

/// Every option that changes a result, as canonical strings (numbers as %.17g): what merge compares and the
/// command line it re-parses.
std::string settings_of(const Options& o) {
  std::string methods;
  for (const auto& m : o.methods) methods += (methods.empty() ? "" : ",") + m;
  std::vector<std::pair<std::string, std::string>> kv = {
      {"methods", methods},
      {"source", o.source},
      {"trials", std::to_string(o.trials)},
      {"hours", exact_number(o.hours)},
      {"seed", std::to_string(o.seed)},
      {"scalar", o.fixed ? "fixed" : "float"},
      {"params", ka::to_string(o.params)},
      {"era", o.era == ka::Era::v19 ? "v19" : "2003"},
      {"demo-episodes", std::to_string(o.demo_episodes)},
      {"jumpstart-episodes", std::to_string(o.jumpstart_episodes)},
      {"phi-decay", exact_number(o.phi_decay)},
      {"threshold-gp", exact_number(o.t_gp)},
      {"threshold-nn", exact_number(o.t_nn)},
      {"threshold-dt", exact_number(o.t_dt)},
      {"gp-confidence", o.gp_mode == confidence::GaussianConfidence::posterior_action ? "posterior-action"
                                                                                      : "posterior-cluster"},
      {"gp-background-clusters", std::to_string(o.gp_background_clusters)}};
  if (!o.demo_path.empty()) kv.insert(kv.begin() + 2, {"demo", o.demo_path});
  // Only a run with a learned-policy demonstration depends on its training time.
  const bool learned = (o.demo_path.empty() && o.source == "learned-policy") ||
                       std::find(o.teachers.begin(), o.teachers.end(), "learned-policy") != o.teachers.end();
  if (learned) kv.push_back({"learned-hours", exact_number(o.learned_hours)});
  for (auto& e : ex::reuse_settings(o.reuse)) kv.push_back(std::move(e));
  if (!o.teachers.empty()) {
    std::string t;
    for (const auto& n : o.teachers) t += (t.empty() ? "" : ",") + n;
    kv.emplace_back("teachers", t);
  }
  return settings_json(kv);
}

/// One (trial, method) run reduced to what the statistics need; merge reads these back from "raw".
struct Row {
  std::int64_t trial = 0;
  std::string method;
  std::vector<double> bins;
  double js = 0, area5 = 0, area = 0, final_bin = 0, depth = 0, acc = 0, clusters = 0, reuse = 0, demo_mean = 0;
  double asked = 0;  ///< written only when > 0 (older runs have none)
};

std::size_t num_bins(const Options& o) { return static_cast<std::size_t>(std::ceil(o.hours / o.bin_h - 1e-9)); }

Row row_of(const Options& o, const Job& j) {
  Row r;
  r.trial = j.trial;
  r.method = j.method;
  r.bins = ex::binned(j.curve, o.bin_h, num_bins(o));
  r.js = ex::first_mean(j.curve, static_cast<std::size_t>(o.jumpstart_episodes));
  r.area5 = ex::area(r.bins, o.bin_h, std::min(5.0, o.hours));
  r.area = ex::area(r.bins, o.bin_h, o.hours);
  r.final_bin = r.bins.empty() ? std::nan("") : r.bins.back();
  r.depth = j.ms.depth;
  r.acc = j.ms.accuracy;
  r.clusters = j.ms.clusters;
  r.reuse = static_cast<double>(j.counts.model);
  r.demo_mean = j.ds.mean_duration_s;
  r.asked = static_cast<double>(j.asked);
  return r;
}

std::string raw_json(const std::vector<Row>& rows) {
  std::string s = "[";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    s += std::string(i ? ",\n  " : "\n  ") + "{\"trial\": " + std::to_string(r.trial) + ", \"method\": \"" + r.method +
         "\", \"jumpstart\": " + exact_number(r.js) + ", \"area5\": " + exact_number(r.area5) + ", \"area\": " +
         exact_number(r.area) + ", \"final_bin\": " + exact_number(r.final_bin) + ", \"depth\": " +
         exact_number(r.depth) + ", \"accuracy\": " + exact_number(r.acc) + ", \"clusters\": " +
         exact_number(r.clusters) + ", \"model_decisions\": " + exact_number(r.reuse) + ", \"demo_mean\": " +
         exact_number(r.demo_mean) + (r.asked > 0 ? ", \"asked\": " + exact_number(r.asked) : std::string()) +
         ", \"bins\": " + exact_array(r.bins) + "}";
  }
  return s + "]";
}

/// Tables, JSON, CSV and SVG from the rows (trial order, then method order), for a run or a merge.
MergeOutputs summary_of(const Options& o, const std::vector<Row>& rows, double wall) {
  const std::size_t nbins = num_bins(o);
  struct PerMethod {
    std::vector<double> js, area5, area, final_bin, depth, acc, clusters, reuse, asked;
    std::vector<std::vector<double>> bins;
  };
  std::map<std::string, PerMethod> pm;
  std::vector<double> demo_means;
  for (const Row& r : rows) {
    PerMethod& p = pm[r.method];
    p.bins.push_back(r.bins);
    p.js.push_back(r.js);
    p.area5.push_back(r.area5);
    p.area.push_back(r.area);
    p.final_bin.push_back(r.final_bin);
    p.depth.push_back(r.depth);
    p.acc.push_back(r.acc);
    p.clusters.push_back(r.clusters);
    p.reuse.push_back(r.reuse);
    p.asked.push_back(r.asked);
    if (r.method == o.methods.front()) demo_means.push_back(r.demo_mean);
  }
  const bool have_np = pm.count("no-prior") != 0;
  const std::string hat = pm.count("hat2") ? "hat2" : (pm.count("hat1") ? "hat1" : "");
  const double np_js = have_np ? stats::mean(pm["no-prior"].js) : std::nan("");

  using ex::cell;
  using ex::nanmean;

  std::string json = "{\"domain\": \"keepaway\", \"source\": \"" + (o.demo_path.empty() ? o.source : o.demo_path) +
                     "\", \"scalar\": \"" + (o.fixed ? "fixed" : "float") + "\", \"params\": \"" +
                     ka::to_string(o.params) + "\", \"era\": \"" + (o.era == ka::Era::v19 ? "v19" : "2003") +
                     "\", \"hours\": " + json_number(o.hours) + ", \"trials\": [" + std::to_string(o.range.first) +
                     ", " + std::to_string(o.range.second) + "], \"seed\": " + std::to_string(o.seed) +
                     ", \"jumpstart_episodes\": " + std::to_string(o.jumpstart_episodes) +
                     ", \"bin_hours\": " + json_number(o.bin_h) + ", \"wall_s\": " + json_number(wall) +
                     ",\n \"demonstration\": {\"episodes\": " + std::to_string(o.demo_episodes) +
                     ", \"mean_duration_s\": " + json_number(nanmean(demo_means)) + "},\n \"methods\": {";
  std::string table;
  char line[512];
  // The 5-hour column (the paper's Table 3) only when the run is longer than 5 h; it would repeat the total.
  const bool col5 = o.hours > 5;
  std::snprintf(line, sizeof line,
                "| method | jumpstart (s) | p vs no-prior | %stotal reward %.3g h (s h) | p vs "
                "no-prior | p vs HAT | last hour (s) | depth | accuracy | clusters |\n|---|---|---|%s---|---|---|---|---|---|---|\n",
                col5 ? "total reward 5 h (s h) | " : "", o.hours, col5 ? "---|" : "");
  table += line;
  Plot plot{"Keepaway 3v2: CHAT methods (" + (o.demo_path.empty() ? o.source : std::string("demo file")) + ", " +
                std::to_string(o.range.second - o.range.first) + " trials, 95 % CI)",
            "training time (simulated hours)", "episode duration (s)", {}};
  std::string csv = "method,trial,bin_start_h,mean_duration_s\n";
  std::string notes;  // after the table: what the -ask methods asked
  bool first_method = true;
  for (const auto& m : o.methods) {
    PerMethod& p = pm[m];
    ex::Stat js = ex::stat_of(p.js), a5 = ex::stat_of(p.area5), a = ex::stat_of(p.area), fin = ex::stat_of(p.final_bin);
    js.mean -= np_js;  // jumpstart is relative to no-prior
    if (have_np && m != "no-prior") {
      js.p_no_prior = stats::welch(p.js, pm["no-prior"].js).p;
      a.p_no_prior = stats::welch(p.area, pm["no-prior"].area).p;
      a5.p_no_prior = stats::welch(p.area5, pm["no-prior"].area5).p;
    }
    if (!hat.empty() && m != hat) {
      js.p_hat = stats::welch(p.js, pm[hat].js).p;
      a.p_hat = stats::welch(p.area, pm[hat].area).p;
      a5.p_hat = stats::welch(p.area5, pm[hat].area5).p;
    }
    std::vector<double> js_rel;
    for (double v : p.js) js_rel.push_back(v - np_js);
    const ex::MeanCurve curve = ex::mean_curve(m, p.bins, nbins, o.bin_h);
    plot.series.push_back(curve.series);
    for (std::size_t t = 0; t < p.bins.size(); ++t)
      for (std::size_t k = 0; k < nbins; ++k)
        csv += m + "," + std::to_string(o.range.first + static_cast<std::int64_t>(t)) + "," +
               json_number(static_cast<double>(k) * o.bin_h) + "," + json_number(p.bins[t][k]) + "\n";
    json += std::string(first_method ? "" : ",") + "\n  \"" + m + "\": {\"jumpstart_s\": " + ex::stat_json(js, js_rel) +
            ",\n   \"initial_duration_s\": " + ex::stat_json(ex::stat_of(p.js), p.js) +
            ",\n   \"total_reward_sh\": " + ex::stat_json(a, p.area) +
            ",\n   \"total_reward_5h_sh\": " + ex::stat_json(a5, p.area5) +
            ",\n   \"last_bin_duration_s\": " + ex::stat_json(fin, p.final_bin) +
            ",\n   \"tree_depth\": " + json_number(nanmean(p.depth)) + ", \"accuracy\": " + json_number(nanmean(p.acc)) +
            ", \"clusters_per_action\": " + json_number(nanmean(p.clusters)) +
            ", \"model_decisions\": " + json_number(nanmean(p.reuse)) +
            (ex::drop_method(m).ask ? ", \"asked\": " + json_number(nanmean(p.asked)) : std::string()) +
            ",\n   \"curve\": {\"bin_start_h\": " + json_array(curve.bin_start) + ", \"mean\": " +
            json_array(curve.mean) + ", \"ci95\": " + json_array(curve.ci95) + "}}";
    first_method = false;
    table += "| " + m + " | " + cell(js.mean, "%+.2f") + " +- " + cell(js.ci95, "%.2f") + " | " +
             cell(js.p_no_prior, "%.2g") + " | " + (col5 ? cell(a5.mean, "%.1f") + " | " : std::string()) +
             cell(a.mean, "%.1f") + " +- " +
             cell(a.ci95, "%.1f") + " | " + cell(a.p_no_prior, "%.2g") + " | " + cell(a.p_hat, "%.2g") + " | " +
             cell(fin.mean, "%.2f") + " | " + cell(nanmean(p.depth), "%.1f") + " | " +
             cell(nanmean(p.acc) * 100, "%.1f %%") + " | " + cell(nanmean(p.clusters), "%.1f") + " |\n";
    if (ex::drop_method(m).ask) notes += "\n" + m + ": " + cell(nanmean(p.asked), "%.1f") + " pairs asked a trial (mean).\n";
  }
  json += "\n },\n \"trials_total\": " + std::to_string(o.trials) + ", \"settings\": " + settings_of(o) +
          ",\n \"raw\": " + raw_json(rows) + "}\n";
  char head[1024];
  std::snprintf(head, sizeof head, "Keepaway 3v2, CHAT (%s demonstration, %lld episodes, mean %.2f s), %s parameters, %s rules, %s, "
              "%lld trials x %.3g h, %.1f s wall\n\n",
              o.demo_path.empty() ? o.source.c_str() : o.demo_path.c_str(), static_cast<long long>(o.demo_episodes),
              nanmean(demo_means), ka::to_string(o.params), o.era == ka::Era::v19 ? "v19" : "2003",
              o.fixed ? "fixed point" : "float reference", static_cast<long long>(o.range.second - o.range.first),
              o.hours, wall);
  MergeOutputs out;
  out.md = std::string(head) + table + notes;
  out.json = json;
  out.csv = csv;
  out.svg = render_svg(plot);
  return out;
}

/// Keepaway for the one runner (runner.hpp): its options, the (trial, method) job on the fixed or float path,
/// its rows and its summary (training time in simulated hours).
struct KeepawayExperiment {
  using Options = bench::Options;
  using Job = bench::Job;
  using Row = bench::Row;
  static const char* help() {
    static const std::string text = std::string(HELP) + ex::REUSE_HELP;
    return text.c_str();
  }
  static constexpr const char* HELP =
    "usage: chat-bench experiment --domain keepaway [--methods LIST=no-prior,hat1,hat2,gphat]\n"
    "         [--source simple-response|complex-strategy|novice|learned-policy=simple-response | --demo FILE]\n"
    "         [--trials K=10] [--hours H=20] [--seed S=1] [--threads T=2] [--trial-range A:B]\n"
    "         [--scalar fixed|float=fixed] [--params paper|framework=paper] [--era v19|2003=v19]\n"
    "         [--demo-episodes 20] [--jumpstart-episodes 10] [--learned-hours 40] [--phi-decay 0.999]\n"
    "         [--threshold-gp 0.9] [--threshold-nn 0.6] [--threshold-dt 0.85]\n"
    "         [--gp-confidence posterior-cluster|posterior-action] [--gp-background-clusters 3|-1]\n"
    "         [--teachers LIST (drop-* methods: up to 3 of the sources, one prior each)]\n"
    "         [--ask-log FILE (the states the first -ask method asked about in the first trial, with the\n"
    "         scripted answers, as a chatrl demonstration: `chat-train play --label FILE` lets a person answer)]\n"
    "         [--json F] [--csv F] [--svg F] [--md F]\n"
    "Methods: no-prior hat1 hat2 gphat nnhat dthat ensemble (CHAT section 6); gphat@T, nnhat@T, dthat@T\n"
    "follow the model where its confidence >= T (Figure 6: gphat@0.5,...,gphat@0.9,ensemble). Jumpstart: mean duration of\n"
    "the first --jumpstart-episodes episodes minus no-prior's; total reward: area under duration vs hours.\n";
  static const char* label() { return "keepaway experiment (trial, method) runs"; }
  static Options parse_options(const Args& args) { return bench::parse_options(args); }
  /// Every input is read and checked before the first run: a malformed --demo is chat-train's one located line
  /// (file:line:col: error: ...) and exit 2, with no run started and no output written.
  static int load_inputs(Options& o) {
    if (o.demo_path.empty()) return 0;
    try {
      o.demo = std::make_shared<const Demonstration>(load_demo(o.demo_path));
      // What every model's fit refuses, refused before any run that fits one: no rows, or one action only.
      const Demonstration& d = *o.demo;
      const bool fits =
          std::any_of(o.methods.begin(), o.methods.end(), [](const std::string& m) { return m != "no-prior"; });
      if (!fits) return 0;
      if (d.rows() == 0) throw chat_train::Error(o.demo_path, 1, 1, "no demonstration rows to fit");
      if (std::all_of(d.action.begin(), d.action.end(), [&](int a) { return a == d.action.front(); }))
        throw chat_train::Error(o.demo_path, 1, 1,
                                "every row is action " + std::to_string(d.action.front()) +
                                    ": a confidence model needs at least two actions");
    } catch (const chat_train::Error& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return chat_train::EXIT_BAD_INPUT;
    }
    return 0;
  }
  static const Options* context(const Options& o) { return &o; }  // every job reads only the options
  /// --ask-log: the logged job's asked states and the scripted answers, published with the run's other outputs.
  static void stage_outputs(const Options& o, const std::vector<Job>& jobs, OutputFiles& files) {
    for (const Job& j : jobs) {
      if (!logs_asks(o, j)) continue;
      if (j.asked_log.rows() == 0) {
        std::fprintf(stderr, "chat-bench: --ask-log: trial %lld's %s asked nothing; %s not written\n",
                     static_cast<long long>(j.trial), j.method.c_str(), o.ask_log.c_str());
        continue;
      }
      chat_train::Demo d = fit_data(j.asked_log).demo;
      d.extra_meta = {{"source", "ask-log"}, {"method", j.method}, {"trial", std::to_string(j.trial)},
                      {"seed", std::to_string(o.seed)}};
      files.add(o.ask_log,
                chat_train::detail::ends_with(o.ask_log, ".arff") ? chat_train::to_arff(d) : chat_train::to_csv(d));
    }
  }
  static Job job(std::int64_t t, const std::string& m) {
    Job j;
    j.trial = t;
    j.method = m;
    return j;
  }
  static void run_job(const Options& o, const Options*, Job& j) {
    if (o.fixed) {
      bench::run_job<Q16_16, Q16_16>(o, j);
    } else {
      bench::run_job<RealD, RealD>(o, j);
    }
  }
  static Row row_of(const Options& o, const Job& j) { return bench::row_of(o, j); }
  static std::size_t num_bins(const Options& o) { return bench::num_bins(o); }
  static void read_row(const json::Reader& r, const json::Value& v, Row& row) {
    row.js = r.number(v, "jumpstart");
    row.area5 = r.number(v, "area5");
    row.area = r.number(v, "area");
    row.final_bin = r.number(v, "final_bin");
    row.depth = r.number(v, "depth");
    row.acc = r.number(v, "accuracy");
    row.clusters = r.number(v, "clusters");
    row.reuse = r.number(v, "model_decisions");
    row.demo_mean = r.number(v, "demo_mean");
    row.asked = v.find("asked") != nullptr ? r.number(v, "asked") : 0;
  }
  static MergeOutputs summarize(const Options& o, const std::vector<Row>& rows, double wall) {
    return summary_of(o, rows, wall);
  }
};

}  // namespace

int keepaway_experiment(const Args& args) { return runner::experiment<KeepawayExperiment>(args); }

int keepaway_merge(const std::vector<MergeSlice>& slices, const MergeOutputs& paths) {
  return runner::merge<KeepawayExperiment>(slices, paths);
}

/// Section 6 for `chat-bench paper`: the four Table 1 demonstrations (Tables 2, 3, Figure 5), then Figure 6 (the
/// threshold ensemble against each of its single GPHAT thresholds, simple-response). Full: 10 trials x 20 h;
/// --quick: 2 trials x 1 h.
std::vector<runner::PaperRun> keepaway_paper_runs(const runner::PaperScale& scale, const std::string& out) {
  const std::vector<std::tuple<std::string, std::string, std::string>> runs = {
      {"keepaway_simple-response", "simple-response", "no-prior,hat1,hat2,gphat,dthat,nnhat,ensemble"},
      {"keepaway_complex-strategy", "complex-strategy", "no-prior,hat1,hat2,gphat"},
      {"keepaway_novice", "novice", "no-prior,hat1,hat2,gphat"},
      {"keepaway_learned-policy", "learned-policy", "no-prior,hat1,hat2,gphat"},
      {"keepaway_figure6", "simple-response", "no-prior,gphat@0.5,gphat@0.6,gphat@0.7,gphat@0.8,gphat@0.9,ensemble"}};
  std::vector<runner::PaperRun> out_runs;
  for (const auto& [file, source, methods] : runs) {
    std::vector<std::string> words = {"chat-bench", "experiment", "--methods", methods,        "--source",
                                      source,       "--trials",   scale.trials(), "--hours", scale.quick ? "1" : "20",
                                      "--threads",  scale.threads};
    for (auto& w : runner::paper_outputs(out, file)) words.push_back(w);
    out_runs.push_back({"keepaway " + source, file, keepaway_experiment, words});
  }
  return out_runs;
}

}  // namespace chatrl::bench
