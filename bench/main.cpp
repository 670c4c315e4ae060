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
#include <tuple>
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

/// Runs one chat-bench command line (the words after "chat-bench <verb>").
int run_words(int (*fn)(const Args&), std::vector<std::string> words) {
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  const Args inner(static_cast<int>(argv.size()), argv.data(), 2, {"help"});
  return fn(inner);
}

/// `chat-bench paper --out DIR [--quick]`: every experiment of the paper's sections 5 and 6 that chat-bench
/// runs, each writing DIR/<name>.md (its table), .json, .csv and .svg.
int paper(const Args& args) {
  if (args.flag("help")) {
    std::printf("usage: chat-bench paper --out DIR [--quick] [--threads T=2]\n"
                "Keepaway (section 6): the four Table 1 demonstrations x {no-prior, hat1, hat2, gphat} (Tables 2, 3,\n"
                "Figure 5), simple-response with dthat, nnhat and the threshold ensemble, and the ensemble against\n"
                "gphat@0.5 ... gphat@0.9 (Figure 6); Mario (section 5, Figure 1): no-prior, hat1, dthat, gphat,\n"
                "nnhat, ensemble; Mario Figures 2-4 (chat-bench figure).\n"
                "Full: 10 trials x 20 h / 3000 episodes; --quick: 2 trials x 1 h / 200 episodes, 5 Mario demonstration\n"
                "episodes, figures at 100 episodes (under a minute on 2 cores).\n");
    return 0;
  }
  const std::string out = args.str("out", "");
  const bool quick = args.flag("quick");
  const std::string threads = std::to_string(args.integer("threads", 2, 1, 256));
  args.reject_unused();
  if (out.empty()) throw chatrl::bench::UsageError("paper: --out DIR is required");
  const std::string trials = quick ? "2" : "10", hours = quick ? "1" : "20", episodes = quick ? "200" : "3000";
  const std::vector<std::pair<std::string, std::string>> sources = {
      {"simple-response", "no-prior,hat1,hat2,gphat,dthat,nnhat,ensemble"},
      {"complex-strategy", "no-prior,hat1,hat2,gphat"},
      {"novice", "no-prior,hat1,hat2,gphat"},
      {"learned-policy", "no-prior,hat1,hat2,gphat"}};
  // Figure 6: the threshold ensemble against each of its single GPHAT thresholds (simple-response).
  const std::vector<std::tuple<std::string, std::string, std::string>> runs = [&] {
    std::vector<std::tuple<std::string, std::string, std::string>> r;
    for (const auto& [source, methods] : sources) r.emplace_back("keepaway_" + source, source, methods);
    r.emplace_back("keepaway_figure6", "simple-response",
                   "no-prior,gphat@0.5,gphat@0.6,gphat@0.7,gphat@0.8,gphat@0.9,ensemble");
    return r;
  }();
  for (const auto& [file, source, methods] : runs) {
    std::string name = out + "/" + file;
    std::fprintf(stderr, "paper: keepaway %s -> %s.md\n", source.c_str(), name.c_str());
    run_words(chatrl::bench::keepaway_experiment,
              {"chat-bench", "experiment", "--methods", methods, "--source", source, "--trials", trials, "--hours",
               hours, "--threads", threads, "--json", name + ".json", "--csv", name + ".csv", "--svg", name + ".svg",
               "--md", name + ".md"});
  }
  const std::string name = out + "/mario";
  std::fprintf(stderr, "paper: mario -> %s.md\n", name.c_str());
  run_words(chatrl::bench::mario_experiment,
            {"chat-bench", "experiment", "--methods", "no-prior,hat1,dthat,gphat,nnhat,ensemble", "--trials", trials,
             "--episodes", episodes, "--block", quick ? "20" : "100", "--demo-episodes", quick ? "5" : "20",
             "--threads", threads, "--json", name + ".json", "--csv", name + ".csv", "--svg", name + ".svg", "--md",
             name + ".md"});
  // Figures 2-4 (section 5). Full: 10 trials; Figure 3 at 2000 episodes and three PhiD values (CPU: each value
  // is a learning run). --quick: 2 trials, 5 demonstration episodes (the model fits dominate), 100 episodes.
  const std::vector<std::pair<std::string, std::vector<std::string>>> figures = {
      {"2", quick ? std::vector<std::string>{"--episodes", "100", "--every", "50"}
                  : std::vector<std::string>{"--episodes", "3000", "--every", "500"}},
      {"3", quick ? std::vector<std::string>{"--episodes", "100", "--block", "20", "--phi-values", "0.9991,0.9999"}
                  : std::vector<std::string>{"--episodes", "2000", "--block", "100", "--phi-values",
                                             "0.9991,0.9995,0.9999"}},
      {"4", quick ? std::vector<std::string>{"--train-episodes", "100"}
                  : std::vector<std::string>{"--train-episodes", "3000"}}};
  for (const auto& [fig, extra] : figures) {
    const std::string fname = out + "/mario_figure" + fig;
    std::fprintf(stderr, "paper: mario figure %s -> %s.md\n", fig.c_str(), fname.c_str());
    std::vector<std::string> words = {"chat-bench", "figure", "--fig", fig, "--trials", trials, "--demo-episodes",
                                      quick ? "5" : "20", "--threads", threads, "--json", fname + ".json", "--csv",
                                      fname + ".csv", "--svg", fname + ".svg", "--md", fname + ".md"};
    words.insert(words.end(), extra.begin(), extra.end());
    run_words(chatrl::bench::mario_figure, words);
  }
  std::fprintf(stderr, "paper: done; tables in %s/*.md\n", out.c_str());
  return 0;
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
