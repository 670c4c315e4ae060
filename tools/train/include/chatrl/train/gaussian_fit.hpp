// SPDX-License-Identifier: MIT
// gaussian_fit.hpp: `chat-train fit --model gaussian` (GPHAT, CHAT section 3 and 4.3). Per action: Weka 3.6 EM
// (em.hpp) on that action's rows picks the clusters; each cluster then gets one Gaussian whose mean and
// covariance (full by default, or EM's own diagonal one) are the EM responsibility-weighted moments, plus a
// ridge diag(s_j^2), s_j = max(2^-8, 0.01 * std-dev of feature j over the whole demonstration): it keeps a
// feature that is constant inside a cluster from collapsing the Gaussian into a 0/1 gate (research notes
// section 5.2) and bounds W = L^-1 by 256, inside the export's int32 range. Prior P(c) = (n_a / N) pi_{c|a}.
// `--actions` restricts which actions get classifiers; the other actions' clusters stay in the posterior's
// denominator as background (one-vs-all), unless `--background off`. Host-only.
#pragma once

#include "chatrl/train/em.hpp"
#include "chatrl/train/fit_common.hpp"

#include <chatrl/confidence/gaussian.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace chat_train {

struct GaussianFitOptions {
  std::vector<int> actions;  ///< selectable actions; empty = all
  bool background = true;
  bool full_covariance = true;
  chatrl::confidence::GaussianConfidence mode = chatrl::confidence::GaussianConfidence::posterior_cluster;
  double min_std_abs = 1.0 / 256;  ///< ridge floor (absolute, in feature units)
  double min_std_rel = 0.01;       ///< ridge floor relative to the feature's std-dev over the demonstration
  em::Options em;
  int background_clusters = -1;  ///< clusters of the background (non-selectable) actions; -1: chosen like the rest
  /// An action with too few rows for its covariance: false (chat-train fit) refuses the demonstration with a
  /// located error; true (chat-bench, whose demonstrations are recorded in the run) gives it no classifier and a
  /// note, as an action with no rows, so the model never proposes an action it saw once.
  bool skip_sparse_actions = false;
  /// With full_covariance: when an action that takes part (selectable, or background) has rows but fewer than
  /// features + 1, the whole model uses EM's own diagonal Gaussians instead (a note says so); false (chat-train
  /// fit) keeps full_covariance as asked, and such an action then meets skip_sparse_actions' rule.
  bool diagonal_if_sparse = false;
  /// With skip_sparse_actions, when no selectable action is left with a classifier: true (chat-bench) keeps a
  /// model that is never confident; false (chat-train fit --covariance auto) refuses the demonstration, since
  /// such a header fails the model's validation.
  bool allow_never_confident = true;
};

/// One exported cluster in double (the trainer's reference model).
struct GaussCluster {
  int action = 0;
  bool selectable = true;
  double log_weight = 0;            ///< ln P(c) - 1/2 ln|2 pi Sigma|
  std::vector<double> mean;         ///< d
  std::vector<double> whiten;       ///< packed lower triangle of W = L^-1
  std::size_t rows = 0;             ///< rows of its action
};

struct GaussianModel {
  std::size_t d = 0, num_actions = 0;
  std::vector<GaussCluster> clusters;
  chatrl::confidence::GaussianConfidence mode{};
};

