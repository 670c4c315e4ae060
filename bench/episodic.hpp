// SPDX-License-Identifier: MIT
// episodic.hpp: the runner's methods (host only) and Episodic<Task>, the experiment of any domain whose training time
// is counted in episodes (Mario, Cartpole, a user's own task). fit_method fits a CHAT method's model from a
// demonstration; MethodAgent is the one chatrl::Agent with the method's selector (epsilon-greedy, PPR over the
// model, or over its threshold ensemble); Episodic<Task> is the struct runner::experiment and runner::merge take.
#pragma once

#include "asking.hpp"
#include "experiment.hpp"
#include "merge.hpp"
#include "models.hpp"
#include "reuse.hpp"
#include "runner.hpp"

#include "chatrl/agent.hpp"
#include "chatrl/confidence/ensemble.hpp"
#include "chatrl/drop.hpp"
#include "chatrl/ppr.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace chatrl::bench::runner {

/// Whether Task has a demonstrator to ask (Task::Persona, make_persona, row): the -ask methods need one.
template <class Task, class = void>
struct has_persona : std::false_type {};
template <class Task>
struct has_persona<Task, std::void_t<typename Task::Persona>> : std::true_type {};
/// A stand-in persona for a Task without one (the -ask methods are refused at parse time).
struct NoPersona {
  template <class Obs>
  std::size_t answer(const Obs&) {
    return 0;
  }
};
template <class Task, bool = has_persona<Task>::value>
struct PersonaOf {
  using type = NoPersona;
};
template <class Task>
struct PersonaOf<Task, true> {
  using type = typename Task::Persona;
};
/// Asker's view of a Task: its persona and rows.
template <class Task>
struct AskTask {
  using Persona = typename PersonaOf<Task>::type;
  template <class Obs>
  static void row(const Obs& obs, std::vector<double>& out) {
    if constexpr (has_persona<Task>::value) Task::row(obs, out);
  }
};

/// The probability type of the bench's PPR (the device's Q1.30).
using P = Probability;

/// A method's fitted model (nullptr for no-prior) and its PPR threshold, with what the tables report of it.
struct Fitted {
  std::unique_ptr<HostModel> model;
  double threshold = 0, accuracy = std::nan(""), depth = std::nan(""), clusters = std::nan("");
};

/// The method's model: hat1 (J48, always followed), dthat (leaf accuracy >= t_dt), gphat and ensemble
/// (Gaussians per action, posterior >= t_gp; the ensemble votes over 0.5..0.9), nnhat (2x50 softmax >= t_nn).
/// gphat@T, nnhat@T and dthat@T use T. The Gaussians are diagonal when `diagonal` (rare actions of a recorded
/// demonstration have fewer rows than features + 1), and an action seen once gets no classifier.
inline Fitted fit_method(const std::string& name, const chat_train::FitData& f, std::size_t num_features, double t_gp,
                         double t_nn, double t_dt, bool diagonal = true) {
  const ex::MethodSpec spec = ex::split_method(name);
  if (spec.threshold >= 0) {
    if (spec.base == "gphat") t_gp = spec.threshold;
    if (spec.base == "nnhat") t_nn = spec.threshold;
    if (spec.base == "dthat") t_dt = spec.threshold;
  }
  const std::string& method = spec.base;
  Fitted out;
  if (method == "hat1" || method == "dthat") {
    auto t = std::make_unique<TreeModel>(f, -1, num_features);
    out.depth = static_cast<double>(t->depth());
    out.accuracy = t->accuracy();
    out.threshold = method == "dthat" ? t_dt : 0.0;
    out.model = std::move(t);
  } else if (method == "gphat" || method == "ensemble") {
    chat_train::GaussianFitOptions go;
    go.full_covariance = !diagonal;
    go.skip_sparse_actions = true;
    auto g = std::make_unique<GaussianHostModel>(f, go);
    double k = 0, n = 0;
    for (auto c : g->fit().clusters_per_action)
      if (c > 0) k += static_cast<double>(c), n += 1;
    out.clusters = n > 0 ? k / n : 0;
    out.accuracy = g->fit().training_accuracy;
    out.threshold = method == "gphat" ? t_gp : 0.0;
    out.model = std::move(g);
  } else if (method == "nnhat") {
    out.model = std::make_unique<MlpHostModel>(f, chat_train::MlpFitOptions{});
    out.threshold = t_nn;
  }
  return out;
}

