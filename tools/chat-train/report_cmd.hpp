// SPDX-License-Identifier: MIT
// report_cmd.hpp: `chat-train report --in F`: the paper's Table 2 columns for a demonstration (CHAT section 6):
// single J48 tree depth and accuracy; "double DT" (one-vs-all J48 per classifier action, averaged) depth and
// accuracy; GPHAT clusters (mean EM k over the classifier actions) and accuracy. Accuracies are given on the
// training rows and by 10-fold cross-validation done as Weka's Evaluation.crossValidateModel does it
// (java.util.Random(1), randomize, stratify, trainCV/testCV), so the J48 CV figure matches Weka's -t output.
#pragma once

#include "args.hpp"

#include "chatrl/train/fit_common.hpp"
#include "chatrl/train/gaussian_fit.hpp"
#include "chatrl/train/tree_fit.hpp"

#include <chrono>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

namespace chat_train {

/// Weka's Instances.stratify(folds) on an index vector with classes y.
inline void stratify(std::vector<std::size_t>& idx, const std::vector<int>& y, std::size_t folds) {
  std::size_t index = 1;
  while (index < idx.size()) {
    const int c1 = y[idx[index - 1]];
    for (std::size_t j = index; j < idx.size(); ++j)
      if (y[idx[j]] == c1) {
        std::swap(idx[index], idx[j]);
        ++index;
      }
    ++index;
  }
  std::vector<std::size_t> out;
  for (std::size_t start = 0; out.size() < idx.size(); ++start)
    for (std::size_t j = start; j < idx.size(); j += folds) out.push_back(idx[j]);
  idx = out;
}

/// 10-fold (or `folds`) cross-validated accuracy of J48 on data, Weka's procedure with seed 1.
inline double j48_cv_accuracy(const j48::Data& data, const j48::Options& o, std::size_t folds) {
  std::vector<std::size_t> idx(data.rows());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  em::JavaRandom rnd(1);
  em::randomize(idx, rnd);
  stratify(idx, data.y, folds);
  std::size_t correct = 0;
  for (std::size_t f = 0; f < folds; ++f) {
    std::size_t first = 0, count = 0;
    em::fold_bounds(idx.size(), folds, f, first, count);
    std::vector<std::size_t> train, test;
    for (std::size_t i = 0; i < idx.size(); ++i) (i >= first && i < first + count ? test : train).push_back(idx[i]);
    em::randomize(train, rnd);
    j48::Data td;
    td.num_features = data.num_features;
    td.num_classes = data.num_classes;
    td.feature_names = data.feature_names;
    for (auto r : train) {
      td.x.insert(td.x.end(), data.x.begin() + static_cast<long>(r * data.num_features),
                  data.x.begin() + static_cast<long>((r + 1) * data.num_features));
      td.y.push_back(data.y[r]);
    }
    const j48::J48 tree(std::move(td), o);
    for (auto r : test)
      if (static_cast<int>(tree.classify(&data.x[r * data.num_features])) == data.y[r]) ++correct;
  }
  return static_cast<double>(correct) / static_cast<double>(data.rows());
}

inline const std::vector<OptionSpec>& report_options() {
  static const std::vector<OptionSpec> o = {
      {"in", false, "demonstration (.csv chatrl-demo v1 or .arff)"},
      {"actions", false, "classifier actions for double DT and GPHAT (default: all but the most frequent)"},
      {"folds", false, "cross-validation folds (default 10)"},
  };
  return o;
}

inline std::string pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f%%", 100 * v);
  return b;
}

