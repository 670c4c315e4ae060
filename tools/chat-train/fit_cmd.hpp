// SPDX-License-Identifier: MIT
// fit_cmd.hpp: `chat-train fit --model tree|gaussian|mlp --in F --out HEADER [--name NAME] [options]`. Reads and
// validates the demonstration, fits, writes the header through HEADER.tmp and a rename, and prints a
// one-paragraph report on stdout (sizes, accuracies, agreement, regularised features). The model name defaults
// to HEADER's file name stem. With its defaults it fits every demonstration `record` and `play` write: a
// Gaussian's action too rare for a full covariance turns the model diagonal (--covariance auto), with one
// warning line on stderr and a note in the header. Host-only.
#pragma once

#include "args.hpp"

#include "chatrl/train/fit_common.hpp"
#include "chatrl/train/gaussian_fit.hpp"
#include "chatrl/train/mlp_fit.hpp"
#include "chatrl/train/tree_fit.hpp"

#include <cctype>
#include <cstddef>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace chat_train {

inline const std::vector<OptionSpec>& fit_options() {
  static const std::vector<OptionSpec> o = {
      {"model", false, "tree | gaussian | mlp"},
      {"in", false, "training demonstration (.csv chatrl-demo v1 or .arff)"},
      {"out", false, "generated header (written via OUT.tmp, then renamed)"},
      {"name", false, "model name: the namespace chatrl::models::<name> (a C++ identifier; default: OUT's file name "
                      "stem, each run of '-', '.' and other non-identifier characters as one '_')"},
      {"threshold", false, "default confidence threshold recorded in info (tree 0.85, gaussian 0.9/mario 0.8, mlp 0.6)"},
      {"checks", false, "number of check vectors (evenly spaced training rows; 0 = every row, the default)"},
      {"confidence-factor", false, "tree: J48 -C pruning confidence (default 0.25)"},
      {"min-objects", false, "tree: J48 -M minimum instances per leaf (default 2)"},
      {"no-raising", true, "tree: J48 -S, no subtree raising"},
      {"unpruned", true, "tree: J48 -U, no pruning"},
      {"one-vs-all", false, "tree: action A against the rest (the paper's double-DT HAT trees)"},
      {"actions", false, "gaussian: comma-separated actions that get classifiers (default all; Keepaway: 1,2)"},
      {"background", false, "gaussian: on (default): other actions' clusters stay in the posterior; off: dropped"},
      {"covariance", false, "gaussian: auto (default: full, or diagonal for every action when one has fewer rows "
                            "than features + 1, and then no classifier for an action with 1 row), full (refuses "
                            "such an action) or diagonal (Weka EM's own)"},
      {"confidence", false, "gaussian: posterior_cluster (default), posterior_action, literal_softmax, literal_raw"},
      {"min-std", false, "gaussian: absolute ridge floor on a std-dev (default 0.00390625 = 2^-8)"},
      {"min-std-rel", false, "gaussian: ridge floor relative to the feature's std-dev (default 0.01)"},
      {"clusters", false, "gaussian: EM -N, clusters per action (default -1: 10-fold CV, Weka's default)"},
      {"max-clusters", false, "gaussian: cap on the CV search (default 64; Weka 3.6 has none)"},
      {"epochs", false, "mlp: training epochs (default 300)"},
      {"learning-rate", false, "mlp: Adam step size (default 0.005)"},
      {"seed", false, "gaussian: EM -S seed (default 100); mlp: initialisation seed (default 1)"},
  };
  return o;
}

inline std::string fit_usage() {
  return usage_text("chat-train fit --model tree|gaussian|mlp --in F --out HEADER [--name NAME] [options]",
                    "Fits a confidence model to a demonstration and exports it as a constexpr C++ header.",
                    fit_options());
}

inline std::string command_line(const std::vector<std::string>& argv) {
  std::string s = "chat-train fit";
  for (const auto& a : argv) s += " " + a;
  return s;
}

/// The model name --out gives when there is no --name: the file name without its last extension, each run of
/// characters outside [A-Za-z0-9_] as one '_' (models/keepaway-gphat.hpp -> keepaway_gphat).
inline std::string model_name_from_path(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string stem = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = stem.find_last_of('.');
  if (dot != std::string::npos && dot > 0) stem.resize(dot);
  std::string name;
  for (char c : stem) {
    if (std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_') {
      name += c;
    } else if (name.empty() || name.back() != '_') {
      name += '_';
    }
  }
  return name;
}