/// The trainer's double-precision decision (same rule as the core kernel, unquantised parameters).
inline void gaussian_decide(const GaussianModel& m, const double* x, std::size_t& action, double& confidence,
                            std::vector<double>* scores = nullptr) {
  using chatrl::confidence::GaussianConfidence;
  const std::size_t nc = m.clusters.size(), d = m.d;
  action = 0;  // no selectable cluster: action 0, confidence 0, as the device kernel
  confidence = 0;
  if (scores != nullptr) scores->clear();
  if (nc == 0) return;
  std::vector<double> g(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    const auto& cl = m.clusters[c];
    double r2 = 0;
    for (std::size_t k = 0; k < d; ++k) {
      double z = 0;
      for (std::size_t j = 0; j <= k; ++j) z += cl.whiten[k * (k + 1) / 2 + j] * (x[j] - cl.mean[j]);
      r2 += z * z;
    }
    g[c] = cl.log_weight - r2 / 2;
  }
  if (scores != nullptr) *scores = g;
  std::size_t best = nc;
  double g_max = g[0];
  for (std::size_t c = 0; c < nc; ++c) {
    g_max = std::max(g_max, g[c]);
    if (m.clusters[c].selectable && (best == nc || g[c] > g[best])) best = c;
  }
  if (best == nc) return;
  action = static_cast<std::size_t>(m.clusters[best].action);
  if (m.mode == GaussianConfidence::literal_raw) {
    confidence = std::min(1.0, std::exp(2 * g[best]));
    return;
  }
  const double scale = m.mode == GaussianConfidence::literal_softmax ? 2 : 1;
  double sum = 0, num = 0;
  for (std::size_t c = 0; c < nc; ++c) {
    const double e = std::exp((g[c] - g_max) * scale);
    sum += e;
    const bool mine = m.mode == GaussianConfidence::posterior_action ? m.clusters[c].action == m.clusters[best].action
                                                                     : c == best;
    if (mine) num += e;
  }
  confidence = num / sum;
}

struct Quantised {
  int w_frac = 30;
  std::vector<std::uint16_t> action;
  std::vector<std::uint8_t> selectable;
  std::vector<std::int32_t> log_weight, mean, whiten;
  chatrl::confidence::detail::GaussianView view(std::size_t d, std::size_t na,
                                                chatrl::confidence::GaussianConfidence mode) const {
    return {d, na, action.size(), w_frac, mode, action.data(), selectable.data(), log_weight.data(), mean.data(),
            whiten.data()};
  }
};

struct GaussianFitResult {
  std::string header;
  GaussianModel model;
  Quantised q;
  std::vector<std::size_t> clusters_per_action;   ///< EM's k per action (0: no classifier, no background)
  std::vector<std::vector<double>> cv_scores;      ///< per action: EM's CV log-likelihood per k tried
  std::vector<std::string> notes;                  ///< regularised features, etc.
  std::vector<int> skipped_actions;                ///< actions with rows but no classifier (skip_sparse_actions)
  double agreement = 0;                            ///< fixed vs double action agreement over all rows
  double max_confidence_error = 0;                 ///< max |fixed - double| confidence over all rows
  double training_accuracy = 0;                    ///< double model's action == demonstrated (rows of selectable actions)
  bool full_covariance = true;                     ///< the covariance fitted (diagonal_if_sparse may turn it off)
  std::size_t rows = 0;
};

inline std::string action_label(const Demo& d, int a) {
  return std::to_string(a) + (static_cast<std::size_t>(a) < d.action_names.size() ? " (" + d.action_names[static_cast<std::size_t>(a)] + ")" : "");
}

/// The actions that take part in a fit (selectable, or background) and have rows, but fewer than the
/// features + 1 a full covariance needs, in action order. An id outside the demonstration's actions is
/// ignored here (fit_gaussian rejects it).
inline std::vector<int> too_sparse_for_full_covariance(const Demo& d, const GaussianFitOptions& o) {
  const std::size_t na = d.num_actions, nf = d.num_features();
  std::vector<bool> selectable(na, o.actions.empty());
  for (int a : o.actions)
    if (a >= 0 && static_cast<std::size_t>(a) < na) selectable[static_cast<std::size_t>(a)] = true;
  std::vector<std::size_t> count(na, 0);
  for (int a : d.action) ++count[static_cast<std::size_t>(a)];
  std::vector<int> out;
  for (std::size_t a = 0; a < na; ++a)
    if ((selectable[a] || o.background) && count[a] > 0 && count[a] < nf + 1) out.push_back(static_cast<int>(a));
  return out;
}

