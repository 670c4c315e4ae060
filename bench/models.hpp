// SPDX-License-Identifier: MIT
// models.hpp: chat-bench's in-process confidence models (host only). A demonstration recorded in memory is
// fitted with chat-train's own trainers (chatrl::train, tools/train: J48, Weka EM + Gaussians, the 2x50 MLP), and the
// result is evaluated through the same integer kernels the exported headers run on the device (tree walk,
// gaussian_score_raw / gaussian_decide_raw, the int8 MLP), so an experiment's "fixed" numbers are the MCU's.
// The float reference evaluates the trainer's double models instead. ModelRef gives PPR one static model type
// for every method (a virtual call per query: the bench is host code).
#pragma once

#include "chatrl/confidence/gaussian.hpp"
#include "chatrl/confidence/model.hpp"
#include "chatrl/confidence/tree.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/ppr.hpp"
#include "chatrl/train/fit_common.hpp"
#include "chatrl/train/gaussian_fit.hpp"
#include "chatrl/train/mlp_fit.hpp"
#include "chatrl/train/tree_fit.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace chatrl::bench {

/// A demonstration in memory: rows of features (double) and the demonstrated action.
struct Demonstration {
  std::string domain;
  std::vector<std::string> feature_names;
  std::size_t num_actions = 0;
  std::vector<double> x;
  std::vector<int> action;
  std::vector<long long> episode;
  std::size_t rows() const { return action.size(); }
};

/// chat-train's FitData for d: every value on the Q16.16 grid the device sees (as `chat-train fit` does).
inline chat_train::FitData fit_data(const Demonstration& d) {
  chat_train::FitData f;
  f.demo.source = "<recorded>";
  f.demo.domain = d.domain;
  f.demo.num_actions = d.num_actions;
  f.demo.feature_names = d.feature_names;
  f.demo.has_episode = true;
  f.demo.action = d.action;
  f.demo.episode = d.episode;
  f.demo.line.assign(d.rows(), 0);
  f.raw.resize(d.x.size());
  f.demo.x.resize(d.x.size());
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    std::int32_t q = 0;
    if (!chat_train::to_q16(d.x[i], q)) throw std::runtime_error("a recorded feature is outside Q16.16");
    f.raw[i] = q;
    f.demo.x[i] = static_cast<double>(q) / 65536.0;
  }
  return f;
}

/// What PPR asks: the action and its confidence, from raw Q16.16 inputs (fixed) or doubles (reference).
class HostModel {
 public:
  virtual ~HostModel() = default;
  virtual void predict_raw(const std::int32_t* xr, std::size_t& action, std::int32_t& conf_q30) const = 0;
  virtual void predict_double(const double* x, std::size_t& action, double& conf) const = 0;
};

/// The static model interface over a HostModel; NF and NA must match the domain.
template <class Conf, std::size_t NF, std::size_t NA>
class ModelRef {
 public:
  using Confidence = Conf;
  static constexpr std::size_t NUM_FEATURES = NF;
  static constexpr std::size_t NUM_ACTIONS = NA;
  explicit ModelRef(const HostModel* m) : m_(m) {}

  template <class S>
  confidence::Prediction<Conf> predict(const std::array<S, NF>& x) const {
    std::size_t a = 0;
    if constexpr (is_fixed_v<Conf>) {
      std::array<std::int32_t, NF> xr{};
      for (std::size_t i = 0; i < NF; ++i) xr[i] = convert<Q16_16>(x[i]).raw();
      std::int32_t c = 0;
      m_->predict_raw(xr.data(), a, c);
      return {a < NA ? a : 0, Conf::from_raw(c)};
    } else {
      std::array<double, NF> xd{};
      for (std::size_t i = 0; i < NF; ++i) xd[i] = x[i].to_double();
      double c = 0;
      m_->predict_double(xd.data(), a, c);
      return {a < NA ? a : 0, Conf::from_double(c)};
    }
  }

