// SPDX-License-Identifier: MIT
// commands.hpp: the chat-bench subcommands, one function per (subcommand, domain). Each returns the
// process exit code and throws UsageError for bad arguments; main dispatches on argv[1] and --domain.
#pragma once

#include "cli.hpp"
#include "runner.hpp"

#include <string>
#include <vector>

namespace chatrl::bench {

int mountain_car_learn(const Args& args);  // mountain_car_commands.cpp
int cartpole_learn(const Args& args);      // cartpole_commands.cpp
int cartpole_eval(const Args& args);       // cartpole_commands.cpp
int cartpole_experiment(const Args& args);  // cartpole_experiment.cpp
int keepaway_eval(const Args& args);       // keepaway_commands.cpp
int keepaway_learn(const Args& args);      // keepaway_commands.cpp
int keepaway_experiment(const Args& args);  // keepaway_experiment.cpp
int keepaway_compare(const Args& args);    // keepaway_compare.cpp
int keepaway_ks(const Args& args);         // keepaway_compare.cpp
int mario_eval(const Args& args);          // mario_commands.cpp
int mario_learn(const Args& args);         // mario_commands.cpp
int mario_experiment(const Args& args);    // mario_experiment.cpp
int mario_figure(const Args& args);        // mario_figures.cpp
int perf(const Args& args);                // perf_commands.cpp
int keepaway_soak(const Args& args);       // soak_commands.cpp
int merge(const Args& args);               // merge_commands.cpp

/// Each domain's runs of `chat-bench paper` (OUT/<file>.md, .json, .csv, .svg), full or --quick.
std::vector<runner::PaperRun> keepaway_paper_runs(const runner::PaperScale&, const std::string& out);  // keepaway_experiment.cpp
std::vector<runner::PaperRun> mario_paper_runs(const runner::PaperScale&, const std::string& out);     // mario_experiment.cpp
std::vector<runner::PaperRun> cartpole_paper_runs(const runner::PaperScale&, const std::string& out);  // cartpole_experiment.cpp

}  // namespace chatrl::bench
