// SPDX-License-Identifier: MIT
// asking.hpp: asking the demonstrator for demonstrations (issue 19 item 4; DRoP's "the confidence can be used to
// selectively request additional demonstrations"), host side. The DRoP selector (core/drop.hpp) shows its Ask hook
// every decision's online confidences; Asker answers with the demonstrator's own action where
//   - a budget of requests remains,
//   - no source has earned confidence there: max_k C_k(s) <= fraction x the largest max_k C_k(s) seen so far in
//     the run (scale-free: a task's confidences are in its reward's units; before any source has a positive
//     confidence every state counts as low), and
//   - the prior itself is unsure there offline: its CHAT confidence below the method's threshold (a state the model
//     already answers with confidence is not worth a question).
// The answer is executed and credited to the prior (drop.hpp), and the (state, answer) pair waits in `pending`; the
// runner appends the pending pairs to the demonstration and refits the model between episodes, once refit_every pairs
// wait or the budget is spent (a refit costs one fit of the demonstration: seconds for the Gaussians). The persona
// answering is the Task's scripted demonstrator deciding from the same state (Task::Persona, with its slips);
// `chat-train play` is where a person answers instead.
#pragma once

#include "models.hpp"

#include "chatrl/agent.hpp"
#include "chatrl/fixed.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace chatrl::bench::runner {

/// A HostModel whose model is replaced between episodes (the refit); the selectors keep pointing at this one.
class RefitModel : public HostModel {
 public:
  explicit RefitModel(std::unique_ptr<HostModel> m) : m_(std::move(m)) {}
  void replace(std::unique_ptr<HostModel> m) { m_ = std::move(m); }
  void predict_raw(const std::int32_t* xr, std::size_t& action, std::int32_t& conf_q30) const override {
    m_->predict_raw(xr, action, conf_q30);
  }
  void predict_double(const double* x, std::size_t& action, double& conf) const override {
    m_->predict_double(x, action, conf);
  }

 private:
  std::unique_ptr<HostModel> m_;
};

/// How much and where to ask (--ask-budget, --ask-fraction; the refit batch).
struct AskOptions {
  std::int64_t budget = 500;     ///< requests per trial
  double fraction = 0.9;         ///< "no source trusted here": max_k C_k(s) <= fraction x the run's largest
  std::int64_t refit_every = 100;  ///< pending pairs that trigger a refit between episodes
};

/// The options of a run: its budget and fraction; a refit once a fifth of the budget waits (at most five refits a
/// trial), at least every 20 pairs.
inline AskOptions ask_options(std::int64_t budget, double fraction) {
  return {budget, fraction, budget / 5 > 20 ? budget / 5 : 20};
}

/// The Ask hook of DropSelector over Task's persona (Task::Persona: `std::size_t answer(const Obs&)`;
/// Task::row(obs, out) appends the observation's features as doubles).
template <class Task, class Ref>
class Asker {
 public:
  Asker(const AskOptions& o, const HostModel& model, double threshold, typename Task::Persona persona)
      : o_(o), model_(&model), threshold_(threshold), persona_(std::move(persona)), left_(o.budget) {}

  template <class Obs, class Values>
  bool answer(const Obs& obs, const Values& c, std::size_t& action) {
    double top = c[0].to_double();
    for (const auto& v : c) top = top < v.to_double() ? v.to_double() : top;
    if (best_ < top) best_ = top;
    if (left_ == 0) return false;
    if (best_ > 0 && top > o_.fraction * best_) return false;  // some source is trusted here
    const auto& x = model_input(obs);  // the model's (and the persona's) view of the state
    const auto pred = Ref(model_).predict(x);
    if (!(pred.confidence.to_double() < threshold_)) return false;  // the model is sure here
    action = persona_.answer(x);
    const std::size_t at = pending_x_.size();
    Task::row(x, pending_x_);
    log_x_.insert(log_x_.end(), pending_x_.begin() + static_cast<std::ptrdiff_t>(at), pending_x_.end());
    pending_action_.push_back(static_cast<int>(action));
    log_action_.push_back(static_cast<int>(action));
    --left_;
    ++asked_;
    return true;
  }

  /// Whether the runner should refit now (between episodes).
  bool refit_due() const {
    const auto n = static_cast<std::int64_t>(pending_action_.size());
    return n > 0 && (n >= o_.refit_every || left_ == 0);
  }
  /// Moves the pending pairs into d as episode `episode_id`.
  void drain_into(Demonstration& d, long long episode_id) {
    d.x.insert(d.x.end(), pending_x_.begin(), pending_x_.end());
    for (int a : pending_action_) {
      d.action.push_back(a);
      d.episode.push_back(episode_id);
    }
    pending_x_.clear();
    pending_action_.clear();
    ++refits_;
  }
  std::int64_t asked() const { return asked_; }
  /// Every pair asked so far, in order (the states as rows of features, the demonstrator's answers): what
  /// `--ask-log` writes for a person to answer with `chat-train play --label`.
  const std::vector<double>& asked_x() const { return log_x_; }
  const std::vector<int>& asked_actions() const { return log_action_; }
  std::int64_t refits() const { return refits_; }

 private:
  AskOptions o_;
  const HostModel* model_;
  double threshold_;
  typename Task::Persona persona_;
  std::int64_t left_;
  std::int64_t asked_ = 0, refits_ = 0;
  double best_ = 0;
  std::vector<double> pending_x_;
  std::vector<int> pending_action_;
  std::vector<double> log_x_;
  std::vector<int> log_action_;
};

}  // namespace chatrl::bench::runner
