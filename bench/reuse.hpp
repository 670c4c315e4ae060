// SPDX-License-Identifier: MIT
// reuse.hpp: how an experiment reuses a prior beyond its method (host only): the DRoP methods' rule and update
// (drop-hard, drop-soft, -dcu), CHAT's PPR reading (the ablation of issue 19) and DRoP's options, shared by every
// domain's experiment.
#pragma once

#include "cli.hpp"
#include "merge.hpp"

#include "chatrl/drop.hpp"
#include "chatrl/ppr.hpp"

#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace chatrl::bench::experiment {

/// A DRoP method (drop.hpp): drop-hard / drop-soft with the raw-reward update, -dcu for the confidence-weighted
/// one. Its prior is the --drop-model fit of the trial's demonstration. A final -ask asks the demonstrator during
/// learning (asking.hpp, --ask-budget pairs at most); -more instead records the same number of extra pairs up
/// front (the demonstrator's next episodes, cut to --ask-budget rows), the comparison issue 19 asks for.
struct DropMethod {
  bool is_drop = false;
  DropRule rule = DropRule::hard;
  DropUpdate update = DropUpdate::raw;
  bool ask = false, more = false;
};
inline DropMethod drop_method(std::string m) {
  DropMethod d;
  if (m.rfind("drop-", 0) != 0) return d;
  d.is_drop = true;
  auto ends = [&m](const char* tail) {
    const std::string t = tail;
    return m.size() > t.size() && m.compare(m.size() - t.size(), t.size(), t) == 0;
  };
  if (ends("-ask")) d.ask = true, m.resize(m.size() - 4);
  if (ends("-more")) d.more = true, m.resize(m.size() - 5);
  d.rule = m.rfind("drop-soft", 0) == 0 ? DropRule::soft : DropRule::hard;
  d.update = ends("-dcu") ? DropUpdate::confidence_weighted : DropUpdate::raw;
  return d;
}

/// How a prior is reused, beyond the method: CHAT's PPR reading (phi decayed per decision or per episode; below
/// the threshold a0 or the agent's own action: the ablation of issue 19) and DRoP's model, step size and
/// bootstrap. Each is a command-line option; a setting left at its default is not written to "settings", so runs
/// made before these options existed merge with runs made after.
struct ReuseOptions {
  PhiDecay decay = PhiDecay::per_step;
  LowConfidence low = LowConfidence::default_action;  ///< the domain's default (Cartpole: own_policy)
  LowConfidence low_default = LowConfidence::default_action;
  std::string drop_model = "gphat";
  std::string drop_model_default = "gphat";  ///< the domain's (chosen on held-out seeds)
  double drop_beta = -1;     ///< < 0: the learner's alpha
  double drop_explore = -1;  ///< < 0: the learner's epsilon
  DropBootstrap bootstrap = DropBootstrap::same_source;
  DropOwn own = DropOwn::learned;
  double drop_optimism = 0;  ///< > 0: every confidence starts there (drop_optimistic_start), in reward units
  std::int64_t ask_budget = 500;  ///< -ask / -more methods: demonstration pairs asked for (or recorded up front)
  double ask_fraction = 0.9;      ///< -ask: "no source trusted": max_k C_k(s) <= this x the run's largest (seed 101)
};

inline ReuseOptions parse_reuse(const Args& args, LowConfidence low_default, const std::string& model_default) {
  ReuseOptions r;
  r.low_default = low_default;
  r.drop_model_default = model_default;
  r.decay = args.choice("phi-decay-per", "step", {"step", "episode"}) == "episode" ? PhiDecay::per_episode
                                                                                  : PhiDecay::per_step;
  const char* low = low_default == LowConfidence::own_policy ? "own" : "a0";
  r.low = args.choice("low-confidence", low, {"a0", "own"}) == "own" ? LowConfidence::own_policy
                                                                     : LowConfidence::default_action;
  r.drop_model = args.choice("drop-model", model_default, {"gphat", "nnhat", "dthat", "hat1"});
  r.drop_beta = args.real("drop-beta", -1, -1, 1);
  r.drop_explore = args.real("drop-explore", -1, -1, 1);
  r.bootstrap = args.choice("drop-bootstrap", "same", {"best", "same"}) == "best" ? DropBootstrap::best_source
                                                                                 : DropBootstrap::same_source;
  r.own = args.choice("drop-own", "learned", {"learned", "q"}) == "q" ? DropOwn::q_value : DropOwn::learned;
  r.drop_optimism = args.real("drop-optimism", 0, 0, 30000);
  r.ask_budget = args.integer("ask-budget", 500, 1, 100000000);
  r.ask_fraction = args.real("ask-fraction", 0.9, 0, 1);
  return r;
}