/// The learner of one method, each the one chatrl::Agent: epsilon-greedy (no-prior), PPR over the method's model,
/// over the threshold ensemble of it (thresholds 0.5..0.9), or DRoP over it (drop-*: online confidence in the
/// model and in the agent's own Q over the agent's tiles). The agent draws from rng and keeps its selector's state
/// (phi, counts, confidences) across episodes. Task gives `template <class Sel> using Agent`, `default_params()`,
/// `default_selector()`, `NUM_FEATURES`, `NUM_ACTIONS`, `DEFAULT_ACTION` and `episode(env, ctx, agent, rng)`.
template <class Task>
class MethodAgent {
 public:
  using Ref = ModelRef<P, Task::NUM_FEATURES, Task::NUM_ACTIONS>;
  using Ens = confidence::ThresholdEnsemble<Ref, 5>;
  using Plain = typename Task::template Agent<typename Task::NoPrior>;
  using Single = typename Task::template Agent<PprSelector<Ref, P>>;
  using Multi = typename Task::template Agent<PprSelector<Ens, P>>;
  using Unit = typename Plain::Unit;
  using Weight = typename Plain::Weight;
  /// DRoP over K priors (drop-* methods; K > 1 with --teachers).
  template <std::size_t K>
  using DropTbl = DropTable<typename Plain::Weight, K + 1, Plain::MEMORY>;
  template <std::size_t K>
  using DropSel = DropSelector<Ref, K, DropTbl<K>, Plain::NUM_ACTIVE, P>;
  template <std::size_t K>
  using Dropping = typename Task::template Agent<DropSel<K>>;
  /// DRoP that asks its demonstrator (-ask methods: one prior).
  using Ask = Asker<AskTask<Task>, Ref>;
  using AskSel = DropSelector<Ref, 1, DropTbl<1>, Plain::NUM_ACTIVE, P, Ask>;
  using Asking = typename Task::template Agent<AskSel>;
  static constexpr std::size_t MAX_TEACHERS = 3;

  /// model: the method's (nullptr for no-prior); teachers: a drop-* method's priors when there are several (the
  /// first is `model`'s demonstration's), at most MAX_TEACHERS; ask: a drop-*-ask method's hook (one prior).
  MethodAgent(Pcg32& rng, const PprParams<P, P>& ppr, const std::string& method, const HostModel* model,
              const DropParams<Unit>& drop = {}, const std::vector<const HostModel*>& teachers = {},
              Ask* ask = nullptr, double optimism = 0)
      : ref_(model), optimism_(optimism) {
    const auto params = Task::default_params();
    if (model == nullptr) {
      plain_ = std::make_unique<Plain>(params, Task::default_selector(), rng);
    } else if (ex::drop_method(method).is_drop && ask != nullptr) {
      table1_ = std::make_unique<DropTbl<1>>();
      if (optimism_ > 0) drop_optimistic_start<Plain::NUM_ACTIVE>(*table1_, Weight::from_double(optimism_));
      asking_ = std::make_unique<Asking>(params, AskSel(drop, {&ref_}, *table1_, ask), rng);
    } else if (ex::drop_method(method).is_drop) {
      for (std::size_t k = 0; k < teachers.size() && k < MAX_TEACHERS; ++k) refs_[k] = Ref(teachers[k]);
      if (teachers.size() <= 1) {
        make_drop<1>(params, drop, {&ref_}, rng, drop1_, table1_);
      } else if (teachers.size() == 2) {
        make_drop<2>(params, drop, {&refs_[0], &refs_[1]}, rng, drop2_, table2_);
      } else {
        make_drop<3>(params, drop, {&refs_[0], &refs_[1], &refs_[2]}, rng, drop3_, table3_);
      }
    } else if (method == "ensemble") {
      const std::array<P, 5> ts = {P::from_ratio(5, 10), P::from_ratio(6, 10), P::from_ratio(7, 10),
                                   P::from_ratio(8, 10), P::from_ratio(9, 10)};
      ens_ = std::make_unique<Ens>(ref_, ts, Task::DEFAULT_ACTION);
      multi_ = std::make_unique<Multi>(params, PprSelector<Ens, P>(ppr, *ens_), rng);
    } else {
      single_ = std::make_unique<Single>(params, PprSelector<Ref, P>(ppr, ref_), rng);
    }
  }