 private:
  const HostModel* m_;
};

/// A flattened J48 tree: leaf confidence = the leaf's training accuracy (DTHAT; HAT ignores it).
class TreeModel : public HostModel {
 public:
  TreeModel(const chat_train::FitData& f, int one_vs_all, std::size_t nf) : nf_(nf) {
    const chat_train::j48::Data data = chat_train::j48_data(f.demo, one_vs_all);
    const chat_train::j48::J48 tree(data, chat_train::j48::Options{});
    nodes_ = chat_train::flatten(tree, one_vs_all, f.demo).nodes;
    depth_ = depth_of(0);
    std::size_t correct = 0;
    for (std::size_t r = 0; r < f.demo.rows(); ++r) {
      std::size_t a = 0;
      std::int32_t c = 0;
      predict_raw(f.raw.data() + r * nf, a, c);
      const bool want = one_vs_all < 0 ? static_cast<int>(a) == f.demo.action[r]
                                       : (c > (1 << 29)) == (f.demo.action[r] == one_vs_all);
      correct += want ? 1 : 0;
    }
    accuracy_ = f.demo.rows() ? static_cast<double>(correct) / static_cast<double>(f.demo.rows()) : 0.0;
  }
  void predict_raw(const std::int32_t* xr, std::size_t& action, std::int32_t& conf) const override {
    const auto& leaf = nodes_[confidence::detail::tree_leaf_raw(nodes_.data(), nodes_.size(), nf_, xr)];
    action = leaf.feature == confidence::TREE_LEAF ? std::size_t{leaf.next} : 0;
    conf = leaf.feature == confidence::TREE_LEAF ? leaf.value : 0;
  }
  void predict_double(const double* x, std::size_t& action, double& conf) const override {
    std::array<std::int32_t, 64> xr{};
    for (std::size_t j = 0; j < nf_ && j < xr.size(); ++j) chat_train::to_q16(x[j], xr[j]);
    std::int32_t c = 0;
    predict_raw(xr.data(), action, c);
    conf = static_cast<double>(c) / static_cast<double>(MODEL_CONFIDENCE_ONE_RAW);
  }
  std::size_t depth() const { return depth_; }
  double accuracy() const { return accuracy_; }
  std::size_t size() const { return nodes_.size(); }

 private:
  std::size_t depth_of(std::size_t i) const {
    if (i >= nodes_.size() || nodes_[i].feature == confidence::TREE_LEAF) return 0;
    const std::size_t l = depth_of(i + 1), r = depth_of(nodes_[i].next);
    return 1 + (l > r ? l : r);
  }
  std::vector<confidence::TreeNode> nodes_;
  std::size_t nf_, depth_ = 0;
  double accuracy_ = 0;
};

/// HAT's "double DT": one one-vs-all tree per pass action. The model answers the pass whose tree gives it the
/// larger P(A | leaf) when that exceeds 1/2, else the default action with confidence 1 - max P.
class OneVsAllPair : public HostModel {
 public:
  OneVsAllPair(const chat_train::FitData& f, std::vector<int> actions, std::size_t nf, std::size_t default_action)
      : default_(default_action), nf_(nf) {
    for (int a : actions) trees_.push_back(std::make_unique<TreeModel>(f, a, nf));
  }
  void predict_raw(const std::int32_t* xr, std::size_t& action, std::int32_t& conf) const override {
    std::int32_t best = -1;
    action = default_;
    for (const auto& t : trees_) {
      std::size_t a = 0;
      std::int32_t c = 0;
      t->predict_raw(xr, a, c);
      if (c > best) {
        best = c;
        if (c > MODEL_CONFIDENCE_ONE_RAW / 2) action = a;
      }
    }
    conf = best > MODEL_CONFIDENCE_ONE_RAW / 2 ? best : MODEL_CONFIDENCE_ONE_RAW - (best < 0 ? 0 : best);
    if (best <= MODEL_CONFIDENCE_ONE_RAW / 2) action = default_;
  }
  void predict_double(const double* x, std::size_t& action, double& conf) const override {
    std::array<std::int32_t, 64> xr{};
    for (std::size_t j = 0; j < nf_ && j < xr.size(); ++j) chat_train::to_q16(x[j], xr[j]);
    std::int32_t c = 0;
    predict_raw(xr.data(), action, c);
    conf = static_cast<double>(c) / static_cast<double>(MODEL_CONFIDENCE_ONE_RAW);
  }
  double mean_depth() const {
    double s = 0;
    for (const auto& t : trees_) s += static_cast<double>(t->depth());
    return trees_.empty() ? 0 : s / static_cast<double>(trees_.size());
  }
  double mean_accuracy() const {
    double s = 0;
    for (const auto& t : trees_) s += t->accuracy();
    return trees_.empty() ? 0 : s / static_cast<double>(trees_.size());
  }

