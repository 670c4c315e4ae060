// SPDX-License-Identifier: MIT
// mountain_car_commands.cpp: `chat-bench learn --domain mountain-car` (and `chat-bench demo`): Sutton &
// Barto's SARSA over 8 tilings of 8x8 on Mountain Car, trials in parallel, for the fixed-point agent (Q8.24
// state, Q16.16 weights) and the double reference; prints steps per episode by block and the totals.
#include "commands.hpp"
#include "io.hpp"
#include "report.hpp"
#include "runner.hpp"
#include "stats.hpp"
#include "svg.hpp"

#include "chatrl/domains/mountain_car/spec.hpp"
#include "chatrl/host/real.hpp"

#include <algorithm>
#include <climits>
#include <memory>
#include <cstdio>
#include <string>
#include <vector>

namespace chatrl::bench {
namespace {

namespace mc = chatrl::domains::mountain_car;

struct Options {
  std::int64_t episodes, trials, block, threads;
  std::uint64_t seed;
  double alpha, lambda, epsilon;
  std::string scalar;  ///< fixed, float or both
  bool json;
  std::string csv_path, svg_path;
};

/// One trial: steps per episode. Trial t draws from Pcg32(seed, t), so trials are independent streams.
template <class S, class W>
std::vector<double> run_trial(const Options& o, std::int64_t trial) {
  using Agent = mc::Agent<W>;
  using Unit = typename Agent::Unit;
  auto params = mc::default_params<W>();
  params.alpha = Unit::from_double(o.alpha);
  params.lambda = Unit::from_double(o.lambda);
  Pcg32 rng(o.seed, static_cast<std::uint64_t>(trial));
  // 70 KB: not on a thread's stack
  auto agent = std::make_unique<Agent>(params, EpsilonGreedy<Unit>(Unit::from_double(o.epsilon)), rng);
  mc::MountainCar<S> car;
  std::vector<double> steps;
  for (std::int64_t e = 0; e < o.episodes; ++e) {
    car.reset(rng);
    steps.push_back(run_episode(car, *agent, mc::MAX_EPISODE_STEPS).decisions);
  }
  return steps;
}

/// Mean over trials of the mean steps in each block of episodes.
std::vector<double> block_means(const std::vector<std::vector<double>>& curves, std::int64_t block) {
  std::vector<double> out;
  const std::size_t n = curves.empty() ? 0 : curves[0].size();
  for (std::size_t b = 0; b < n; b += static_cast<std::size_t>(block)) {
    double sum = 0;
    std::size_t count = 0;
    for (const auto& c : curves)
      for (std::size_t e = b; e < n && e < b + static_cast<std::size_t>(block); ++e, ++count) sum += c[e];
    out.push_back(count ? sum / static_cast<double>(count) : 0.0);
  }
  return out;
}

double total_steps(const std::vector<std::vector<double>>& curves) {
  double sum = 0;
  for (const auto& c : curves)
    for (double s : c) sum += s;
  return curves.empty() ? 0.0 : sum / static_cast<double>(curves.size());
}

std::string curves_json(const std::vector<std::vector<double>>& curves) {
  std::string s = "[";
  for (std::size_t i = 0; i < curves.size(); ++i) s += (i ? ", " : "") + json_array(curves[i]);
  return s + "]";
}

/// `chat-bench learn --domain mountain-car` for the runner: one job per (scalar, trial), the fixed trials first;
/// trial t draws from Pcg32(seed, t) on either scalar.
struct MountainCarLearn {
  using Options = bench::Options;
  struct Trial {
    bool fixed = true;
    std::vector<double> steps;
  };
  static const char* help() {
    return
        "usage: chat-bench learn --domain mountain-car [--episodes N=300] [--trials K=10] [--seed S=1]\n"
        "         [--scalar fixed|float|both=both] [--block B=25] [--alpha A=0.5] [--lambda L=0]\n"
        "         [--epsilon E=0] [--threads T=2] [--json] [--csv FILE] [--svg FILE]\n"
        "SARSA over 8 tilings of 8x8 (Sutton & Barto Fig. 10.2); alpha is divided by the 8 active tiles.\n";
  }
  static Options parse(const Args& args) {
    Options o{};
    o.episodes = args.integer("episodes", 300, 1, 1000000);
    o.trials = args.integer("trials", 10, 1, 100000);
    o.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, INT64_MAX));
    o.block = args.integer("block", 25, 1, 1000000);
    o.threads = args.integer("threads", 2, 1, 256);
    o.alpha = args.real("alpha", 0.5, 0.0, 1.99);
    o.lambda = args.real("lambda", 0.0, 0.0, 1.0);
    o.epsilon = args.real("epsilon", 0.0, 0.0, 1.0);
    o.scalar = args.choice("scalar", "both", {"fixed", "float", "both"});
    o.json = args.flag("json");
    o.csv_path = args.output("csv");
    o.svg_path = args.output("svg");
    args.reject_unused();
    return o;
  }
  static std::int64_t scalars(const Options& o) { return o.scalar == "both" ? 2 : 1; }
  static std::int64_t jobs(const Options& o) { return o.trials * scalars(o); }
  static std::int64_t threads(const Options& o) { return o.threads; }
  static std::string progress_label(const Options& o) { return "mountain-car " + o.scalar + " episodes"; }
  static std::size_t units(const Options& o) { return static_cast<std::size_t>(jobs(o) * o.episodes); }
  static Trial run_trial(const Options& o, std::int64_t job, runner::Counter& done) {
    Trial t;
    t.fixed = o.scalar != "float" && job < o.trials;
    const std::int64_t trial = job % o.trials;
    t.steps = t.fixed ? bench::run_trial<Fixed<std::int32_t, 24>, Q16_16>(o, trial)
                      : bench::run_trial<RealD, RealD>(o, trial);
    done += o.episodes;
    return t;
  }

