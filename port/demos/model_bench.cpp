// SPDX-License-Identifier: MIT
// model_bench.cpp: the cost of one confidence-model decision (bench/mcu/insn-count.sh --program model-bench). Each
// call runs in a chatrl_bench_begin()/end() window after a "bench <label>" line: gphat_predict (Keepaway GPHAT,
// models/keepaway_gphat.hpp, 27 full-covariance Gaussians) and its parts gphat_score_cluster (one unpruned g_c(x)) and
// gphat_decide (27 exps, one divide); ppr_gphat_<branch> (Ppr::select with it, phi0 = PhiD = 0.999, a0 = Hold;
// branch model / a0 / q); tree_predict (Keepaway J48, models/keepaway_tree.hpp, same demonstration), again as
// tree_depth_<d> by the decision nodes walked; mlp_predict (Mario int8 MLP 27-50-50-12, models/mario_mlp.hpp).
// States: keepaway_tree.hpp's 128 check vectors (Keepaway), mario_mlp.hpp's 64 (Mario). Outside the windows every
// model is checked against its header's check vectors; integers only, so ctest diffs host and MCU output
// (mcu:<cpu>:model-bench); exit 0 when all checks agree. Flash 42 KiB (parameters and checks), no static RAM.
#include <array>
#include <chatrl/confidence/gaussian.hpp>
#include <chatrl/confidence/tree.hpp>
#include <chatrl/fixed.hpp>
#include <chatrl/port/io.hpp>
#include <chatrl/ppr.hpp>
#include <chatrl/rng.hpp>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "models/keepaway_gphat.hpp"
#include "models/keepaway_tree.hpp"
#include "models/mario_mlp.hpp"

namespace {

using chatrl::port::measure;  // one counting window per call, announced by "bench <label>"

namespace gm = chatrl::models::keepaway_gphat;
namespace kt = chatrl::models::keepaway_tree;
namespace mm = chatrl::models::mario_mlp;

using S = chatrl::Q16_16;
using P = chatrl::Probability;
using KState = std::array<S, gm::NUM_FEATURES>;
using MState = std::array<S, mm::NUM_FEATURES>;

static_assert(gm::NUM_FEATURES == kt::NUM_FEATURES && gm::NUM_ACTIONS == kt::NUM_ACTIONS,
              "both Keepaway models read the 13 state variables and answer Hold / Pass1 / Pass2");
static_assert(mm::NUM_FEATURES == 27 && mm::NUM_ACTIONS == 12 && mm::HIDDEN1 == 50 && mm::HIDDEN2 == 50,
              "the Mario MLP is 27-50-50-12");

constexpr std::uint64_t SEED = 20170519;
constexpr std::uint32_t CALIBRATION_WINDOWS = 4;
constexpr std::size_t MAX_DEPTH = 16;
constexpr const char* DEPTH_LABEL[MAX_DEPTH + 1] = {
    "tree_depth_0",  "tree_depth_1",  "tree_depth_2",  "tree_depth_3",  "tree_depth_4",  "tree_depth_5",
    "tree_depth_6",  "tree_depth_7",  "tree_depth_8",  "tree_depth_9",  "tree_depth_10", "tree_depth_11",
    "tree_depth_12", "tree_depth_13", "tree_depth_14", "tree_depth_15", "tree_depth_16"};

template <std::size_t N>
std::array<S, N> state_of(const std::int32_t (&raw)[N]) noexcept {
  std::array<S, N> x{};
  for (std::size_t j = 0; j < N; ++j) x[j] = S::from_raw(raw[j]);
  return x;
}

/// Decision nodes walked from the root to the leaf x reaches (the walk of tree.hpp, outside the window).
std::size_t tree_depth(const KState& x) noexcept {
  std::size_t i = 0, depth = 0;
  for (std::size_t step = 0; step < kt::NUM_NODES; ++step) {
    const chatrl::confidence::TreeNode& n = kt::nodes[i];
    if (n.feature >= kt::NUM_FEATURES) break;
    i = x[n.feature].raw() <= n.value ? i + 1 : std::size_t{n.next};
    ++depth;
  }
  return depth;
}

std::int64_t abs64(std::int64_t v) noexcept { return v < 0 ? -v : v; }

/// Every check vector of a header through its model: how many actions agree, the largest confidence error.
template <class Model, std::size_t NF, std::size_t NC>
void check_model(const char* name, const Model& model, const std::int32_t (&input)[NC][NF],
                 const std::uint16_t (&action)[NC], const std::int32_t (&confidence)[NC], std::uint32_t& agree,
                 std::int64_t& max_err) noexcept {
  agree = 0;
  max_err = 0;
  for (std::size_t i = 0; i < NC; ++i) {
    const auto pred = model.predict(state_of(input[i]));
    if (pred.action == action[i]) ++agree;
    const std::int64_t err = abs64(std::int64_t{pred.confidence.raw()} - confidence[i]);
    if (err > max_err) max_err = err;
  }
  chatrl::port::Line{}
      .text("check ")
      .text(name)
      .text(" vectors ")
      .uint(NC)
      .text(" agree ")
      .uint(agree)
      .text(" max_confidence_error_raw ")
      .sint(max_err)
      .end();
}

}  // namespace

