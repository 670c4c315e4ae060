// SPDX-License-Identifier: MIT
// confidence/tree.hpp: a flattened J48 (C4.5) tree, DTHAT / HAT (CHAT section 3): the state walks binary
// numeric splits `x[f] <= threshold` to a leaf whose confidence is the fraction of training data it classifies
// correctly. Nodes are 8 bytes in pre-order (left child = i + 1, right child stored), so the walk is a bounded
// loop: it follows only children after the current node, so it stops within NUM_NODES steps even on corrupt
// data, and validate_tree() proves at compile time that every child lies after its parent. Comparisons are on
// raw Q16.16 integers (the grid the trainer fit on), so the fixed and the Real instantiation agree exactly.
// A Tree validates its nodes once, at construction (at compile time for a header's constexpr model); a valid
// tree is walked without index checks (Cortex-M: 7 instructions to a left child, 9 to a right one), any other with
// the checked walk.
// Cost: one convert (of the feature the node tests) and one compare per level, no heap.
#pragma once

#include "chatrl/confidence/model.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/model_format.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace chatrl::confidence {

inline constexpr std::uint16_t TREE_LEAF = 0xFFFF;

/// One node. Decision: feature < NUM_FEATURES, value = threshold (raw Q16.16), next = right child (the
/// `x > threshold` side). Leaf: feature = TREE_LEAF, value = confidence (raw Q1.30), next = action id.
struct TreeNode {
  std::int32_t value;
  std::uint16_t feature;
  std::uint16_t next;
};
static_assert(sizeof(TreeNode) == 8, "a tree node is 8 bytes: int32 value, uint16 feature, uint16 next");

/// Checks a node array: indices, children after parents (so every walk ends), actions, confidences.
template <std::size_t NumFeatures, std::size_t NumActions, std::size_t NumNodes>
constexpr ModelStatus validate_tree(const std::array<TreeNode, NumNodes>& nodes) noexcept {
  if (NumNodes == 0 || NumNodes > 0xFFFF) return ModelStatus::shape_mismatch;
  for (std::size_t i = 0; i < NumNodes; ++i) {
    const TreeNode& n = nodes[i];
    if (n.feature == TREE_LEAF) {
      if (n.next >= NumActions) return ModelStatus::action_index;
      if (n.value < 0 || n.value > MODEL_CONFIDENCE_ONE_RAW) return ModelStatus::confidence_range;
    } else {
      if (n.feature >= NumFeatures) return ModelStatus::feature_index;
      if (i + 1 >= NumNodes || n.next <= i + 1 || n.next >= NumNodes) return ModelStatus::child_index;
    }
  }
  return ModelStatus::ok;
}

namespace detail {

/// The walk, on whatever gives raw Q16.16 feature j (`read(j)`): the leaf reached in nodes[0..num_nodes).
/// Only the feature a node tests is read (and converted), once per level. Bounded: the node index strictly
/// grows and stays below num_nodes, so at most num_nodes steps; a corrupt index ends the walk.
template <class Read>
constexpr std::size_t tree_walk(const TreeNode* nodes, std::size_t num_nodes, std::size_t num_features,
                                const Read& read) noexcept {
  if (num_nodes == 0) return 0;
  std::size_t i = 0;
  while (nodes[i].feature < num_features) {  // else a leaf (or a corrupt index: treated as a leaf)
    const TreeNode& n = nodes[i];
    std::size_t to = i + 1;
    if (read(n.feature) > n.value) {
      to = n.next;
      if (to <= i) break;
    }
    if (to >= num_nodes) break;  // i < to < num_nodes on every step: at most num_nodes - 1 steps
    i = to;
  }
  return i;
}

/// The walk of a tree validate_tree accepted: every decision node's feature is < num_features and both
/// children lie after it inside the array, so the node pointer strictly grows and stays in bounds, and the
/// walk needs no checks: per level one feature load, one compare and the step (valid trees only). The threshold
/// load steps the pointer to the left child (one post-indexed LDR), and only the right child, a branch away,
/// reads `next`: GCC -Os if-converted the old `n = cond ? nodes + n->next : n + 1` into 10 instructions a level.
template <class Read>
constexpr std::size_t tree_walk_validated(const TreeNode* nodes, std::size_t num_features, const Read& read) noexcept {
  const TreeNode* n = nodes;
  while (n->feature < num_features) {
    const std::int32_t threshold = n->value;
    const auto v = read(n->feature);
    ++n;
    if (v > threshold) n = nodes + n[-1].next;
  }
  return static_cast<std::size_t>(n - nodes);
}

/// Size-erased walk (host tools evaluate run-time-sized trees with the device's code): the leaf that raw
/// Q16.16 inputs xr reach in nodes[0..num_nodes).
constexpr std::size_t tree_leaf_raw(const TreeNode* nodes, std::size_t num_nodes, std::size_t num_features,
                                    const std::int32_t* xr) noexcept {
  return tree_walk(nodes, num_nodes, num_features, [xr](std::size_t j) { return xr[j]; });
}

}  // namespace detail

