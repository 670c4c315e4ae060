// SPDX-License-Identifier: MIT
// confidence/tree.hpp: the unchecked walk a Tree takes for nodes validate_tree accepted equals the checked walk
// (detail::tree_walk) on random valid trees and random inputs, and a Tree of invalid nodes keeps the checked walk.
#include <array>
#include <catch2/catch.hpp>
#include <cstddef>
#include <cstdint>

#include "chatrl/confidence/tree.hpp"
#include "chatrl/model_format.hpp"
#include "support/splitmix.hpp"

namespace cf = chatrl::confidence;

namespace {

std::uint64_t next(std::uint64_t& s) { return chatrl::test::splitmix64(s); }

constexpr std::size_t NF = 5, NA = 3, NN = 31;

/// A random valid pre-order tree: node i is a leaf or a split whose right child lies in (i + 1, NN).
std::array<cf::TreeNode, NN> random_tree(std::uint64_t& s) {
  std::array<cf::TreeNode, NN> nodes{};
  for (std::size_t i = 0; i < NN; ++i) {
    cf::TreeNode& n = nodes[i];
    if (i + 2 >= NN || next(s) % 3 == 0) {
      n = {static_cast<std::int32_t>(next(s) % (chatrl::MODEL_CONFIDENCE_ONE_RAW + 1ULL)), cf::TREE_LEAF,
           static_cast<std::uint16_t>(next(s) % NA)};
    } else {
      n = {static_cast<std::int32_t>(static_cast<std::uint32_t>(next(s))) >> (next(s) % 20),
           static_cast<std::uint16_t>(next(s) % NF), static_cast<std::uint16_t>(i + 2 + next(s) % (NN - i - 2))};
    }
  }
  return nodes;
}

}  // namespace

TEST_CASE("tree: the unchecked walk of a valid tree reaches the checked walk's leaf", "[tree]") {
  std::uint64_t s = 2024;
  for (int t = 0; t < 300; ++t) {
    const auto nodes = random_tree(s);
    REQUIRE(cf::validate_tree<NF, NA>(nodes) == chatrl::ModelStatus::ok);
    const cf::Tree<chatrl::ModelConfidence, NF, NA, NN> tree(nodes);
    REQUIRE(tree.valid());
    for (int k = 0; k < 200; ++k) {
      std::array<chatrl::Q16_16, NF> x{};
      std::array<std::int32_t, NF> xr{};
      for (std::size_t j = 0; j < NF; ++j) {
        xr[j] = static_cast<std::int32_t>(static_cast<std::uint32_t>(next(s))) >> (next(s) % 20);
        x[j] = chatrl::Q16_16::from_raw(xr[j]);
      }
      const std::size_t checked = cf::detail::tree_leaf_raw(nodes.data(), NN, NF, xr.data());
      CAPTURE(t, k, checked);
      REQUIRE(cf::detail::tree_walk_validated(nodes.data(), NF, [&xr](std::size_t j) { return xr[j]; }) == checked);
      REQUIRE(tree.leaf_index(x) == checked);
      const auto p = tree.predict(x);
      REQUIRE(p.action == nodes[checked].next);
      REQUIRE(p.confidence.raw() == nodes[checked].value);
    }
  }
}

TEST_CASE("tree: a Tree of invalid nodes is not valid and keeps the bounded walk", "[tree]") {
  static constexpr std::array<cf::TreeNode, 3> cycle = {{{0, 0, 2}, {0, 0, 0}, {-5, cf::TREE_LEAF, 9}}};
  constexpr cf::Tree<chatrl::ModelConfidence, 2, 3, 3> t{cycle};
  static_assert(!t.valid(), "a child before its parent fails validate_tree");
  const auto p = t.predict(std::array<chatrl::Q16_16, 2>{chatrl::Q16_16::from_int(-1), chatrl::Q16_16::from_int(5)});
  CHECK(p.action < 3);
  CHECK(p.confidence.raw() >= 0);
}
