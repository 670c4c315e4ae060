// SPDX-License-Identifier: MIT
// chat-bench: the paper's experiments and chatrl's own benchmarks, one subcommand per job:
//   chat-bench learn --domain mountain-car|keepaway|mario  learning curves (JSON with --json)
//   chat-bench eval  --domain keepaway|mario ...           benchmark policies
//   chat-bench demo                                        the README's main job (CHAT on Keepaway)
//   chat-bench experiment|merge|paper ...                  CHAT's experiments through the one runner (runner.hpp)
// Errors in arguments print one line and exit with 2.
#include "commands.hpp"

#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using chatrl::bench::Args;

struct Command {
  const char* verb;
  const char* domain;  // nullptr: no --domain
  const char* summary;
  std::set<std::string> flags;
  int (*run)(const Args&);
};

/// The README's main job: CHAT on Keepaway with host defaults, in about a minute on two cores. Records a
/// Simple-Response demonstration per trial, fits HAT (two one-vs-all J48s) and GPHAT, learns no-prior / HAT /
/// GPHAT for --hours simulated hours over --trials trials, prints the jumpstart and total-reward table and writes
/// the learning curves to --svg.
int demo(const Args& args) {
  if (args.flag("help")) {
    std::printf("usage: chat-bench demo [--trials K=5] [--hours H=5] [--svg FILE=chatrl-demo.svg]\n"
                "Same as: chat-bench experiment --domain keepaway --methods no-prior,hat2,gphat --source "
                "simple-response --trials K --hours H --svg FILE\n");
    return 0;
  }
  const std::string trials = std::to_string(args.integer("trials", 5, 1, 1000));
  const std::string hours = args.str("hours", "5");
  const std::string svg = args.str("svg", "chatrl-demo.svg");
  args.reject_unused();
  const int rc = chatrl::bench::runner::run_words(
      chatrl::bench::keepaway_experiment, {"chat-bench", "experiment", "--methods", "no-prior,hat2,gphat", "--source",
                                           "simple-response", "--trials", trials, "--hours", hours, "--svg", svg});
  if (rc == 0) std::printf("\nlearning curves: %s\n", svg.c_str());
  return rc;
}

/// `chat-bench paper --out DIR [--quick]`: every experiment of the paper's sections 5 and 6 that chat-bench
/// runs, and the same CHAT table on Cartpole, each writing DIR/<name>.md (its table), .json, .csv and .svg. Each
/// domain lists its runs (commands.hpp); the runner runs them in order.
int paper(const Args& args) {
  if (args.flag("help")) {
    std::printf("usage: chat-bench paper --out DIR [--quick] [--threads T=2]\n"
                "Keepaway (section 6): the four Table 1 demonstrations x {no-prior, hat1, hat2, gphat} (Tables 2, 3,\n"
                "Figure 5), simple-response with dthat, nnhat and the threshold ensemble, and the ensemble against\n"
                "gphat@0.5 ... gphat@0.9 (Figure 6); Mario (section 5, Figure 1): no-prior, hat1, dthat, gphat,\n"
                "nnhat, ensemble; Mario Figures 2-4 (chat-bench figure); Cartpole: no-prior, hat1, gphat, nnhat, dthat.\n"
                "Full: 10 trials x 20 h / 3000 episodes / 1000 episodes; --quick: 2 trials x 1 h / 200 episodes, 5\n"
                "Mario and 1 Cartpole demonstration episodes, figures at 100 episodes (a few minutes on 2 cores).\n");
    return 0;
  }
  const std::string out = args.str("out", "");
  chatrl::bench::runner::PaperScale scale;
  scale.quick = args.flag("quick");
  scale.threads = std::to_string(args.integer("threads", 2, 1, 256));
  args.reject_unused();
  if (out.empty()) throw chatrl::bench::UsageError("paper: --out DIR is required");
  if (std::error_code ec; !std::filesystem::is_directory(out, ec))
    throw chatrl::bench::UsageError(out + ": error: not a directory (paper writes into an existing --out DIR)");
  std::vector<chatrl::bench::runner::PaperRun> runs;
  for (auto domain_runs : {chatrl::bench::keepaway_paper_runs, chatrl::bench::mario_paper_runs,
                           chatrl::bench::cartpole_paper_runs}) {
    auto r = domain_runs(scale, out);
    runs.insert(runs.end(), r.begin(), r.end());
  }
  return chatrl::bench::runner::run_paper(runs, out);
}

