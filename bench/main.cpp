// SPDX-License-Identifier: MIT
// chat-bench: the paper's experiments and chatrl's own benchmarks, one subcommand per job:
//   chat-bench learn --domain mountain-car|keepaway|mario  learning curves (JSON with --json)
//   chat-bench eval  --domain keepaway|mario ...           benchmark policies
//   chat-bench demo                                        the README's main job (CHAT on Keepaway)
// Errors in arguments print one line and exit with 2.
#include "commands.hpp"

#include <cstdio>
#include <cstring>
#include <exception>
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
  std::vector<std::string> words = {"chat-bench", "experiment", "--methods", "no-prior,hat2,gphat", "--source",
                                    "simple-response", "--trials", trials, "--hours", hours, "--svg", svg};
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  const Args inner(static_cast<int>(argv.size()), argv.data(), 2, {"help"});
  const int rc = chatrl::bench::keepaway_experiment(inner);
  if (rc == 0) std::printf("\nlearning curves: %s\n", svg.c_str());
  return rc;
}

const Command COMMANDS[] = {
    {"demo", nullptr, "CHAT on Keepaway: no-prior vs HAT vs GPHAT, jumpstart and total reward (the main job)", {},
     demo},
    {"perf", nullptr, "chatrl's host cost: sim speed, ns per decision and update, sizes", {"json"}, chatrl::bench::perf},
    {"learn", "mountain-car", "SARSA on Mountain Car: steps per episode, fixed vs float", {"json"},
     chatrl::bench::mountain_car_learn},
    {"eval", "keepaway", "Keepaway benchmark keeper policies (random, hold, hand)", {"json"},
     chatrl::bench::keepaway_eval},
    {"learn", "keepaway", "SMDP SARSA keepers on Keepaway 3v2: duration vs training hours", {"json"},
     chatrl::bench::keepaway_learn},
    {"experiment", "keepaway", "CHAT section 6: no-prior, HAT, GPHAT, NNHAT, DTHAT, ensemble on Keepaway", {},
     chatrl::bench::keepaway_experiment},
    {"eval", "mario", "Mario baseline policies (noop, random, forward-jumper)", {"json", "engine-speed"},
     chatrl::bench::mario_eval},
    {"experiment", "mario", "CHAT section 5: no-prior, HAT, GPHAT, NNHAT, DTHAT, ensemble on Mario", {},
     chatrl::bench::mario_experiment},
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
      Args args(argc, argv, 2, flags);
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