int main() {
  for (std::uint32_t i = 0; i < CALIBRATION_WINDOWS; ++i) measure("empty", [] {});

  // The checks first (outside any window): the benchmarked calls must be the right ones.
  std::uint32_t gphat_agree = 0, tree_agree = 0, mlp_agree = 0;
  std::int64_t gphat_err = 0, tree_err = 0, mlp_err = 0;
  check_model("gphat", gm::model, gm::check_input_raw, gm::check_action, gm::check_confidence_raw, gphat_agree,
              gphat_err);
  check_model("tree", kt::model, kt::check_input_raw, kt::check_action, kt::check_confidence_raw, tree_agree, tree_err);
  check_model("mlp", mm::model, mm::check_input_raw, mm::check_action, mm::check_confidence_raw, mlp_agree, mlp_err);

  // GPHAT: the whole prediction, then its two parts.
  std::uint64_t gphat_sum = 0;
  for (std::size_t i = 0; i < kt::NUM_CHECKS; ++i) {
    const KState x = state_of(kt::check_input_raw[i]);
    measure("gphat_predict", [&] {
      auto pred = gm::model.predict(x);
      chatrl::port::do_not_optimize(pred);
      gphat_sum += pred.action + static_cast<std::uint32_t>(pred.confidence.raw());
    });
  }
  namespace cd = chatrl::confidence::detail;
  std::array<std::int32_t, gm::NUM_FEATURES> xr{}, scratch{};
  const cd::GaussianView view = gm::model.view();
  constexpr std::size_t TRI = gm::NUM_FEATURES * (gm::NUM_FEATURES + 1) / 2;
  for (std::size_t i = 0; i < kt::NUM_CHECKS; i += 16) {
    for (std::size_t j = 0; j < gm::NUM_FEATURES; ++j) xr[j] = kt::check_input_raw[i][j];
    for (std::size_t c = 0; c < gm::NUM_CLUSTERS; c += 6) {
      measure("gphat_score_cluster", [&] {  // one full (unpruned) g_c(x), as predict computes it
        std::int64_t g =
            cd::gaussian_score_core<true>(std::integral_constant<std::size_t, gm::NUM_FEATURES>{},
                                          std::integral_constant<int, cd::gaussian_shift(gm::W_FRAC_BITS)>{},
                                          &gm::params.mean_raw[c * gm::NUM_FEATURES], &gm::params.whiten_raw[c * TRI],
                                          gm::params.log_weight_raw[c], xr.data(), scratch.data(), INT64_MIN);
        chatrl::port::do_not_optimize(g);
      });
    }
  }
  for (std::size_t i = 0; i < kt::NUM_CHECKS; i += 4) {
    const auto g = gm::model.log_scores_raw(state_of(kt::check_input_raw[i]));
    measure("gphat_decide", [&] {
      std::size_t action = 0;
      std::int32_t confidence = 0;
      cd::gaussian_decide_raw(view, g.data(), action, confidence);
      chatrl::port::do_not_optimize(action);
      chatrl::port::do_not_optimize(confidence);
    });
  }

  // PPR with GPHAT (CHAT, Algorithm 1): the paper's phi0 = PhiD = 0.999, a0 = Hold, epsilon 0.1; Q-values from
  // their own stream. A copy of PPR and its generator tells the branch before the measured call.
  chatrl::Ppr<P, P> ppr({P::from_ratio(999, 1000), P::from_ratio(999, 1000), P::from_raw(gm::info.threshold_raw), 0,
                         P::from_ratio(1, 10)});
  chatrl::Pcg32 ppr_rng(SEED);
  chatrl::Pcg32 q_rng(SEED + 1);
  std::uint64_t ppr_sum = 0;
  for (std::size_t i = 0; i < kt::NUM_CHECKS; ++i) {
    const KState x = state_of(kt::check_input_raw[i]);
    std::array<S, gm::NUM_ACTIONS> q{};
    for (S& v : q) v = S::from_raw(static_cast<std::int32_t>(q_rng.below(1U << 20)) - (1 << 19));
    chatrl::PprBranch branch{};
    {
      auto dry = ppr;
      auto dry_rng = ppr_rng;
      static_cast<void>(dry.select(gm::model, x, q, dry_rng, branch));
    }
    const char* label = branch == chatrl::PprBranch::model            ? "ppr_gphat_model"
                        : branch == chatrl::PprBranch::default_action ? "ppr_gphat_a0"
                                                                      : "ppr_gphat_q";
    measure(label, [&] {
      std::size_t action = ppr.select(gm::model, x, q, ppr_rng, branch);
      chatrl::port::do_not_optimize(action);
      ppr_sum += action;
    });
  }

  // The tree: every state, then the same states labelled by depth.
  std::array<std::uint32_t, MAX_DEPTH + 1> depth_count{};
  std::uint64_t tree_sum = 0;
  for (std::size_t i = 0; i < kt::NUM_CHECKS; ++i) {
    const KState x = state_of(kt::check_input_raw[i]);
    measure("tree_predict", [&] {
      auto pred = kt::model.predict(x);
      chatrl::port::do_not_optimize(pred);
      tree_sum += pred.action;
    });
  }
  for (std::size_t i = 0; i < kt::NUM_CHECKS; ++i) {
    const KState x = state_of(kt::check_input_raw[i]);
    std::size_t d = tree_depth(x);
    if (d > MAX_DEPTH) d = MAX_DEPTH;
    ++depth_count[d];
    measure(DEPTH_LABEL[d], [&] {
      auto pred = kt::model.predict(x);
      chatrl::port::do_not_optimize(pred);
    });
  }

  // The Mario MLP.
  std::uint64_t mlp_sum = 0;
  for (std::size_t i = 0; i < mm::NUM_CHECKS; ++i) {
    const MState x = state_of(mm::check_input_raw[i]);
    measure("mlp_predict", [&] {
      auto pred = mm::model.predict(x);
      chatrl::port::do_not_optimize(pred);
      mlp_sum += pred.action + static_cast<std::uint32_t>(pred.confidence.raw());
    });
  }

  chatrl::port::Line line{};
  line.text("tree_depths");
  for (std::size_t d = 0; d <= MAX_DEPTH; ++d)
    if (depth_count[d] != 0) line.text(" ").uint(d).text(":").uint(depth_count[d]);
  line.end();
  const chatrl::PprCounts& c = ppr.counts();
  chatrl::port::Line{}
      .text("sums gphat ")
      .uint(gphat_sum)
      .text(" ppr ")
      .uint(ppr_sum)
      .text(" tree ")
      .uint(tree_sum)
      .text(" mlp ")
      .uint(mlp_sum)
      .text(" ppr_model ")
      .uint(c.model)
      .text(" ppr_default ")
      .uint(c.default_action)
      .text(" ppr_explore ")
      .uint(c.explore)
      .text(" ppr_exploit ")
      .uint(c.exploit)
      .end();
  const bool ok =
      gphat_agree == gm::NUM_CHECKS && tree_agree == kt::NUM_CHECKS && tree_err == 0 && mlp_agree == mm::NUM_CHECKS;
  return ok ? 0 : 1;
}
