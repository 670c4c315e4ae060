// SPDX-License-Identifier: MIT
// chat-bench: the paper's experiments and chatrl's own benchmarks, one subcommand per job:
//   chat-bench learn --domain mountain-car|keepaway|mario  learning curves (JSON with --json)
//   chat-bench eval  --domain keepaway|mario ...           benchmark policies
//   chat-bench demo                                        the README's main job
// Errors in arguments print one line and exit with 2.
#include "commands.hpp"

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

namespace {

using chatrl::bench::Args;

struct Command {
  const char* verb;
  const char* domain;  // nullptr: no --domain
  const char* summary;
  std::set<std::string> flags;
  int (*run)(const Args&);
};

int demo(const Args& args) { return chatrl::bench::mountain_car_learn(args); }

const Command COMMANDS[] = {
    {"demo", nullptr, "Mountain Car: fixed-point and float SARSA learning table (the README's main job)", {"json"},
     demo},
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
