// SPDX-License-Identifier: MIT
// cartpole_commands.cpp: `chat-bench learn --domain cartpole` (the no-prior chatrl::Agent of
// domains/cartpole/spec.hpp, SARSA(lambda) over a 16-tiling CMAC, trials in parallel; steps per episode by
// block, JSON, CSV and SVG) and `chat-bench eval --domain cartpole` (the scripted demonstrators' episode
// lengths). Trial t of --seed S draws everything (resets, exploration) from Pcg32(S + t, cartpole::STREAM), so
// `--seed 1 --trials 10` runs seeds 1-10 and any trial can be re-run alone with --seed S+t --trials 1.
#include "commands.hpp"
#include "io.hpp"
#include "report.hpp"
#include "runner.hpp"
#include "stats.hpp"
#include "svg.hpp"

#include "chatrl/domains/cartpole/demonstrators.hpp"
#include "chatrl/domains/cartpole/spec.hpp"
#include "chatrl/episode.hpp"
#include "chatrl/host/real.hpp"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace chatrl::bench {
namespace {

namespace cp = chatrl::domains::cartpole;

struct LearnOptions {
  std::int64_t episodes, trials, block, threads;
  std::uint64_t seed;
  double alpha, lambda, gamma, epsilon;
  bool fixed;
  bool json;
  std::string csv_path, svg_path;
};

struct Trial {
  std::vector<double> steps;   ///< per episode
  std::uint32_t checksum = 0;  ///< FNV-1a of the final weights (fixed only)
  std::uint32_t evictions = 0; ///< trace-list evictions at the end (0: TRACE_CAPACITY sufficed)
};

/// One trial of the no-prior agent: S is the cart's scalar, W the weights'.
template <class S, class W>
Trial run_trial(const LearnOptions& o, std::int64_t trial, runner::Counter& episodes_done) {
  using Unit = unit_t<W>;
  auto params = cp::default_params<W>();
  params.alpha = Unit::from_double(o.alpha);
  params.lambda = Unit::from_double(o.lambda);
  params.gamma = Unit::from_double(o.gamma);
  Pcg32 rng(o.seed + static_cast<std::uint64_t>(trial), cp::STREAM);
  // 53 KB (fixed) to 100 KB (double): on the heap, not a thread's stack.
  auto agent = std::make_unique<cp::Agent<W>>(params, EpsilonGreedy<Unit>(Unit::from_double(o.epsilon)), rng);
  cp::CartPole<S> env;
  Trial out;
  out.steps.reserve(static_cast<std::size_t>(o.episodes));
  for (std::int64_t e = 0; e < o.episodes; ++e) {
    env.reset(rng);
    chatrl::run_episode(env, *agent, cp::MAX_EPISODE_STEPS);
    out.steps.push_back(static_cast<double>(env.steps()));
    ++episodes_done;
  }
  if constexpr (is_fixed_v<W>) out.checksum = agent->checksum();
  out.evictions = agent->learner().traces().evictions();
  return out;
}

std::string matrix_json(const std::vector<std::vector<double>>& rows) {
  std::string s = "[";
  for (std::size_t i = 0; i < rows.size(); ++i) s += (i ? ",\n   " : "") + json_array(rows[i]);
  return s + "]";
}

/// `chat-bench learn --domain cartpole` for the runner: trial t of --seed S is Pcg32(S + t, cartpole::STREAM).
struct CartpoleLearn {
  using Options = LearnOptions;
  using Trial = bench::Trial;
  static const char* help() {
    return
        "usage: chat-bench learn --domain cartpole [--method no-prior] [--episodes N=1000] [--trials K=10]\n"
        "         [--seed S=1] [--block B=100] [--scalar fixed|double=fixed] [--alpha A=0.5] [--lambda L=0.8]\n"
        "         [--gamma G=0.99] [--epsilon E=0.05] [--threads T=2] [--json] [--csv FILE] [--svg FILE]\n"
        "No-prior SARSA(lambda) over 16 tilings (domains/cartpole/spec.hpp); alpha is divided by the 16 active\n"
        "tiles. Trial t uses seed S+t. --json prints curve (per trial, mean steps per block) and\n"
        "mean_steps_last_block (mean over trials of the last block's mean).\n";
  }
  static Options parse(const Args& args) {
    LearnOptions o{};
    (void)args.choice("method", "no-prior", {"no-prior"});
    o.episodes = args.integer("episodes", 1000, 1, 10000000);
    o.trials = args.integer("trials", 10, 1, 100000);
    o.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, INT64_MAX / 2));
    o.block = args.integer("block", 100, 1, 10000000);
    o.threads = args.integer("threads", 2, 1, 256);
    o.alpha = args.real("alpha", 0.5, 0.0, 1.99);
    o.lambda = args.real("lambda", 0.8, 0.0, 1.0);
    o.gamma = args.real("gamma", 0.99, 0.0, 1.0);
    o.epsilon = args.real("epsilon", 0.05, 0.0, 1.0);
    o.fixed = args.choice("scalar", "fixed", {"fixed", "double"}) == "fixed";
    o.json = args.flag("json");
    o.csv_path = args.output("csv");
    o.svg_path = args.output("svg");
    args.reject_unused();
    return o;
  }
  static std::int64_t jobs(const Options& o) { return o.trials; }
  static std::int64_t threads(const Options& o) { return o.threads; }
  static std::string progress_label(const Options& o) {
    return std::string("cartpole ") + (o.fixed ? "fixed" : "double") + " episodes";
  }
  static std::size_t units(const Options& o) { return static_cast<std::size_t>(o.trials * o.episodes); }
  static Trial run_trial(const Options& o, std::int64_t t, runner::Counter& done) {
    return o.fixed ? bench::run_trial<cp::State, Q16_16>(o, t, done) : bench::run_trial<RealD, RealD>(o, t, done);
  }

  static int report(const Options& o, const std::vector<Trial>& trials, double wall_s) {
    std::vector<std::vector<double>> curve;  // [trial][block]
    for (const auto& t : trials) curve.push_back(runner::block_means(t.steps, o.block));
    const std::size_t num_blocks = curve.empty() ? 0 : curve[0].size();
    std::vector<double> block_mean(num_blocks), block_ci(num_blocks), last_block;
    for (std::size_t b = 0; b < num_blocks; ++b) {
      std::vector<double> per_trial;
      for (const auto& c : curve) per_trial.push_back(c[b]);
      block_mean[b] = stats::mean(per_trial);
      block_ci[b] = per_trial.size() > 1 ? stats::ci95_halfwidth(per_trial) : 0.0;
      if (b + 1 == num_blocks) last_block = per_trial;
    }
    const double last_mean = stats::mean(last_block);
    const char* format = o.fixed ? "Q8.24 state, Q16.16 weights" : "double";
    const std::size_t agent_bytes = o.fixed ? sizeof(cp::Agent<Q16_16>) : sizeof(cp::Agent<RealD>);
    constexpr std::size_t table_weights = cp::NUM_ACTIONS * cp::CmacSpec::MEMORY;

    OutputFiles files;  // the CSV and the SVG: both published, or neither
    if (!o.csv_path.empty()) {
      std::string csv = "trial,seed,episode,steps\n";
      for (std::size_t t = 0; t < trials.size(); ++t)
        for (std::size_t e = 0; e < trials[t].steps.size(); ++e)
          csv += std::to_string(t) + "," + std::to_string(o.seed + t) + "," + std::to_string(e + 1) + "," +
                 json_number(trials[t].steps[e]) + "\n";
      files.add(o.csv_path, csv);
    }
    if (!o.svg_path.empty()) {
      Plot plot{"Cartpole: no-prior SARSA(lambda), 16 tilings (" + std::string(format) + "; mean of " +
                    std::to_string(o.trials) + " trials, 95 % CI)",
                "episode", "steps per episode (mean of a block of " + std::to_string(o.block) + ")", {}};
      Series s{"no-prior", {}, {}, {}, {}};
      for (std::size_t b = 0; b < num_blocks; ++b) {
        const double first = static_cast<double>(b) * static_cast<double>(o.block);
        const double last = std::min(first + static_cast<double>(o.block), static_cast<double>(o.episodes));
        s.x.push_back((first + 1 + last) / 2);
        s.y.push_back(block_mean[b]);
        s.lo.push_back(block_mean[b] - block_ci[b]);
        s.hi.push_back(block_mean[b] + block_ci[b]);
      }
      plot.series.push_back(s);
      Series target{"target 475 (episodes 901-1,000)", {1, static_cast<double>(o.episodes)}, {475, 475}, {}, {}};
      plot.series.push_back(target);
      files.add(o.svg_path, render_svg(plot));
    }
    files.commit();
    if (o.json) {
      std::vector<double> checksums, evictions;
      for (const auto& t : trials) {
        checksums.push_back(static_cast<double>(t.checksum));
        evictions.push_back(static_cast<double>(t.evictions));
      }
      std::printf("{\"domain\": \"cartpole\", \"method\": \"no-prior\", \"scalar\": \"%s\", \"format\": \"%s\",\n",
                  o.fixed ? "fixed" : "double", format);
      std::printf(" \"episodes\": %lld, \"trials\": %lld, \"seed\": %llu, \"seeds\": \"%llu-%llu\", \"block\": %lld,\n",
                  static_cast<long long>(o.episodes), static_cast<long long>(o.trials),
                  static_cast<unsigned long long>(o.seed), static_cast<unsigned long long>(o.seed),
                  static_cast<unsigned long long>(o.seed + static_cast<std::uint64_t>(o.trials) - 1),
                  static_cast<long long>(o.block));
      std::printf(" \"params\": {\"alpha\": %s, \"lambda\": %s, \"gamma\": %s, \"epsilon\": %s, \"tilings\": %zu, "
                  "\"memory_per_action\": %zu},\n",
                  json_number(o.alpha).c_str(), json_number(o.lambda).c_str(), json_number(o.gamma).c_str(),
                  json_number(o.epsilon).c_str(), cp::CmacSpec::NUM_TILINGS, cp::CmacSpec::MEMORY);
      std::printf(" \"table_weights\": %zu, \"agent_bytes\": %zu,\n", table_weights, agent_bytes);
      std::printf(" \"block_mean_steps\": %s,\n \"block_ci95\": %s,\n", json_array(block_mean).c_str(),
                  json_array(block_ci).c_str());
      std::printf(" \"mean_steps_last_block\": %s, \"last_block_per_trial\": %s,\n", json_number(last_mean).c_str(),
                  json_array(last_block).c_str());
      if (o.fixed) std::printf(" \"checksums\": %s,\n", json_array(checksums).c_str());
      std::printf(" \"trace_evictions\": %s, \"seconds\": %s,\n", json_array(evictions).c_str(),
                  json_number(wall_s).c_str());
      std::printf(" \"curve\": %s}\n", matrix_json(curve).c_str());
      return 0;
    }
    std::printf("Cartpole, no-prior SARSA(lambda), 16 tilings x %zu weights x %zu actions (%s), alpha %.3g/16, "
                "lambda %.3g, gamma %.3g, epsilon %.3g; seeds %llu-%llu; mean steps per episode\n\n",
                cp::CmacSpec::MEMORY, cp::NUM_ACTIONS, format, o.alpha, o.lambda, o.gamma, o.epsilon,
                static_cast<unsigned long long>(o.seed),
                static_cast<unsigned long long>(o.seed + static_cast<std::uint64_t>(o.trials) - 1));
    std::printf("| episodes | mean steps | 95 %% CI |\n|---|---|---|\n");
    for (std::size_t b = 0; b < num_blocks; ++b) {
      const long long first = static_cast<long long>(b) * o.block + 1;
      const long long last = std::min<long long>(first + o.block - 1, o.episodes);
      std::printf("| %lld-%lld | %.1f | %.1f |\n", first, last, block_mean[b], block_ci[b]);
    }
    std::printf("\nlast block, per trial:");
    for (double v : last_block) std::printf(" %.1f", v);
    std::printf("\nmean over trials of the last block: %.1f; %.1f s; agent %zu B\n", last_mean, wall_s, agent_bytes);
    return 0;
  }
};