inline int cmd_report(const std::vector<std::string>& argv, std::ostream& out, std::ostream&) {
  const Args args(argv, report_options());
  if (args.help()) {
    out << usage_text("chat-train report --in F [--actions A,B] [--folds 10]",
                      "Prints the paper's Table 2 columns (single DT, double DTs, GPHAT) for a demonstration.",
                      report_options());
    return 0;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const FitData f = prepare_fit_data(args.required("in"));
  const Demo& d = f.demo;
  require_two_classes(d, d.action, "action");
  const auto folds = static_cast<std::size_t>(args.integer("folds", 10, 2, 1000));
  std::vector<std::size_t> count(d.num_actions, 0);
  for (int a : d.action) ++count[static_cast<std::size_t>(a)];
  std::vector<int> classifiers;
  const std::string acts = args.get("actions");
  if (acts.empty()) {
    std::size_t major = 0;
    for (std::size_t a = 1; a < d.num_actions; ++a)
      if (count[a] > count[major]) major = a;
    for (std::size_t a = 0; a < d.num_actions; ++a)
      if (a != major && count[a] > 0) classifiers.push_back(static_cast<int>(a));
  } else {
    for (std::size_t pos = 0; pos <= acts.size();) {
      const std::size_t comma = std::min(acts.find(',', pos), acts.size());
      const std::string one = acts.substr(pos, comma - pos);
      if (one.empty() || one.find_first_not_of("0123456789") != std::string::npos || std::stoul(one) >= d.num_actions)
        throw Error("--actions needs comma-separated action ids < " + std::to_string(d.num_actions));
      classifiers.push_back(std::stoi(one));
      pos = comma + 1;
    }
  }
  // Single DT.
  const j48::Options jo;
  const j48::Data all = j48_data(d, -1);
  const j48::J48 single(all, jo);
  std::size_t ok = 0;
  for (std::size_t r = 0; r < d.rows(); ++r) ok += static_cast<int>(single.classify(d.row(r))) == d.action[r];
  const double single_train = static_cast<double>(ok) / static_cast<double>(d.rows());
  const double single_cv = j48_cv_accuracy(all, jo, folds);
  // Double DTs: one-vs-all per classifier action, averaged.
  double dd_depth = 0, dd_train = 0, dd_cv = 0;
  for (int a : classifiers) {
    const j48::Data bin = j48_data(d, a);
    const j48::J48 t(bin, jo);
    std::size_t c = 0;
    for (std::size_t r = 0; r < d.rows(); ++r) c += static_cast<int>(t.classify(d.row(r))) == bin.y[r];
    dd_depth += static_cast<double>(t.depth());
    dd_train += static_cast<double>(c) / static_cast<double>(d.rows());
    dd_cv += j48_cv_accuracy(bin, jo, folds);
  }
  const double nclass = classifiers.empty() ? 1 : static_cast<double>(classifiers.size());
  // GPHAT: classifiers for the chosen actions, background on.
  GaussianFitOptions go;
  go.actions = classifiers;
  HeaderContext h;
  h.name = "report";
  h.kind = "gaussian";
  std::string cov_note = "full covariance";
  GaussianFitResult g;
  try {
    g = fit_gaussian(f, go, h, 1);
  } catch (const Error&) {  // an action with fewer rows than features + 1: Weka's diagonal model instead
    go.full_covariance = false;
    cov_note = "diagonal covariance (an action has too few rows for a full one)";
    g = fit_gaussian(f, go, h, 1);
  }
  double k_mean = 0;
  for (int a : classifiers) k_mean += static_cast<double>(g.clusters_per_action[static_cast<std::size_t>(a)]);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::string cls;
  for (int a : classifiers) cls += (cls.empty() ? "" : ",") + std::to_string(a);
  char line[512];
  out << "demonstration " << d.source << ": domain=" << d.domain << ", " << d.rows() << " rows, " << d.num_features()
      << " features, " << d.num_actions << " actions; action counts";
  for (std::size_t a = 0; a < d.num_actions; ++a) out << (a ? "/" : " ") << count[a];
  out << "; classifier actions " << cls << "\n";
  out << "| single DT depth | accuracy (train / " << folds << "-fold CV) | double DTs depth | accuracy (train / CV) "
      << "| GPHAT clusters | accuracy (train) |\n|---|---|---|---|---|---|\n";
  std::snprintf(line, sizeof line, "| %zu | %s / %s | %.1f | %s / %s | %.1f | %s |\n", single.depth(),
                pct(single_train).c_str(), pct(single_cv).c_str(), dd_depth / nclass, pct(dd_train / nclass).c_str(),
                pct(dd_cv / nclass).c_str(), k_mean / nclass, pct(g.training_accuracy).c_str());
  out << line;
  std::snprintf(line, sizeof line,
                "(J48 -C 0.25 -M 2: %zu leaves; double DTs averaged over %zu trees; GPHAT %s, accuracy over the "
                "rows of the classifier actions; %.2f s)\n",
                single.num_leaves(), classifiers.size(), cov_note.c_str(), secs);
  out << line;
  return 0;
}

}  // namespace chat_train