  // The selectors point at ref_, refs_, ens_ and the tables: a copy or a move would point into the original.
  MethodAgent(const MethodAgent&) = delete;
  MethodAgent& operator=(const MethodAgent&) = delete;

  /// One learning episode (rng: the run's generator, for an environment that draws its start); the Task's result.
  template <class Env, class Ctx>
  auto episode(Env& env, const Ctx& ctx, Pcg32& rng) {
    return visit(*this, [&](auto& a) { return Task::episode(env, ctx, a, rng); });
  }
  /// The greedy action on Q (ties low) for an observation.
  template <class Obs>
  std::size_t greedy_action(const Obs& obs) const {
    return visit(*this, [&](const auto& a) { return a.greedy_action(obs); });
  }
  PprCounts counts() const {
    return visit(*this, [](const auto& a) { return a.counts(); });
  }

 private:
  template <std::size_t K>
  void make_drop(const LearnerParams<Unit>& params, const DropParams<Unit>& drop, const std::array<const Ref*, K>& priors,
                 Pcg32& rng, std::unique_ptr<Dropping<K>>& agent, std::unique_ptr<DropTbl<K>>& table) {
    table = std::make_unique<DropTbl<K>>();
    if (optimism_ > 0) drop_optimistic_start<Plain::NUM_ACTIVE>(*table, Weight::from_double(optimism_));
    agent = std::make_unique<Dropping<K>>(params, DropSel<K>(drop, priors, *table), rng);
  }
  /// fn on the one agent this method runs (self: this object, const or not).
  template <class Self, class Fn>
  static auto visit(Self& self, Fn&& fn) {
    if (self.plain_) return fn(*self.plain_);
    if (self.multi_) return fn(*self.multi_);
    if (self.drop1_) return fn(*self.drop1_);
    if (self.drop2_) return fn(*self.drop2_);
    if (self.drop3_) return fn(*self.drop3_);
    if (self.asking_) return fn(*self.asking_);
    return fn(*self.single_);
  }

  Ref ref_;
  double optimism_;
  std::array<Ref, MAX_TEACHERS> refs_{Ref(nullptr), Ref(nullptr), Ref(nullptr)};
  std::unique_ptr<Ens> ens_;
  std::unique_ptr<Plain> plain_;
  std::unique_ptr<Single> single_;
  std::unique_ptr<Multi> multi_;
  std::unique_ptr<DropTbl<1>> table1_;
  std::unique_ptr<DropTbl<2>> table2_;
  std::unique_ptr<DropTbl<3>> table3_;
  std::unique_ptr<Dropping<1>> drop1_;
  std::unique_ptr<Dropping<2>> drop2_;
  std::unique_ptr<Dropping<3>> drop3_;
  std::unique_ptr<Asking> asking_;
};

/// The experiment of an episodic Task (training time = episodes, performance = Task::performance of an episode).
/// Task gives, beyond MethodAgent's needs:
///   NAME ("mario"), PERF ("score": JSON fields initial_score, last_block_score, mean_score, demo_score),
///   UNIT ("points": table headers), HELP, DEFAULT_METHODS, DEFAULT_EPISODES, DEFAULT_DEMO_EPISODES, DEFAULT_JUMPSTART,
///   DEFAULT_PHI_DECAY, DEFAULT_T_GP / _NN / _DT, Extra (its own options) with parse_extra(args, extra),
///   extra_settings(extra) (canonical words after "seed"), extra_json(extra) (fields after "block"),
///   Context context(extra), Env, record(ctx, seed, episodes, mean_perf) -> Demonstration,
///   performance(result) -> double, head(o-like fields) and plot_title(trials).
template <class Task>
struct Episodic {
  struct Options {
    std::vector<std::string> methods;
    std::string json_path, csv_path, svg_path, md_path;
    std::int64_t trials = 10, threads = 2, demo_episodes = Task::DEFAULT_DEMO_EPISODES,
                 jumpstart_episodes = Task::DEFAULT_JUMPSTART,
                 episodes = Task::DEFAULT_EPISODES, block = 100;
    std::pair<std::int64_t, std::int64_t> range{0, 10};
    std::uint64_t seed = 1;
    double t_gp = Task::DEFAULT_T_GP, t_nn = Task::DEFAULT_T_NN, t_dt = Task::DEFAULT_T_DT,
           phi_decay = Task::DEFAULT_PHI_DECAY;
    typename Task::Extra extra{};
    ex::ReuseOptions reuse{};
    std::vector<std::string> teachers;  ///< --teachers: the drop-* methods' priors, one demonstration each
  };
  struct Job {
    std::int64_t trial;
    std::string method;
    ex::Curve curve{};
    double demo_score = 0, accuracy = std::nan(""), depth = std::nan(""), clusters = std::nan("");
    std::uint64_t model_decisions = 0;
    std::int64_t asked = 0;  ///< -ask methods: pairs the demonstrator was asked for
  };
  /// One (trial, method) run reduced to what the statistics need; merge reads these back from "raw".
  struct Row {
    std::int64_t trial = 0;
    std::string method;
    std::vector<double> bins;
    double js = 0, area = 0, last = 0, acc = 0, depth = 0, clusters = 0, decisions = 0, demo = 0;
    double asked = 0;  ///< written only when > 0 (older runs have none)
  };