/// `chat-bench eval --domain cartpole`: a scripted demonstrator's episode lengths; resets and slips draw from
/// Pcg32(S, cartpole::STREAM).
struct CartpoleEval {
  struct Options {
    std::string policy;
    std::int64_t episodes;
    std::uint64_t seed;
    bool fixed, json;
  };
  using Result = std::vector<double>;  ///< steps per episode
  static const char* help() {
    return "usage: chat-bench eval --domain cartpole --policy pd|mediocre [--episodes N=100] [--seed S=1]\n"
           "         [--scalar fixed|double=fixed] [--json]\n"
           "Episode lengths (steps, at most 500) of a scripted demonstrator (domains/cartpole/demonstrators.hpp);\n"
           "resets and slips draw from Pcg32(S, cartpole::STREAM).\n";
  }
  static Options parse(const Args& args) {
    Options o;
    o.policy = args.choice("policy", "pd", {"pd", "mediocre"});
    o.episodes = args.integer("episodes", 100, 1, 100000000);
    o.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, INT64_MAX));
    o.fixed = args.choice("scalar", "fixed", {"fixed", "double"}) == "fixed";
    o.json = args.flag("json");
    args.reject_unused();
    return o;
  }
  template <class S>
  static Result play(const Options& o) {
    const cp::LinearController<S> controller(o.policy == "pd" ? cp::Demonstrator::pd : cp::Demonstrator::mediocre);
    cp::CartPole<S> env;
    Pcg32 rng(o.seed, cp::STREAM);
    Result steps;
    for (std::int64_t e = 0; e < o.episodes; ++e)
      steps.push_back(static_cast<double>(cp::run_controller_episode(env, controller, rng)));
    return steps;
  }
  static Result run(const Options& o) { return o.fixed ? play<cp::State>(o) : play<RealD>(o); }
  static int report(const Options& o, const Result& steps, double seconds) {
    const char* scalar = o.fixed ? "fixed" : "double";
    const Summary s = summarize(steps);
    const auto full =
        static_cast<double>(std::count(steps.begin(), steps.end(), static_cast<double>(cp::MAX_EPISODE_STEPS)));
    const double lo = *std::min_element(steps.begin(), steps.end()), hi = *std::max_element(steps.begin(), steps.end());
    if (o.json) {
      std::printf("{\"domain\": \"cartpole\", \"policy\": \"%s\", \"scalar\": \"%s\", \"episodes\": %lld, \"seed\": %llu,\n"
                  " \"mean_steps\": %s, \"std_steps\": %s, \"min_steps\": %s, \"max_steps\": %s, \"full_episodes\": %s,"
                  " \"seconds\": %s}\n",
                  o.policy.c_str(), scalar, static_cast<long long>(o.episodes), static_cast<unsigned long long>(o.seed),
                  json_number(s.mean).c_str(), json_number(s.std).c_str(), json_number(lo).c_str(),
                  json_number(hi).c_str(), json_number(full).c_str(), json_number(seconds).c_str());
      return 0;
    }
    std::printf("Cartpole %s demonstrator (%s), %lld episodes from seed %llu: mean %.1f steps (sd %.1f, min %.0f, "
                "max %.0f), %.0f of %lld balanced all %u steps\n",
                o.policy.c_str(), scalar, static_cast<long long>(o.episodes), static_cast<unsigned long long>(o.seed),
                s.mean, s.std, lo, hi, full, static_cast<long long>(o.episodes), cp::MAX_EPISODE_STEPS);
    return 0;
  }
};

}  // namespace

int cartpole_learn(const Args& args) { return runner::learn<CartpoleLearn>(args); }

int cartpole_eval(const Args& args) { return runner::eval<CartpoleEval>(args); }

}  // namespace chatrl::bench
