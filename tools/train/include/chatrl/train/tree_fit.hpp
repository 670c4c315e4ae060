// SPDX-License-Identifier: MIT
// tree_fit.hpp: `chat-train fit --model tree`: J48 (j48.hpp) on a demonstration, flattened into the pre-order
// TreeNode array of chatrl/confidence/tree.hpp and written as a constexpr header. Leaf confidence is the
// fraction of the leaf's (post-pruning) training weight in its majority class, DTHAT's "accuracy of the leaf"
// (Weka's distributionForInstance maximum). `--one-vs-all A` relabels the data A / rest (rest first, so a tie
// goes to rest) and exports, at every leaf, action A with confidence P(A | leaf): the per-action trees of the
// paper's "double DT" HAT, which PPR then thresholds like any other model. Host-only.
#pragma once

#include "chatrl/train/fit_common.hpp"
#include "chatrl/train/j48.hpp"

#include <chatrl/confidence/tree.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace chat_train {

struct TreeFitOptions {
  j48::Options j48;
  int one_vs_all = -1;  ///< -1: one multi-class tree
};

/// J48's view of a demonstration: classes = actions, or {rest, A} for one-vs-all.
inline j48::Data j48_data(const Demo& d, int one_vs_all) {
  j48::Data data;
  data.num_features = d.num_features();
  data.feature_names = d.feature_names;
  data.x = d.x;
  if (one_vs_all < 0) {
    data.num_classes = d.num_actions;
    data.y = d.action;
    for (std::size_t a = 0; a < d.num_actions; ++a)
      data.class_names.push_back(a < d.action_names.size() ? d.action_names[a] : std::to_string(a));
  } else {
    data.num_classes = 2;
    for (int a : d.action) data.y.push_back(a == one_vs_all ? 1 : 0);
    data.class_names = {"rest", std::to_string(one_vs_all)};
  }
  return data;
}

struct FlatTree {
  std::vector<chatrl::confidence::TreeNode> nodes;
  std::vector<std::string> comments;
};

/// Pre-order flattening; an empty leaf answers with its parent's whole distribution (Weka's rule).
inline FlatTree flatten(const j48::J48& tree, int one_vs_all, const Demo& d) {
  FlatTree out;
  struct Walker {
    const j48::J48& t;
    int ova;
    const Demo& d;
    FlatTree& out;
    std::string class_name(std::size_t c) const {
      return c < t.data().class_names.size() ? t.data().class_names[c] : std::to_string(c);
    }
    void leaf(const std::vector<double>& p, double n, double wrong) {
      std::size_t best = 0;
      for (std::size_t c = 1; c < p.size(); ++c)
        if (p[c] > p[best]) best = c;
      chatrl::confidence::TreeNode node{};
      node.feature = chatrl::confidence::TREE_LEAF;
      double conf = p[best];
      if (ova >= 0) {
        node.next = static_cast<std::uint16_t>(ova);
        conf = p[1];
      } else {
        node.next = static_cast<std::uint16_t>(best);
      }
      node.value = confidence_raw(conf);
      out.comments.push_back("leaf " + class_name(best) + " (" + comment_number(n) + "/" + comment_number(wrong) +
                             ") confidence " + comment_number(conf));
      out.nodes.push_back(node);
    }
    void visit(const j48::Node& n, const j48::Node* parent, std::size_t bag) {
      if (n.leaf) {
        if (n.empty || j48::eq(n.dist.total, 0)) {
          leaf(parent != nullptr ? j48::J48::bag_prob(parent->dist, bag) : std::vector<double>(t.data().num_classes, 0.0),
               0, 0);
        } else {
          std::vector<double> p(n.dist.per_class.size());
          for (std::size_t c = 0; c < p.size(); ++c) p[c] = n.dist.per_class[c] / n.dist.total;
          leaf(p, n.dist.total, n.dist.num_incorrect());
        }
        return;
      }
      const std::size_t me = out.nodes.size();
      const auto f = static_cast<std::size_t>(n.split.att);
      std::int32_t raw = 0;
      to_q16(n.split.point, raw);
      out.nodes.push_back({raw, static_cast<std::uint16_t>(f), 0});
      out.comments.push_back(d.feature_names[f] + " <= " + comment_number(n.split.point));
      visit(*n.sons[0], &n, 0);
      out.nodes[me].next = static_cast<std::uint16_t>(out.nodes.size());
      visit(*n.sons[1], &n, 1);
    }
  };
  Walker w{tree, one_vs_all, d, out};
  w.visit(tree.root(), nullptr, 0);
  return out;
}