  static const char* help() {
    static const std::string text = std::string(Task::HELP) + ex::REUSE_HELP;
    return text.c_str();
  }
  static std::string label() { return std::string(Task::NAME) + " experiment (trial, method) runs"; }
  static Job job(std::int64_t t, const std::string& m) { return Job{t, m}; }
  static std::size_t num_bins(const Options& o) {
    return static_cast<std::size_t>((o.episodes + o.block - 1) / o.block);
  }
  static std::uint64_t trial_seed(const Options& o, std::int64_t t) {
    return o.seed * 1000003ULL + static_cast<std::uint64_t>(t);
  }

  static Options parse_options(const Args& args) {
    Options o;
    o.methods = ex::parse_methods(args.str("methods", Task::DEFAULT_METHODS));
    for (const auto& m : o.methods) {
      if (m == "hat2")
        throw UsageError(std::string("--methods: hat2 (one-vs-all pass trees) is Keepaway's; ") + Task::NAME +
                         " has hat1");
      if (m == "ensemble" && Task::LOW_CONFIDENCE == LowConfidence::own_policy)
        throw UsageError(std::string("--methods: ensemble votes for the default action a0 where the model is unsure; ") +
                         Task::NAME + " has no neutral a0 (below the threshold its PPR takes the agent's own action)");
    }
    o.trials = args.integer("trials", 10, 1, 100000);
    o.episodes = args.integer("episodes", Task::DEFAULT_EPISODES, 1, 10000000);
    o.block = args.integer("block", 100, 1, 10000000);
    o.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, INT64_MAX));
    Task::parse_extra(args, o.extra);
    o.threads = args.integer("threads", 2, 1, 256);
    o.range = ex::parse_range(args.str("trial-range", ""), o.trials);
    o.demo_episodes = args.integer("demo-episodes", Task::DEFAULT_DEMO_EPISODES, 1, 100000);
    o.jumpstart_episodes = args.integer("jumpstart-episodes", Task::DEFAULT_JUMPSTART, 1, 10000000);
    o.phi_decay = args.real("phi-decay", Task::DEFAULT_PHI_DECAY, 0, 1);
    o.reuse = ex::parse_reuse(args, Task::LOW_CONFIDENCE, Task::DROP_MODEL);

    o.teachers = ex::parse_teachers(args.str("teachers", ""), Task::is_teacher, Task::NAME, Task::TEACHERS,
                                    MethodAgent<Task>::MAX_TEACHERS);
    for (const auto& m : o.methods) {
      const ex::DropMethod d = ex::drop_method(m);
      if (d.ask && !has_persona<Task>::value)
        throw UsageError("--methods: " + m + " asks a demonstrator, and " + Task::NAME + " has none to ask");
      if ((d.ask || d.more) && !o.teachers.empty())
        throw UsageError("--methods: " + m + " asks the trial's one demonstrator (no --teachers)");
    }
    o.t_gp = args.real("threshold-gp", Task::DEFAULT_T_GP, 0, 1);
    o.t_nn = args.real("threshold-nn", Task::DEFAULT_T_NN, 0, 1);
    o.t_dt = args.real("threshold-dt", Task::DEFAULT_T_DT, 0, 1);
    o.json_path = args.output("json");
    o.csv_path = args.output("csv");
    o.svg_path = args.output("svg");
    o.md_path = args.output("md");
    args.reject_unused();
    return o;
  }
  static int load_inputs(Options&) { return 0; }  // every input is an option, checked by parse_options

  /// Every option that changes a result, as canonical strings: what merge compares and re-parses.
  static std::string settings_of(const Options& o) {
    std::string methods;
    for (const auto& m : o.methods) methods += (methods.empty() ? "" : ",") + m;
    std::vector<std::pair<std::string, std::string>> kv = {{"methods", methods},
                                                           {"trials", std::to_string(o.trials)},
                                                           {"episodes", std::to_string(o.episodes)},
                                                           {"block", std::to_string(o.block)},
                                                           {"seed", std::to_string(o.seed)}};
    for (auto& e : Task::extra_settings(o.extra)) kv.push_back(std::move(e));
    kv.insert(kv.end(), {{"demo-episodes", std::to_string(o.demo_episodes)},
                         {"jumpstart-episodes", std::to_string(o.jumpstart_episodes)},
                         {"phi-decay", exact_number(o.phi_decay)},
                         {"threshold-gp", exact_number(o.t_gp)},
                         {"threshold-nn", exact_number(o.t_nn)},
                         {"threshold-dt", exact_number(o.t_dt)}});
    for (auto& e : ex::reuse_settings(o.reuse)) kv.push_back(std::move(e));
    if (!o.teachers.empty()) {
      std::string t;
      for (const auto& n : o.teachers) t += (t.empty() ? "" : ",") + n;
      kv.emplace_back("teachers", t);
    }
    return settings_json(kv);
  }

  static auto context(const Options& o) { return Task::context(o.extra); }

  /// PPR as CHAT runs it: phi0 = PhiD = phi_decay per decision (or per episode: --phi-decay-per), the threshold,
  /// a0 (or the agent's own action below it: Task::LOW_CONFIDENCE, --low-confidence) and the Task's exploration.
  static PprParams<P, P> ppr_params(double phi_decay, double threshold, PhiDecay per = PhiDecay::per_step,
                                    LowConfidence low = Task::LOW_CONFIDENCE) {
    return {P::from_double(phi_decay), P::from_double(phi_decay), P::from_double(threshold), Task::DEFAULT_ACTION,
            Task::ppr_epsilon(), per, low};
  }
  /// DRoP for a drop-* method: its rule and update, beta (--drop-beta, else the learner's alpha), the Task's
  /// exploration, the bootstrap.
  static DropParams<typename MethodAgent<Task>::Unit> drop_params(const Options& o, const std::string& method) {
    using U = typename MethodAgent<Task>::Unit;
    const ex::DropMethod d = ex::drop_method(method);
    return {d.rule, d.update, o.reuse.drop_beta < 0 ? Task::default_params().alpha : U::from_double(o.reuse.drop_beta),
            convert<U>(Task::ppr_epsilon()), o.reuse.bootstrap, o.reuse.own,
            o.reuse.drop_explore < 0 ? convert<U>(Task::ppr_epsilon()) : U::from_double(o.reuse.drop_explore)};
  }

  template <class Ctx>
  static void run_job(const Options& o, const Ctx& ctx, Job& job) {
    const std::uint64_t seed = trial_seed(o, job.trial);
    const ex::DropMethod dm = ex::drop_method(job.method);
    const bool drop = dm.is_drop;
    Demonstration demo = Task::record(*ctx, seed, o.demo_episodes, job.demo_score);
    if (dm.more) demo = with_more_rows(o, *ctx, seed, demo.rows());
    Fitted fit = fit_method(drop ? o.reuse.drop_model : job.method, Task::fit_data(demo), Task::NUM_FEATURES,
                            o.t_gp, o.t_nn, o.t_dt);
    job.depth = fit.depth;
    job.accuracy = fit.accuracy;
    job.clusters = fit.clusters;
    auto env = std::make_unique<typename Task::Env>();
    Pcg32 rng(seed, 0x61676e74ULL);
    // --teachers: a drop-* method's priors are the teachers' models, each fit to its own demonstration.
    std::vector<std::unique_ptr<HostModel>> teacher_models;
    std::vector<const HostModel*> teachers;
    if (drop && !o.teachers.empty()) {
      for (const auto& t : o.teachers) {
        double mean = 0;
        const Demonstration d = Task::record_teacher(*ctx, t, seed, o.demo_episodes, mean);
        teacher_models.push_back(
            fit_method(o.reuse.drop_model, Task::fit_data(d), Task::NUM_FEATURES, o.t_gp, o.t_nn, o.t_dt).model);
        teachers.push_back(teacher_models.back().get());
      }
    }
    // -ask: the model sits behind a RefitModel, refitted between episodes with the pairs the demonstrator gave.
    using Ask = typename MethodAgent<Task>::Ask;
    std::unique_ptr<RefitModel> refit;
    std::unique_ptr<Ask> asker;
    if (dm.ask) {
      refit = std::make_unique<RefitModel>(std::move(fit.model));
      asker = std::make_unique<Ask>(ask_options(o.reuse.ask_budget, o.reuse.ask_fraction), *refit,
                                    fit.threshold, make_persona(*ctx, seed));
    }
    const HostModel* model = refit ? refit.get() : teachers.empty() ? fit.model.get() : teachers.front();
    MethodAgent<Task> agent(rng, ppr_params(o.phi_decay, fit.threshold, o.reuse.decay, o.reuse.low), job.method,
                            model, drop_params(o, job.method), teachers, asker.get(), o.reuse.drop_optimism);
    for (std::int64_t e = 0; e < o.episodes; ++e) {
      const double y = Task::performance(agent.episode(*env, *ctx, rng));
      job.curve.t.push_back(static_cast<double>(e));
      job.curve.y.push_back(y);
      if (asker && asker->refit_due()) {
        asker->drain_into(demo, static_cast<long long>(o.demo_episodes + asker->refits()));
        refit->replace(
            fit_method(o.reuse.drop_model, Task::fit_data(demo), Task::NUM_FEATURES, o.t_gp, o.t_nn, o.t_dt).model);
      }
    }
    job.model_decisions = agent.counts().model;
    if (asker) job.asked = asker->asked();
  }

  template <class Ctx>
  static typename AskTask<Task>::Persona make_persona(const Ctx& ctx, std::uint64_t seed) {
    if constexpr (has_persona<Task>::value) {
      return Task::make_persona(ctx, seed);
    } else {
      return {};
    }
  }
  /// -more: the trial's demonstration and the demonstrator's next episodes, cut to --ask-budget rows beyond
  /// the `base` rows of the demonstration itself (the recording is sequential: its first episodes are the same).
  template <class Ctx>
  static Demonstration with_more_rows(const Options& o, const Ctx& ctx, std::uint64_t seed, std::size_t base) {
    const std::size_t want = base + static_cast<std::size_t>(o.reuse.ask_budget);
    Demonstration d;
    for (std::int64_t extra = o.demo_episodes;; extra *= 2) {
      double mean = 0;
      d = Task::record(ctx, seed, o.demo_episodes + extra, mean);
      if (d.rows() >= want) break;
    }
    const std::size_t nf = d.x.size() / d.rows();
    d.x.resize(want * nf);
    d.action.resize(want);
    d.episode.resize(want);
    return d;
  }

  static Row row_of(const Options& o, const Job& j) {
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
    r.asked = static_cast<double>(j.asked);
    return r;
  }

  static void read_row(const json::Reader& r, const json::Value& v, Row& row) {
    row.js = r.number(v, "jumpstart");
    row.area = r.number(v, "area");
    row.last = r.number(v, "last");
    row.acc = r.number(v, "accuracy");
    row.depth = r.number(v, "depth");
    row.clusters = r.number(v, "clusters");
    row.decisions = r.number(v, "model_decisions");
    row.demo = r.number(v, std::string("demo_") + Task::PERF);
    row.asked = v.find("asked") != nullptr ? r.number(v, "asked") : 0;
  }

  static std::string raw_json(const std::vector<Row>& rows) {
    std::string s = "[";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      s += std::string(i ? ",\n  " : "\n  ") + "{\"trial\": " + std::to_string(r.trial) + ", \"method\": \"" +
           r.method + "\", \"jumpstart\": " + exact_number(r.js) + ", \"area\": " + exact_number(r.area) +
           ", \"last\": " + exact_number(r.last) + ", \"accuracy\": " + exact_number(r.acc) + ", \"depth\": " +
           exact_number(r.depth) + ", \"clusters\": " + exact_number(r.clusters) + ", \"model_decisions\": " +
           exact_number(r.decisions) + ", \"demo_" + Task::PERF + "\": " + exact_number(r.demo) +
           (r.asked > 0 ? ", \"asked\": " + exact_number(r.asked) : std::string()) + ", \"bins\": " +
           exact_array(r.bins) + "}";
    }
    return s + "]";
  }

  /// Tables, JSON, CSV and SVG from the rows (trial order, then method order), for a run or a merge.
  static MergeOutputs summarize(const Options& o, const std::vector<Row>& rows, double wall) {
    const std::size_t nbins = num_bins(o);
    const double width = static_cast<double>(o.block);
    const std::string perf = Task::PERF, unit = Task::UNIT;
    struct PerMethod {
      std::vector<double> js, area, last, acc, depth, clusters, decisions, demo, asked;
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
      p.asked.push_back(r.asked);
    }
    using ex::cell;
    using ex::nanmean;
    const bool have_np = pm.count("no-prior") != 0;
    const double np_js = have_np ? stats::mean(pm["no-prior"].js) : std::nan("");
    const bool have_hat = pm.count("hat1") != 0;
    const double demo_mean = nanmean(pm[o.methods.front()].demo);
    const std::int64_t ntrials = o.range.second - o.range.first;
    std::string json = std::string("{\"domain\": \"") + Task::NAME + "\", \"episodes\": " + std::to_string(o.episodes) +
                       ", \"block\": " + std::to_string(o.block) + Task::extra_json(o.extra) + ", \"trials\": [" +
                       std::to_string(o.range.first) + ", " + std::to_string(o.range.second) +
                       "], \"seed\": " + std::to_string(o.seed) + ", \"wall_s\": " + json_number(wall) +
                       ",\n \"demonstration\": {\"episodes\": " + std::to_string(o.demo_episodes) + ", \"mean_" +
                       perf + "\": " + json_number(demo_mean) + "},\n \"methods\": {";
    std::string table = "| method | jumpstart (" + unit + ") | p vs no-prior | p vs HAT | total reward (" + unit +
                        " x episodes) | p vs no-prior | p vs HAT | last block | accuracy | model decisions |\n"
                        "|---|---|---|---|---|---|---|---|---|---|\n";
    Plot plot{Task::plot_title(ntrials), "episode", perf + " (block mean)", {}};
    std::string csv = "method,trial,block_start_episode,mean_" + perf + "\n";
    std::string notes;  // after the table: what the -ask methods asked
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
              ",\n   \"initial_" + perf + "\": " + ex::stat_json(ex::stat_of(p.js), p.js) +
              ",\n   \"total_reward\": " + ex::stat_json(a, p.area) + ",\n   \"last_block_" + perf + "\": " +
              ex::stat_json(last, p.last) + ",\n   \"accuracy\": " + json_number(nanmean(p.acc)) +
              ", \"tree_depth\": " + json_number(nanmean(p.depth)) + ", \"clusters_per_action\": " +
              json_number(nanmean(p.clusters)) + ", \"model_decisions\": " + json_number(nanmean(p.decisions)) +
              (ex::drop_method(m).ask ? ", \"asked\": " + json_number(nanmean(p.asked)) : std::string()) +
              ",\n   \"curve\": {\"block_start_episode\": " + json_array(curve.bin_start) + ", \"mean\": " +
              json_array(curve.mean) + ", \"ci95\": " + json_array(curve.ci95) + "}}";
      first = false;
      table += "| " + m + " | " + cell(js.mean, "%+.0f") + " +- " + cell(js.ci95, "%.0f") + " | " +
               cell(js.p_no_prior, "%.2g") + " | " + cell(js.p_hat, "%.2g") + " | " + cell(a.mean, "%.0f") + " +- " +
               cell(a.ci95, "%.0f") + " | " + cell(a.p_no_prior, "%.2g") + " | " + cell(a.p_hat, "%.2g") + " | " +
               cell(last.mean, "%.0f") + " | " + cell(nanmean(p.acc) * 100, "%.1f %%") + " | " +
               cell(nanmean(p.decisions), "%.0f") + " |\n";
      if (ex::drop_method(m).ask) notes += "\n" + m + ": " + cell(nanmean(p.asked), "%.1f") + " pairs asked a trial (mean).\n";
    }
    json += "\n },\n \"trials_total\": " + std::to_string(o.trials) + ", \"settings\": " + settings_of(o) +
            ",\n \"raw\": " + raw_json(rows) + "}\n";
    MergeOutputs out;
    out.md = Task::head(o.extra, o.demo_episodes, demo_mean, ntrials, o.episodes, wall) + table + notes;
    out.json = json;
    out.csv = csv;
    out.svg = render_svg(plot);
    return out;
  }
};

}  // namespace chatrl::bench::runner