inline GaussianFitResult fit_gaussian(const FitData& f, const GaussianFitOptions& o, const HeaderContext& h,
                                      std::size_t max_checks) {
  const Demo& d = f.demo;
  const std::size_t nf = d.num_features(), na = d.num_actions, n = d.rows();
  require_two_classes(d, d.action, "action");
  std::vector<bool> selectable(na, o.actions.empty());
  for (int a : o.actions) {
    if (a < 0 || static_cast<std::size_t>(a) >= na)
      throw Error("--actions: " + std::to_string(a) + " is not an action id (actions=" + std::to_string(na) + ")");
    selectable[static_cast<std::size_t>(a)] = true;
  }
  std::vector<std::vector<std::size_t>> rows_of(na);
  for (std::size_t r = 0; r < n; ++r) rows_of[static_cast<std::size_t>(d.action[r])].push_back(r);
  // The whole demonstration's std-dev per feature sets the ridge.
  std::vector<double> ridge(nf);
  for (std::size_t j = 0; j < nf; ++j) {
    double s = 0, s2 = 0;
    for (std::size_t r = 0; r < n; ++r) {
      s += d.at(r, j);
      s2 += d.at(r, j) * d.at(r, j);
    }
    const double var = n > 1 ? std::max(0.0, (s2 - s * s / static_cast<double>(n)) / static_cast<double>(n - 1)) : 0;
    const double floor = std::max(o.min_std_abs, o.min_std_rel * std::sqrt(var));
    ridge[j] = floor * floor;
  }
  GaussianFitResult res;
  res.rows = n;
  res.clusters_per_action.assign(na, 0);
  res.cv_scores.assign(na, {});
  GaussianModel& m = res.model;
  m.d = nf;
  m.num_actions = na;
  m.mode = o.mode;
  std::size_t total_rows = 0;
  for (std::size_t a = 0; a < na; ++a)
    if (selectable[a] || o.background) total_rows += rows_of[a].size();
  bool full = o.full_covariance;
  if (full && o.diagonal_if_sparse) {
    const std::vector<int> sparse = too_sparse_for_full_covariance(d, o);
    if (!sparse.empty()) {  // the first such action's note: one is enough to turn every action diagonal
      full = false;
      const auto a = static_cast<std::size_t>(sparse.front());
      res.notes.push_back("action " + action_label(d, sparse.front()) + " has " + std::to_string(rows_of[a].size()) +
                          " rows, too few for a full covariance of " + std::to_string(nf) +
                          " features: diagonal covariance for every action");
    }
  }
  res.full_covariance = full;
  const double log2pi = std::log(2 * M_PI);
  for (std::size_t a = 0; a < na; ++a) {
    if (!selectable[a] && !o.background) continue;
    const auto& rows = rows_of[a];
    const std::size_t need = full ? nf + 1 : 2;
    if (rows.empty()) {
      res.notes.push_back("action " + action_label(d, static_cast<int>(a)) + " has no rows: no classifier");
      continue;
    }
    if (rows.size() < need && o.skip_sparse_actions) {
      res.notes.push_back("action " + action_label(d, static_cast<int>(a)) + " has " + std::to_string(rows.size()) +
                          " rows, too few for a covariance: no classifier");
      res.skipped_actions.push_back(static_cast<int>(a));
      continue;
    }
    if (rows.size() < need)
      throw Error(d.source, d.line[rows.front()], 1,
                  "too few rows for a covariance: action " + action_label(d, static_cast<int>(a)) + " has " +
                      std::to_string(rows.size()) + " rows, " +
                      (full ? "a full covariance of " + std::to_string(nf) + " features needs " +
                                               std::to_string(need) + " (or use --covariance diagonal)"
                                         : std::string("a variance needs 2")));
    em::Matrix mat;
    mat.rows = rows.size();
    mat.cols = nf;
    for (auto r : rows) mat.v.insert(mat.v.end(), d.row(r), d.row(r) + nf);
    em::Options eo = o.em;
    if (!selectable[a] && o.background_clusters > 0) eo.num_clusters = o.background_clusters;
    em::Em emr(mat, eo);
    const em::Model fit = emr.fit();
    res.clusters_per_action[a] = fit.k;
    res.cv_scores[a] = fit.cv_log_likelihood;
    for (std::size_t c = 0; c < fit.k; ++c) {
      GaussCluster cl;
      cl.action = static_cast<int>(a);
      cl.selectable = selectable[a];
      cl.rows = rows.size();
      // Responsibility-weighted moments (EM's final E-step weights).
      double wsum = 0;
      std::vector<double> mu(nf, 0.0);
      for (std::size_t l = 0; l < rows.size(); ++l) {
        const double w = fit.weights[l][c];
        wsum += w;
        for (std::size_t j = 0; j < nf; ++j) mu[j] += w * mat.at(l, j);
      }
      if (!(wsum > 0)) continue;  // an empty cluster carries no mass
      for (auto& v : mu) v /= wsum;
      std::vector<double> cov(nf * nf, 0.0);
      if (full) {
        for (std::size_t l = 0; l < rows.size(); ++l) {
          const double w = fit.weights[l][c];
          for (std::size_t i = 0; i < nf; ++i)
            for (std::size_t j = 0; j <= i; ++j) cov[i * nf + j] += w * (mat.at(l, i) - mu[i]) * (mat.at(l, j) - mu[j]);
        }
        for (std::size_t i = 0; i < nf; ++i)
          for (std::size_t j = 0; j <= i; ++j) {
            cov[i * nf + j] /= wsum;
            cov[j * nf + i] = cov[i * nf + j];
          }
      } else {
        mu = fit.mean[c];  // Weka's own diagonal model, as is
        for (std::size_t j = 0; j < nf; ++j) cov[j * nf + j] = fit.sd[c][j] * fit.sd[c][j];
      }
      for (std::size_t j = 0; j < nf; ++j) {
        if (cov[j * nf + j] < ridge[j])
          res.notes.push_back("regularised: action " + action_label(d, static_cast<int>(a)) + " cluster " +
                              std::to_string(c) + " feature '" + d.feature_names[j] + "': std-dev " +
                              comment_number(std::sqrt(cov[j * nf + j])) + " below the ridge " +
                              comment_number(std::sqrt(ridge[j])) + " (constant or nearly constant there)");
        cov[j * nf + j] += ridge[j];
      }
      // Cholesky Sigma = L L^T, then W = L^-1 (lower triangular).
      std::vector<double> L(nf * nf, 0.0);
      for (std::size_t i = 0; i < nf; ++i) {
        for (std::size_t j = 0; j <= i; ++j) {
          double s = cov[i * nf + j];
          for (std::size_t k = 0; k < j; ++k) s -= L[i * nf + k] * L[j * nf + k];
          if (i == j) {
            L[i * nf + i] = std::sqrt(std::max(s, ridge[i] * 1e-3));
          } else {
            L[i * nf + j] = s / L[j * nf + j];
          }
        }
      }
      std::vector<double> W(nf * nf, 0.0);
      for (std::size_t i = 0; i < nf; ++i) {
        W[i * nf + i] = 1 / L[i * nf + i];
        for (std::size_t j = 0; j < i; ++j) {
          double s = 0;
          for (std::size_t k = j; k < i; ++k) s += L[i * nf + k] * W[k * nf + j];
          W[i * nf + j] = -s / L[i * nf + i];
        }
      }
      double logdet = 0;
      for (std::size_t i = 0; i < nf; ++i) logdet += 2 * std::log(L[i * nf + i]);
      cl.mean = mu;
      for (std::size_t k = 0; k < nf; ++k)
        for (std::size_t j = 0; j <= k; ++j) cl.whiten.push_back(W[k * nf + j]);
      const double prior = static_cast<double>(rows.size()) / static_cast<double>(total_rows) * fit.prior[c];
      cl.log_weight = std::log(prior) - 0.5 * (static_cast<double>(nf) * log2pi + logdet);
      m.clusters.push_back(cl);
    }
  }
  if (m.clusters.size() > 0xFFFF) throw Error("too many clusters for format 1");
  bool any_selectable = false;
  for (const auto& cl : m.clusters) any_selectable = any_selectable || cl.selectable;
  if (!any_selectable) {
    // No action to propose. chat-train refuses the demonstration (a header without a selectable cluster fails
    // the model's validation); chat-bench (skip_sparse_actions, allow_never_confident) keeps a model that is never confident, which
    // PPR then never follows, as the device kernel decides it (action 0, confidence 0).
    if (!o.skip_sparse_actions)
      throw Error("--actions: no selected action has rows for a classifier in " + d.source);
    if (!o.allow_never_confident)
      throw Error("--actions: no selected action has the 2 rows a classifier needs in " + d.source);
    res.notes.push_back("no selectable action has a classifier: the model is never confident");
  }

  // Quantise: means and log weights Q16.16; W in the largest Q format its largest entry allows.
  Quantised& q = res.q;
  double wmax = 0;
  for (const auto& cl : m.clusters)
    for (double w : cl.whiten) wmax = std::max(wmax, std::fabs(w));
  q.w_frac = 30;
  while (q.w_frac > 4 && wmax * std::ldexp(1.0, q.w_frac) >= 2147483647.0) --q.w_frac;
  if (wmax * std::ldexp(1.0, q.w_frac) >= 2147483647.0)
    throw Error("a cluster is too narrow to export (|W| = " + comment_number(wmax) + "); raise --min-std");
  for (const auto& cl : m.clusters) {
    q.action.push_back(static_cast<std::uint16_t>(cl.action));
    q.selectable.push_back(cl.selectable ? 1 : 0);
    std::int32_t lw = 0;
    if (!to_q16(cl.log_weight, lw) || std::fabs(cl.log_weight) >= 16384)
      throw Error("a cluster's log weight " + comment_number(cl.log_weight) + " is outside the export's range");
    q.log_weight.push_back(lw);
    for (double v : cl.mean) {
      std::int32_t r = 0;
      to_q16(v, r);  // a mean lies inside the data's (checked) range
      q.mean.push_back(r);
    }
    for (double w : cl.whiten)
      q.whiten.push_back(static_cast<std::int32_t>(std::llround(w * std::ldexp(1.0, q.w_frac))));
  }

  // Agreement of the exported fixed-point model (the core kernel itself) with the double model, every row.
  const auto view = q.view(nf, na, o.mode);
  std::vector<std::size_t> act_double(n), act_fixed(n);
  std::vector<double> conf_double(n);
  std::size_t agree = 0, correct = 0, counted = 0;
  std::vector<std::int64_t> xr(nf), g(m.clusters.size());
  for (std::size_t r = 0; r < n; ++r) {
    gaussian_decide(m, d.row(r), act_double[r], conf_double[r]);
    for (std::size_t j = 0; j < nf; ++j) xr[j] = f.raw[r * nf + j];
    chatrl::confidence::detail::gaussian_scores_raw(view, xr.data(), g.data());  // the device's (pruned) scores
    std::int32_t craw = 0;
    chatrl::confidence::detail::gaussian_decide_raw(view, g.data(), act_fixed[r], craw);
    if (act_fixed[r] == act_double[r]) ++agree;
    res.max_confidence_error = std::max(res.max_confidence_error, std::fabs(craw / 1073741824.0 - conf_double[r]));
    if (selectable[static_cast<std::size_t>(d.action[r])]) {
      ++counted;
      if (static_cast<int>(act_double[r]) == d.action[r]) ++correct;
    }
  }
  res.agreement = static_cast<double>(agree) / static_cast<double>(n);
  res.training_accuracy = counted ? static_cast<double>(correct) / static_cast<double>(counted) : 0;

  // Header.
  const std::size_t nc = m.clusters.size(), tri = nf * (nf + 1) / 2;
  std::string ks;
  for (std::size_t a = 0; a < na; ++a) ks += (a ? ", " : "") + std::to_string(res.clusters_per_action[a]);
  std::string summary = "// Gaussian (GPHAT): Weka 3.6 EM per action (-N " + std::to_string(o.em.num_clusters) + " -I " +
                        std::to_string(o.em.max_iterations) + " -M " + comment_number(o.em.min_std_dev) + " -S " +
                        std::to_string(o.em.seed) + "), clusters per action [" + ks + "], " +
                        (full ? "full" : "diagonal") + " covariance, ridge max(" +
                        comment_number(o.min_std_abs) + ", " + comment_number(o.min_std_rel) + " std), confidence " +
                        chatrl::confidence::to_string(o.mode) + ".\n// Fixed vs double on all " + std::to_string(n) +
                        " rows: action agreement " + comment_number(100 * res.agreement) +
                        " %, max |confidence error| " + comment_number(res.max_confidence_error) + ".\n";
  for (const auto& note : res.notes) summary += "// " + note + "\n";
  std::string s = header_preamble(h, d, "confidence/gaussian.hpp", summary);
  s += "inline constexpr std::size_t NUM_CLUSTERS = " + std::to_string(nc) + ";\n";
  s += "inline constexpr int W_FRAC_BITS = " + std::to_string(q.w_frac) + ";\n";
  s += "inline constexpr confidence::GaussianConfidence CONFIDENCE_MODE = confidence::GaussianConfidence::" +
       std::string(chatrl::confidence::to_string(o.mode)) + ";\n";
  s += "inline constexpr confidence::GaussianParams<NUM_FEATURES, NUM_CLUSTERS> params = {\n";
  s += "    {{";
  for (std::size_t c = 0; c < nc; ++c) s += (c ? ", " : "") + std::to_string(q.action[c]);
  s += "}},  // action\n    {{";
  for (std::size_t c = 0; c < nc; ++c) s += (c ? ", " : "") + std::to_string(q.selectable[c]);
  s += "}},  // selectable\n    {{";
  for (std::size_t c = 0; c < nc; ++c) s += (c ? ", " : "") + std::to_string(q.log_weight[c]);
  s += "}},  // log weight, raw Q16.16:";
  for (std::size_t c = 0; c < nc; ++c) s += " " + comment_number(m.clusters[c].log_weight);
  s += "\n    {{  // mean, raw Q16.16, one cluster per line\n";
  for (std::size_t c = 0; c < nc; ++c) {
    s += "        ";
    for (std::size_t j = 0; j < nf; ++j) s += std::to_string(q.mean[c * nf + j]) + ", ";
    s += " // " + std::to_string(c) + "\n";
  }
  s += "    }},\n    {{  // whitening W (lower triangle, row-major), raw Q" + std::to_string(q.w_frac) +
       ", one cluster per line\n";
  for (std::size_t c = 0; c < nc; ++c) {
    s += "        ";
    for (std::size_t t = 0; t < tri; ++t) s += std::to_string(q.whiten[c * tri + t]) + ", ";
    s += " // " + std::to_string(c) + "\n";
  }
  s += "    }},\n};\n";
  s += "static_assert(confidence::validate_gaussian<NUM_ACTIONS, W_FRAC_BITS>(params) == ModelStatus::ok,\n"
       "              \"gaussian parameters: actions < NUM_ACTIONS, a selectable cluster, W's diagonal > 0, ranges\");\n";
  s += "inline constexpr confidence::Gaussian<ModelConfidence, NUM_FEATURES, NUM_ACTIONS, NUM_CLUSTERS, W_FRAC_BITS> "
       "model{params, CONFIDENCE_MODE};\n\n";
  const auto rows = check_rows(n, max_checks);
  std::vector<std::size_t> actions;
  std::vector<double> confs;
  for (auto r : rows) {
    actions.push_back(act_double[r]);
    confs.push_back(conf_double[r]);
  }
  s += header_checks(f, rows, actions, confs);
  s += header_close(h.name);
  res.header = s;
  return res;
}

}  // namespace chat_train