 private:
  std::vector<std::unique_ptr<TreeModel>> trees_;
  std::size_t default_;
  std::size_t nf_ = 0;
};

/// GPHAT: chat-train's Gaussian fit, evaluated by core's integer kernels (fixed) or the double model.
class GaussianHostModel : public HostModel {
 public:
  GaussianHostModel(const chat_train::FitData& f, const chat_train::GaussianFitOptions& o) {
    chat_train::HeaderContext h;
    h.name = "bench_gphat";
    h.kind = "gaussian";
    fit_ = chat_train::fit_gaussian(f, o, h, 0);
    nf_ = f.demo.num_features();
    view_ = fit_.q.view(nf_, f.demo.num_actions, fit_.model.mode);
  }
  void predict_raw(const std::int32_t* xr, std::size_t& action, std::int32_t& conf) const override {
    std::array<std::int64_t, 64> x{};
    for (std::size_t j = 0; j < nf_ && j < x.size(); ++j) x[j] = xr[j];
    std::array<std::int64_t, 512> g{};  // no allocation per query; fits are capped well below 512 clusters
    const std::size_t nc = view_.num_clusters < g.size() ? view_.num_clusters : g.size();
    for (std::size_t c = 0; c < nc; ++c) g[c] = confidence::detail::gaussian_score_raw(view_, c, x.data());
    confidence::detail::GaussianView v = view_;
    v.num_clusters = nc;
    confidence::detail::gaussian_decide_raw(v, g.data(), action, conf);
  }
  void predict_double(const double* x, std::size_t& action, double& conf) const override {
    chat_train::gaussian_decide(fit_.model, x, action, conf);
  }
  const chat_train::GaussianFitResult& fit() const { return fit_; }
  std::size_t clusters() const { return view_.num_clusters; }

 private:
  chat_train::GaussianFitResult fit_;
  confidence::detail::GaussianView view_{};
  std::size_t nf_ = 0;
};

/// NNHAT: the 2x50 softmax network, int8 through core's kernels (fixed) or the double network.
class MlpHostModel : public HostModel {
 public:
  MlpHostModel(const chat_train::FitData& f, const chat_train::MlpFitOptions& o)
      : net_(chat_train::train_mlp(f.demo, o)), q_(chat_train::quantise_mlp(net_, f)) {}
  void predict_raw(const std::int32_t* xr, std::size_t& action, std::int32_t& conf) const override {
    q_.predict(net_, xr, action, conf);
  }
  void predict_double(const double* x, std::size_t& action, double& conf) const override {
    std::vector<double> u, h1, h2, z, p;
    net_.forward(x, u, h1, h2, z, p);
    action = 0;
    for (std::size_t a = 1; a < p.size(); ++a)
      if (p[a] > p[action]) action = a;
    conf = p.empty() ? 0.0 : p[action];
  }

 private:
  chat_train::DenseNet net_;
  chat_train::MlpQuantised q_;
};

}  // namespace chatrl::bench