struct TreeFitResult {
  std::string header;
  std::size_t num_nodes = 0, num_leaves = 0, depth = 0;
  double training_accuracy = 0;  ///< of the trainer's tree (one-vs-all: of the binary A / rest decision)
  std::size_t rows = 0;
};

inline TreeFitResult fit_tree(const FitData& f, const TreeFitOptions& o, HeaderContext h, std::size_t max_checks) {
  const Demo& d = f.demo;
  if (o.one_vs_all >= static_cast<int>(d.num_actions))
    throw Error("--one-vs-all " + std::to_string(o.one_vs_all) + " is not an action id (actions=" +
                std::to_string(d.num_actions) + ")");
  const j48::Data data = j48_data(d, o.one_vs_all);
  require_two_classes(d, data.y, o.one_vs_all < 0 ? "action" : "class");
  const j48::J48 tree(data, o.j48);
  const FlatTree flat = flatten(tree, o.one_vs_all, d);
  if (flat.nodes.size() > 0xFFFE) throw Error("the tree has " + std::to_string(flat.nodes.size()) + " nodes; format 1 holds at most 65534");

  TreeFitResult res;
  res.num_nodes = flat.nodes.size();
  res.num_leaves = tree.num_leaves();
  res.depth = tree.depth();
  res.rows = d.rows();
  std::size_t correct = 0;
  for (std::size_t r = 0; r < d.rows(); ++r)
    if (static_cast<int>(tree.classify(d.row(r))) == data.y[r]) ++correct;
  res.training_accuracy = static_cast<double>(correct) / static_cast<double>(d.rows());

  const auto rows = check_rows(d.rows(), max_checks);
  std::vector<std::size_t> actions;
  std::vector<double> confs;
  for (auto r : rows) {
    const auto p = tree.distribution(d.row(r));
    const std::size_t c = tree.classify(d.row(r));
    if (o.one_vs_all >= 0) {
      actions.push_back(static_cast<std::size_t>(o.one_vs_all));
      confs.push_back(p[1]);
    } else {
      actions.push_back(c);
      confs.push_back(p[c]);
    }
  }

  std::string summary = "// J48 (Weka 3.6 defaults: -C " + comment_number(o.j48.confidence) + " -M " +
                        comment_number(o.j48.min_objects) + (o.j48.subtree_raising ? "" : " -S") +
                        (o.j48.prune ? "" : " -U") + ")" +
                        (o.one_vs_all >= 0 ? ", one-vs-all for action " + std::to_string(o.one_vs_all) : "") + ": " +
                        std::to_string(res.num_leaves) + " leaves, " + std::to_string(res.num_nodes) + " nodes, depth " +
                        std::to_string(res.depth) + ", training accuracy " + comment_number(res.training_accuracy) +
                        ".\n";
  std::string s = header_preamble(h, d, "confidence/tree.hpp", summary);
  s += "inline constexpr std::size_t NUM_NODES = " + std::to_string(flat.nodes.size()) + ";\n";
  s += "inline constexpr int ONE_VS_ALL_ACTION = " + std::to_string(o.one_vs_all) + ";  // -1: multi-class\n";
  s += "// {value, feature, next}: decision {threshold raw Q16.16, feature, right child}; leaf {confidence raw Q1.30,\n";
  s += "// TREE_LEAF, action}. Left child = next node.\n";
  s += "inline constexpr std::array<confidence::TreeNode, NUM_NODES> nodes = {{\n";
  for (std::size_t i = 0; i < flat.nodes.size(); ++i) {
    const auto& n = flat.nodes[i];
    s += "    {" + std::to_string(n.value) + ", " +
         (n.feature == chatrl::confidence::TREE_LEAF ? std::string("confidence::TREE_LEAF") : std::to_string(n.feature)) +
         ", " + std::to_string(n.next) + "},  // " + std::to_string(i) + ": " + flat.comments[i] + "\n";
  }
  s += "}};\n";
  s += "static_assert(confidence::validate_tree<NUM_FEATURES, NUM_ACTIONS>(nodes) == ModelStatus::ok,\n"
       "              \"tree nodes: features < NUM_FEATURES, children after parents and inside the array, actions < "
       "NUM_ACTIONS, confidences in [0, 1]\");\n";
  s += "inline constexpr confidence::Tree<ModelConfidence, NUM_FEATURES, NUM_ACTIONS, NUM_NODES> model{nodes};\n\n";
  s += header_checks(f, rows, actions, confs);
  s += header_close(h.name);
  res.header = s;
  return res;
}

}  // namespace chat_train