  static int report(const Options& o, const std::vector<Trial>& trials, double) {
    std::vector<std::vector<double>> fixed, real;
    for (const Trial& t : trials) (t.fixed ? fixed : real).push_back(t.steps);
    const auto fb = block_means(fixed, o.block), rb = block_means(real, o.block);
    const double ft = total_steps(fixed), rt = total_steps(real);
    OutputFiles files;  // the CSV and the SVG: both published, or neither
    if (!o.csv_path.empty()) {
      std::string csv = "scalar,trial,episode,steps\n";
      for (const auto* curves : {&fixed, &real})
        for (std::size_t t = 0; t < curves->size(); ++t)
          for (std::size_t e = 0; e < (*curves)[t].size(); ++e)
            csv += std::string(curves == &fixed ? "fixed" : "float") + "," + std::to_string(t) + "," +
                   std::to_string(e + 1) + "," + json_number((*curves)[t][e]) + "\n";
      files.add(o.csv_path, csv);
    }
    if (!o.svg_path.empty()) {
      Plot plot{"Mountain Car: SARSA, 8 tilings of 8x8 (mean of " + std::to_string(o.trials) + " trials, 95 % CI)",
                "episode (block of " + std::to_string(o.block) + ")", "steps per episode", {}};
      for (const auto* curves : {&fixed, &real}) {
        if (curves->empty()) continue;
        Series s{curves == &fixed ? "fixed (Q16.16)" : "float (double)", {}, {}, {}, {}};
        const std::size_t n = (*curves)[0].size();
        for (std::size_t b = 0; b < n; b += static_cast<std::size_t>(o.block)) {
          std::vector<double> per_trial;
          for (const auto& c : *curves) {
            double sum = 0;
            std::size_t k = 0;
            for (std::size_t e = b; e < n && e < b + static_cast<std::size_t>(o.block); ++e, ++k) sum += c[e];
            per_trial.push_back(sum / static_cast<double>(k));
          }
          const double m = stats::mean(per_trial), h = per_trial.size() > 1 ? stats::ci95_halfwidth(per_trial) : 0.0;
          s.x.push_back(static_cast<double>(b) + static_cast<double>(o.block) / 2);
          s.y.push_back(m);
          s.lo.push_back(m - h);
          s.hi.push_back(m + h);
        }
        plot.series.push_back(s);
      }
      files.add(o.svg_path, render_svg(plot));
    }
    files.commit();
    if (o.json) {
      std::printf("{\"domain\": \"mountain-car\", \"episodes\": %lld, \"trials\": %lld, \"seed\": %llu, \"block\": %lld,\n",
                  static_cast<long long>(o.episodes), static_cast<long long>(o.trials),
                  static_cast<unsigned long long>(o.seed), static_cast<long long>(o.block));
      std::printf(" \"fixed\": {\"total_steps\": %s, \"block_mean_steps\": %s, \"curves\": %s},\n",
                  json_number(ft).c_str(), json_array(fb).c_str(), curves_json(fixed).c_str());
      std::printf(" \"float\": {\"total_steps\": %s, \"block_mean_steps\": %s, \"curves\": %s}}\n",
                  json_number(rt).c_str(), json_array(rb).c_str(), curves_json(real).c_str());
      return 0;
    }
    std::printf("Mountain Car, SARSA, 8 tilings of 8x8, alpha %.3g/8, lambda %.3g, epsilon %.3g: mean steps per "
                "episode over %lld trials\n\n",
                o.alpha, o.lambda, o.epsilon, static_cast<long long>(o.trials));
    std::printf("| episodes | fixed (Q8.24 state, Q16.16 weights) | float (double) |\n|---|---|---|\n");
    const std::size_t rows = fb.size() > rb.size() ? fb.size() : rb.size();
    for (std::size_t i = 0; i < rows; ++i) {
      const auto first = static_cast<long long>(i) * o.block + 1;
      const long long last = std::min<long long>(first + o.block - 1, o.episodes);
      auto cell = [](const std::vector<double>& v, std::size_t k) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.1f", k < v.size() ? v[k] : 0.0);
        return k < v.size() ? std::string(buf) : std::string("-");
      };
      std::printf("| %lld-%lld | %s | %s |\n", first, last, cell(fb, i).c_str(), cell(rb, i).c_str());
    }
    std::printf("\ntotal steps per trial: fixed %.0f, float %.0f", ft, rt);
    if (ft > 0 && rt > 0) std::printf(" (fixed / float = %.4f)", ft / rt);
    std::printf("\n");
    return 0;
  }
};

}  // namespace

int mountain_car_learn(const Args& args) { return runner::learn<MountainCarLearn>(args); }

}  // namespace chatrl::bench