/// One line, located at the first row of the first action too rare for a full covariance: those actions, and
/// what --covariance auto fitted instead.
inline std::string sparse_warning(const Demo& d, const std::vector<int>& sparse, const GaussianFitResult& r) {
  std::string counts, skipped;
  for (int a : sparse) {
    std::size_t n = 0;
    for (int x : d.action) n += x == a ? 1 : 0;
    counts += (counts.empty() ? "" : ", ") + action_label(d, a) + " has " + std::to_string(n);
  }
  for (int a : r.skipped_actions) skipped += (skipped.empty() ? "" : ", ") + action_label(d, a);
  std::size_t first = 0;
  while (first < d.rows() && d.action[first] != sparse.front()) ++first;
  return d.source + ":" + std::to_string(first < d.rows() ? d.line[first] : 1) +
         ":1: warning: too few rows for a full covariance of " + std::to_string(d.num_features()) + " features (" +
         std::to_string(d.num_features() + 1) + "): action " + counts +
         "; fitted diagonal covariances for every action" +
         (skipped.empty() ? std::string() : ", no classifier for action " + skipped + " (a variance needs 2 rows)") +
         "; --covariance full refuses instead";
}

inline int cmd_fit(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  const Args args(argv, fit_options());
  if (args.help()) {
    out << fit_usage();
    return 0;
  }
  const std::string model = args.required("model");
  const std::string in = args.required("in");
  const std::string path = args.required("out");
  std::string name = args.get("name");
  if (!args.has("name")) {
    name = model_name_from_path(path);
    const std::string problem = model_name_problem(name);
    if (!problem.empty())
      throw Error("no --name, and --out '" + path + "' does not give one: its stem as a name, '" + name + "', " +
                  problem + "; pass --name NAME");
  }
  check_model_name(name);
  std::ostringstream summary;  // printed after the header is written
  std::string warning;         // likewise (stderr): a failed fit or write prints its one error line only
  if (model != "tree" && model != "gaussian" && model != "mlp")
    throw Error("--model must be tree, gaussian or mlp, got '" + model + "'");
  // An option of another model is a mistake, not a no-op: its help names the models it applies to ("tree: ...",
  // "gaussian: ...; mlp: ...").
  for (const OptionSpec& o : fit_options()) {
    if (!args.has(o.name)) continue;
    const auto tagged = [&](const std::string& m) {
      return o.help.rfind(m + ": ", 0) == 0 || o.help.find("; " + m + ": ") != std::string::npos;
    };
    std::string models;
    for (const char* m : {"tree", "gaussian", "mlp"})
      if (tagged(m)) models += (models.empty() ? "" : " or ") + std::string(m);
    if (!models.empty() && !tagged(model))
      throw Error("option '--" + o.name + "' applies to --model " + models + ", not " + model);
  }
  const auto checks = static_cast<std::size_t>(args.integer("checks", 0, 0, 10000000));
  const FitData f = prepare_fit_data(in);
  HeaderContext h;
  h.name = name;
  h.kind = model;
  h.input_path = in;
  h.input_sha256 = sha256_file(in);
  h.command = command_line(argv);
  double threshold = model == "tree" ? 0.85 : model == "mlp" ? 0.6 : (f.demo.domain == "mario" ? 0.8 : 0.9);
  threshold = args.number("threshold", threshold);
  if (!(threshold >= 0 && threshold <= 1)) throw Error("--threshold must be in [0, 1]");
  h.threshold_raw = confidence_raw(threshold);
  std::string header;
  if (model == "tree") {
    TreeFitOptions o;
    o.j48.confidence = args.number("confidence-factor", 0.25);
    if (!(o.j48.confidence > 0 && o.j48.confidence < 1)) throw Error("--confidence-factor must be in (0, 1)");
    o.j48.min_objects = static_cast<double>(args.integer("min-objects", 2, 1, 1000000));
    o.j48.subtree_raising = !args.has("no-raising");
    o.j48.prune = !args.has("unpruned");
    o.one_vs_all = static_cast<int>(args.integer("one-vs-all", -1, 0, 1 << 16));
    h.options = "-C " + comment_number(o.j48.confidence) + " -M " + comment_number(o.j48.min_objects) +
                (o.j48.subtree_raising ? "" : " -S") + (o.j48.prune ? "" : " -U") +
                (o.one_vs_all >= 0 ? " --one-vs-all " + std::to_string(o.one_vs_all) : "");
    const TreeFitResult r = fit_tree(f, o, h, checks);
    header = r.header;
    summary << "tree " << name << ": " << r.num_leaves << " leaves, " << r.num_nodes << " nodes, depth " << r.depth
        << ", training accuracy " << comment_number(100 * r.training_accuracy) << " % over " << r.rows << " rows\n";
  } else if (model == "gaussian") {
    GaussianFitOptions o;
    const std::string acts = args.get("actions");
    if (!acts.empty()) {
      std::size_t pos = 0;
      while (pos <= acts.size()) {
        const std::size_t comma = std::min(acts.find(',', pos), acts.size());
        const std::string one = acts.substr(pos, comma - pos);
        std::size_t used = 0;
        int a = -1;
        try {
          a = std::stoi(one, &used);
        } catch (...) {
          used = 0;
        }
        if (one.empty() || used != one.size()) throw Error("--actions needs comma-separated action ids, got '" + acts + "'");
        o.actions.push_back(a);
        pos = comma + 1;
      }
    }
    const std::string bg = args.get("background", "on");
    if (bg != "on" && bg != "off") throw Error("--background must be on or off");
    o.background = bg == "on";
    const std::string cov = args.get("covariance", "auto");
    if (cov != "auto" && cov != "full" && cov != "diagonal") throw Error("--covariance must be auto, full or diagonal");
    o.full_covariance = cov != "diagonal";
    // auto: full, unless an action that takes part is too rare for it; then chat-bench's fallback (EM's diagonal
    // Gaussians for every action, no classifier for an action seen once), except that a model left with no
    // classifier at all is still refused. info's options record the covariance fitted.
    const std::vector<int> sparse = cov == "auto" ? too_sparse_for_full_covariance(f.demo, o) : std::vector<int>{};
    if (!sparse.empty()) {
      o.diagonal_if_sparse = true;
      o.skip_sparse_actions = true;
      o.allow_never_confident = false;
    }
    const std::string fitted = cov == "auto" ? (sparse.empty() ? "full" : "diagonal") : cov;
    using GC = chatrl::confidence::GaussianConfidence;
    const std::string mode = args.get("confidence", "posterior_cluster");
    bool found = false;
    for (GC m : {GC::posterior_cluster, GC::posterior_action, GC::literal_softmax, GC::literal_raw})
      if (mode == chatrl::confidence::to_string(m)) {
        o.mode = m;
        found = true;
      }
    if (!found) throw Error("--confidence must be posterior_cluster, posterior_action, literal_softmax or literal_raw");
    o.min_std_abs = args.number("min-std", o.min_std_abs);
    o.min_std_rel = args.number("min-std-rel", o.min_std_rel);
    if (!(o.min_std_abs >= 1.0 / 65536 && o.min_std_abs < 1e4)) throw Error("--min-std must be in [2^-16, 1e4)");
    if (!(o.min_std_rel >= 0 && o.min_std_rel < 10)) throw Error("--min-std-rel must be in [0, 10)");
    o.em.num_clusters = static_cast<int>(args.integer("clusters", -1, -1, 1000));
    if (o.em.num_clusters == 0) throw Error("--clusters must be -1 (cross-validate) or >= 1");
    o.em.max_clusters = static_cast<std::size_t>(args.integer("max-clusters", 64, 1, 1000));
    o.em.seed = static_cast<std::int32_t>(args.integer("seed", 100, -2147483648LL, 2147483647LL));
    h.options = "--covariance " + fitted + " --confidence " + mode + " --background " + bg +
                (acts.empty() ? "" : " --actions " + acts) + " -N " + std::to_string(o.em.num_clusters) + " -S " +
                std::to_string(o.em.seed);
    const GaussianFitResult r = fit_gaussian(f, o, h, checks);
    header = r.header;
    if (!sparse.empty()) warning = sparse_warning(f.demo, sparse, r) + "\n";
    summary << "gaussian " << name << ": clusters per action [";
    for (std::size_t a = 0; a < r.clusters_per_action.size(); ++a) summary << (a ? ", " : "") << r.clusters_per_action[a];
    summary << "], " << r.model.clusters.size() << " Gaussians, W in Q" << r.q.w_frac << "; fixed vs double on " << r.rows
        << " rows: action agreement " << comment_number(100 * r.agreement) << " %, max |confidence error| "
        << comment_number(r.max_confidence_error) << "; training accuracy " << comment_number(100 * r.training_accuracy)
        << " %\n";
    for (const auto& note : r.notes) summary << "  " << note << "\n";
  } else {
    MlpFitOptions o;
    o.epochs = static_cast<int>(args.integer("epochs", 300, 1, 100000));
    o.learning_rate = args.number("learning-rate", 0.005);
    if (!(o.learning_rate > 0 && o.learning_rate < 1)) throw Error("--learning-rate must be in (0, 1)");
    o.seed = static_cast<std::int32_t>(args.integer("seed", 1, -2147483648LL, 2147483647LL));
    h.options = "--epochs " + std::to_string(o.epochs) + " --learning-rate " + comment_number(o.learning_rate) +
                " --seed " + std::to_string(o.seed);
    const MlpFitResult r = fit_mlp(f, o, h, checks);
    header = r.header;
    summary << "mlp " << name << ": training accuracy " << comment_number(100 * r.training_accuracy)
        << " %; int8 vs double on " << r.rows << " rows: argmax agreement " << comment_number(100 * r.agreement)
        << " %, max |probability error| " << comment_number(r.max_probability_error) << " (mean "
        << comment_number(r.mean_probability_error) << ")\n";
  }
  detail::write_file_atomically(path, header);
  err << warning;
  out << summary.str();  // only once the header is in place: a failed write prints nothing on stdout
  return 0;
}

}  // namespace chat_train
