// SPDX-License-Identifier: MIT
// mario_common.hpp: what the Mario experiment (Figure 1) and the Mario figures (2-4) share (host only): the
// learner's type, demonstration recording, fitting a method's confidence model in process, one learning
// episode with PPR, and greedy evaluation episodes with or without the prior.
#pragma once

#include "experiment.hpp"
#include "models.hpp"

#include "chatrl/confidence/ensemble.hpp"
#include "chatrl/domains/mario/agent.hpp"
#include "chatrl/domains/mario/demonstrators.hpp"

#include <array>
#include <cmath>
#include <memory>
#include <string>

namespace chatrl::bench::mario_common {

namespace mario = chatrl::domains::mario;

constexpr std::size_t MEMORY = std::size_t{1} << 16;
using Agent = mario::Agent<Q16_16, MEMORY>;
using Env = mario::Env<mario::Px>;
using P = Probability;
using Ref = ModelRef<P, mario::NUM_FEATURES, mario::NUM_ACTIONS>;

inline Demonstration empty_demo() {
  Demonstration d;
  d.domain = "mario";
  d.num_actions = mario::NUM_ACTIONS;
  for (std::size_t i = 0; i < mario::NUM_FEATURES; ++i) d.feature_names.push_back("f" + std::to_string(i));
  return d;
}

/// `episodes` episodes of policy(env) (reset(env) before each), kept as demonstration rows; mean score out.
template <class Reset, class Policy>
Demonstration record_with(const mario::Level& level, std::int64_t episodes, Reset reset, Policy policy,
                          double& mean_score) {
  Demonstration d = empty_demo();
  auto env = std::make_unique<Env>();
  double total = 0;
  for (std::int64_t e = 0; e < episodes; ++e) {
    env->reset(level);
    reset();
    for (std::int32_t t = 0; t < mario::TIME_LIMIT_TICKS + 1 && !env->done(); ++t) {
      const auto& f = env->features();
      const std::size_t a = policy(*env);
      for (auto v : f) d.x.push_back(static_cast<double>(v));
      d.action.push_back(static_cast<int>(a));
      d.episode.push_back(e);
      env->step(a);
    }
    total += env->score();
  }
  mean_score = total / static_cast<double>(episodes);
  return d;
}

/// The scripted player's demonstration (the paper's human).
inline Demonstration record(const mario::Level& level, std::uint64_t seed, std::int64_t episodes, double& mean_score) {
  mario::ScriptedPlayer player(seed);
  return record_with(
      level, episodes, [&] { player.reset(); }, [&](const Env& env) { return player.act(env.features()); },
      mean_score);
}

struct Fitted {
  std::unique_ptr<HostModel> model;  // nullptr for no-prior
  double threshold = 0, accuracy = std::nan(""), depth = std::nan(""), clusters = std::nan("");
};

/// The method's model and PPR threshold: hat1 (J48, always followed), dthat (leaf accuracy >= t_dt), gphat and
/// ensemble (all 12 actions' diagonal Gaussians, posterior >= t_gp; the ensemble votes over 0.5..0.9),
/// nnhat (2x50 softmax >= t_nn).
inline Fitted fit_method(const std::string& name, const chat_train::FitData& f, double t_gp, double t_nn,
                         double t_dt) {
  const experiment::MethodSpec spec = experiment::split_method(name);  // gphat@T: its own threshold
  if (spec.threshold >= 0) {
    if (spec.base == "gphat") t_gp = spec.threshold;
    if (spec.base == "nnhat") t_nn = spec.threshold;
    if (spec.base == "dthat") t_dt = spec.threshold;
  }
  const std::string& method = spec.base;
  Fitted out;
  if (method == "hat1" || method == "dthat") {
    auto t = std::make_unique<TreeModel>(f, -1, mario::NUM_FEATURES);
    out.depth = static_cast<double>(t->depth());
    out.accuracy = t->accuracy();
    out.threshold = method == "dthat" ? t_dt : 0.0;
    out.model = std::move(t);
  } else if (method == "gphat" || method == "ensemble") {
    chat_train::GaussianFitOptions go;
    go.full_covariance = false;  // Weka EM's own diagonal Gaussians: rare actions have fewer rows than 27 + 1
    go.skip_sparse_actions = true;  // an action seen once in a recorded demonstration gets no classifier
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

/// PPR as section 5 runs it: phi0 = PhiD = phi_decay per tick, threshold, default action a0 = no keys, epsilon 0.1.
inline Ppr<P, P> make_ppr(double phi_decay, double threshold) {
  return Ppr<P, P>(PprParams<P, P>{P::from_double(phi_decay), P::from_double(phi_decay), P::from_double(threshold),
                                   mario::ACTION_NONE, P::from_ratio(1, 10)});
}

/// One learning episode of `method` (no-prior: plain epsilon-greedy Q-learning).
inline mario::EpisodeResult learn_episode(Agent& agent, Env& env, const mario::Level& level, Pcg32& rng, Ppr<P, P>& ppr,
                                          const std::string& method, const HostModel* model) {
  if (model == nullptr) return agent.run_episode(env, level, rng);
  if (method == "ensemble") {
    const std::array<P, 5> ts = {P::from_ratio(5, 10), P::from_ratio(6, 10), P::from_ratio(7, 10),
                                 P::from_ratio(8, 10), P::from_ratio(9, 10)};
    const confidence::ThresholdEnsemble<Ref, 5> ens(Ref(model), ts, mario::ACTION_NONE);
    return agent.run_episode_ppr(env, level, rng, ppr, ens);
  }
  return agent.run_episode_ppr(env, level, rng, ppr, Ref(model));
}

/// The model's action and Q1.30 confidence for the current features (the device's integer kernels).
inline void predict(const HostModel& model, const Env& env, std::size_t& action, std::int32_t& conf_q30) {
  std::array<std::int32_t, mario::NUM_FEATURES> xr{};
  const auto& f = env.features();
  for (std::size_t i = 0; i < mario::NUM_FEATURES; ++i) xr[i] = Q16_16::from_int(f[i]).raw();
  model.predict_raw(xr.data(), action, conf_q30);
}

/// A greedy evaluation episode that learns nothing: with a model, its action wherever its confidence is at
/// least `threshold` and the greedy action on Q elsewhere (the prior always consulted, phi = 1); without one,
/// the greedy action on Q (Agent::run_greedy_episode). Counts the ticks the prior decided.
inline mario::EpisodeResult eval_episode(const Agent& agent, Env& env, const mario::Level& level, const HostModel* model,
                                         double threshold, std::int64_t& prior_ticks) {
  if (model == nullptr) return agent.run_greedy_episode(env, level);
  const std::int32_t t_raw = P::from_double(threshold).raw();
  env.reset(level);
  for (std::int32_t t = 0; t < mario::TIME_LIMIT_TICKS + 1 && !env.done(); ++t) {
    std::size_t a = 0;
    std::int32_t c = 0;
    predict(*model, env, a, c);
    if (c >= t_raw && a < mario::NUM_ACTIONS) {
      ++prior_ticks;
    } else {
      a = agent.greedy_action(env.state());
    }
    env.step(a);
  }
  return mario::episode_result(env);
}

}  // namespace chatrl::bench::mario_common