/// --teachers A,B[,C]: the drop-* methods' priors, each known to is_teacher; `known` lists them for the message.
template <class IsTeacher>
std::vector<std::string> parse_teachers(const std::string& list, IsTeacher is_teacher, const std::string& domain,
                                        const std::string& known, std::size_t max_teachers) {
  std::vector<std::string> out;
  if (list.empty()) return out;
  std::stringstream ss(list);
  for (std::string t; std::getline(ss, t, ',');) {
    if (!is_teacher(t)) throw UsageError("--teachers: unknown teacher '" + t + "' (" + domain + ": " + known + ")");
    out.push_back(t);
  }
  if (out.empty() || out.size() > max_teachers)
    throw UsageError("--teachers: 1 to " + std::to_string(max_teachers) + " teachers, got '" + list + "'");
  return out;
}

/// The reuse options that differ from their defaults, as settings pairs.
inline std::vector<std::pair<std::string, std::string>> reuse_settings(const ReuseOptions& r) {
  std::vector<std::pair<std::string, std::string>> kv;
  if (r.decay != PhiDecay::per_step) kv.emplace_back("phi-decay-per", "episode");
  if (r.low != r.low_default) kv.emplace_back("low-confidence", r.low == LowConfidence::own_policy ? "own" : "a0");
  if (r.drop_model != r.drop_model_default) kv.emplace_back("drop-model", r.drop_model);
  if (r.drop_beta >= 0) kv.emplace_back("drop-beta", exact_number(r.drop_beta));
  if (r.drop_explore >= 0) kv.emplace_back("drop-explore", exact_number(r.drop_explore));
  if (r.bootstrap != DropBootstrap::same_source) kv.emplace_back("drop-bootstrap", "best");
  if (r.own != DropOwn::learned) kv.emplace_back("drop-own", "q");
  if (r.drop_optimism > 0) kv.emplace_back("drop-optimism", exact_number(r.drop_optimism));
  if (r.ask_budget != 500) kv.emplace_back("ask-budget", std::to_string(r.ask_budget));
  if (r.ask_fraction != 0.9) kv.emplace_back("ask-fraction", exact_number(r.ask_fraction));
  return kv;
}

/// The help paragraph of the reuse options.
inline constexpr const char* REUSE_HELP =
    "Reuse: [--phi-decay-per step|episode=step] [--low-confidence a0|own] (PPR's reading of CHAT); the DRoP\n"
    "methods drop-hard, drop-soft, drop-hard-dcu, drop-soft-dcu (online confidence, core's drop.hpp) with\n"
    "[--drop-model gphat|nnhat|dthat|hat1 (default: the domain's)] [--drop-beta B (default: the learner's alpha)]\n"
    "[--drop-bootstrap same|best=same] [--drop-own learned|q=learned] [--drop-explore E (hard rule: a random\n"
    "source with probability E; default: the learner's epsilon)] [--drop-optimism C0 (every confidence starts at\n"
    "C0, reward units; default 0)]. Asking: drop-hard-ask asks the demonstrator\n"
    "where no source is trusted and the model is unsure, refitting between episodes; drop-hard-more records the\n"
    "same number of extra pairs up front (drop-soft-ask / -more: the same on the soft rule) [--ask-budget N=500] [--ask-fraction F=0.9].\n";

}  // namespace chatrl::bench::experiment