template <class Conf, std::size_t NumFeatures, std::size_t NumActions, std::size_t NumNodes>
class Tree {
  static_assert(NumFeatures >= 1 && NumFeatures < TREE_LEAF, "a tree reads 1..65534 features (uint16 index)");
  static_assert(NumActions >= 1 && NumActions <= 0xFFFF, "leaf actions are uint16");
  static_assert(NumNodes >= 1 && NumNodes <= 0xFFFF, "child indices are uint16");

 public:
  using Confidence = Conf;
  using Nodes = std::array<TreeNode, NumNodes>;
  static constexpr std::size_t NUM_FEATURES = NumFeatures;
  static constexpr std::size_t NUM_ACTIONS = NumActions;
  static constexpr std::size_t NUM_NODES = NumNodes;

  /// Validates the nodes once (validate_tree); they must not change afterwards (a header's are constexpr).
  constexpr explicit Tree(const Nodes& nodes) noexcept
      : nodes_(nodes), valid_(validate_tree<NumFeatures, NumActions>(nodes) == ModelStatus::ok) {}

  /// The leaf's action and confidence. Total: a corrupt array still ends within NUM_NODES steps and yields an
  /// action < NUM_ACTIONS and a confidence in [0, 1].
  template <class S>
  constexpr Prediction<Conf> predict(const std::array<S, NumFeatures>& x) const noexcept {
    if (valid_) {  // a valid leaf holds an action < NUM_ACTIONS and a confidence in [0, 1]: no clamps either
      const TreeNode& n = nodes_[detail::tree_walk_validated(nodes_.data(), NumFeatures, reader(x))];
      return {std::size_t{n.next}, confidence_of(n.value)};
    }
    return leaf_prediction(nodes_[detail::tree_walk(nodes_.data(), NumNodes, NumFeatures, reader(x))]);
  }

  /// Index of the leaf x reaches (for tests and for the host's leaf statistics).
  template <class S>
  constexpr std::size_t leaf_index(const std::array<S, NumFeatures>& x) const noexcept {
    if (valid_) return detail::tree_walk_validated(nodes_.data(), NumFeatures, reader(x));
    return detail::tree_walk(nodes_.data(), NumNodes, NumFeatures, reader(x));
  }

  /// Whether the nodes passed validate_tree (then predict takes the unchecked walk).
  constexpr bool valid() const noexcept { return valid_; }

  constexpr const Nodes& nodes() const noexcept { return nodes_; }

 private:
  template <class S>
  static constexpr auto reader(const std::array<S, NumFeatures>& x) noexcept {
    return [&x](std::size_t j) { return chatrl::detail::model_input_raw(x[j]); };
  }

  /// Raw Q1.30 as Conf; the models' own type takes the raw value as it is (no convert call at -Os).
  static constexpr Conf confidence_of(std::int32_t raw) noexcept {
    if constexpr (std::is_same_v<Conf, ModelConfidence>) {
      return Conf::from_raw(raw);
    } else {
      return convert<Conf>(Fixed<std::int32_t, MODEL_CONFIDENCE_FRAC_BITS>::from_raw(raw));
    }
  }

  static constexpr Prediction<Conf> leaf_prediction(const TreeNode& n) noexcept {
    const std::size_t action = n.feature == TREE_LEAF && n.next < NumActions ? std::size_t{n.next} : 0;
    std::int32_t c = n.feature == TREE_LEAF ? n.value : 0;
    if (c < 0) c = 0;
    if (c > MODEL_CONFIDENCE_ONE_RAW) c = MODEL_CONFIDENCE_ONE_RAW;
    return {action, confidence_of(c)};
  }

  const Nodes& nodes_;
  bool valid_;
};

}  // namespace chatrl::confidence