const Command COMMANDS[] = {
    {"demo", nullptr, "CHAT on Keepaway: no-prior vs HAT vs GPHAT, jumpstart and total reward (the main job)", {},
     demo},
    {"paper", nullptr, "every experiment of the paper's sections 5 and 6 into --out DIR (--quick for CI)", {"quick"},
     paper},
    {"perf", nullptr, "chatrl's host cost: sim speed, ns per decision and update, sizes", {"json"}, chatrl::bench::perf},
    {"learn", "mountain-car", "SARSA on Mountain Car: steps per episode, fixed vs float", {"json"},
     chatrl::bench::mountain_car_learn},
    {"learn", "cartpole", "no-prior SARSA(lambda) on Cartpole: steps per episode block", {"json"},
     chatrl::bench::cartpole_learn},
    {"eval", "cartpole", "Cartpole scripted demonstrators (pd, mediocre): steps per episode", {"json"},
     chatrl::bench::cartpole_eval},
    {"experiment", "cartpole", "every CHAT method on Cartpole through the one runner (the worked example)", {},
     chatrl::bench::cartpole_experiment},
    {"eval", "keepaway", "Keepaway benchmark keeper policies (random, hold, hand)", {"json"},
     chatrl::bench::keepaway_eval},
    {"learn", "keepaway", "SMDP SARSA keepers on Keepaway 3v2: duration vs training hours", {"json"},
     chatrl::bench::keepaway_learn},
    {"experiment", "keepaway", "CHAT section 6: no-prior, HAT, GPHAT, NNHAT, DTHAT, ensemble on Keepaway", {},
     chatrl::bench::keepaway_experiment},
    {"compare", "keepaway", "chatrl's Keepaway beside the real soccer server's logs (--real DIR)", {},
     chatrl::bench::keepaway_compare},
    {"ks", "keepaway", "two sets of episode logs (.kwy): pooled durations, KS D and p (does a build move them?)", {},
     chatrl::bench::keepaway_ks},
    {"eval", "mario", "Mario baseline policies (noop, random, forward-jumper)", {"json", "engine-speed"},
     chatrl::bench::mario_eval},
    {"experiment", "mario", "CHAT section 5: no-prior, HAT, GPHAT, NNHAT, DTHAT, ensemble on Mario", {},
     chatrl::bench::mario_experiment},
    {"merge", nullptr, "combine experiment JSON slices (--trial-range runs) into one run's outputs", {},
     chatrl::bench::merge},
    {"soak", "keepaway", "long fixed-point learning run: weight saturation, Q bound, duration drift", {},
     chatrl::bench::keepaway_soak},
    {"figure", "mario", "CHAT section 5, Figures 2-4: validation with/without prior, PhiD sweep, consistency", {},
     chatrl::bench::mario_figure},
    {"learn", "mario", "Q-learning Mario on the 27-feature state: score per episode block", {"json"},
     chatrl::bench::mario_learn},
};

void usage(std::FILE* out) {
  std::fprintf(out, "usage: chat-bench <command> [--domain D] [options]\n\ncommands:\n");
  for (const auto& c : COMMANDS)
    std::fprintf(out, "  %-10s %-13s %s\n", c.verb, c.domain ? c.domain : "", c.summary);
  std::fprintf(out, "\n`chat-bench <command> --domain D --help` lists a command's options.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  try {
    const std::string verb = argv[1];
    std::string domain;
    for (int i = 2; i + 1 < argc; ++i)
      if (std::strcmp(argv[i], "--domain") == 0) domain = argv[i + 1];
    for (const auto& c : COMMANDS) {
      if (verb != c.verb) continue;
      if (c.domain != nullptr && domain != c.domain) continue;
      auto flags = c.flags;
      flags.insert("help");
      Args args(argc, argv, 2, flags, verb == "merge");  // merge takes its slice files as words
      if (c.domain != nullptr) (void)args.str("domain", "");
      return c.run(args);
    }
    std::fprintf(stderr, "chat-bench: error: no command '%s'%s%s (see chat-bench --help)\n", verb.c_str(),
                 domain.empty() ? "" : " for domain ", domain.c_str());
    return 2;
  } catch (const chatrl::bench::UsageError& e) {
    std::fprintf(stderr, "chat-bench: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "chat-bench: error: %s\n", e.what());
    return 1;
  }
}
