// SPDX-License-Identifier: MIT
// drop.hpp: online confidence in the prior, learned from reward (DRoP, Wang & Taylor, IJCAI 2019), as a
// selector of the one agent (agent.hpp). CHAT follows a prior with a probability that decays on a schedule
// (Phi, PhiD) wherever its offline confidence clears a threshold; DRoP instead keeps, for every knowledge
// source k (each of K priors, and the agent's own Q as source K), a confidence value C_k(s) per state,
// learned by TD from the return that followed acting on that source, and follows whichever source has
// earned it. No Phi schedule, no threshold.
//
// What is known of DRoP (../shared/research/drop.md: its abstracts and a public reimplementation) fixes the
// shape; the rest is designed here, and each choice is a parameter where it matters:
//   - C_k(s) is linear in the agent's own tile features, one weight per tile and source (hashed into
//     the table's Memory weights per source; the reimplementation keys a dict on exact observations, which cannot work
//     in continuous states). The tables live outside the selector (DropTable, like SharedQ), so an MCU program
//     keeps them in .bss and the selector passed by value stays small.
//   - Hard decision: the source with the highest C_k(s); ties go to the priors, in order, so an untried state
//     (every C = 0) follows the first prior: the jumpstart CHAT gets from phi0 = 1. With probability explore a
//     uniformly random source instead: without it, in a task whose rewards are positive (Cartpole, Keepaway) a
//     prior that earns C > 0 would never let the agent's own source be tried. Soft decision: the
//     reimplementation's P(k) = (tanh(C_k / m) + 1) / sum_j (tanh(C_j / m) + 1), m = max_j |C_j(s)|, with tanh
//     on [-1, 1] by the continued fraction x (15 + x^2) / (15 + 6 x^2) (within 4e-4 of tanh there), the same
//     rational in fixed point and in the double reference.
//   - Update, after every decision, of the source that acted only:
//       C_k(s) += (beta / n) [r~ + gamma^tau B(s') - C_k(s)]   (r~ = r; the terminal target is r~ alone)
//     raw (DRoP's "DRU"), or confidence-weighted ("DCU"): r~ = c(s) r with c(s) the prior's offline CHAT
//     confidence where it acted (the agent's own source keeps r). B(s') is max_j C_j(s') (best_source: the value
//     of acting on s' with whichever source is best, Q-learning over sources: it makes every source's C the same
//     number), or C_k(s') (same_source: the reimplementation's, the return of following k; chat-bench's choice,
//     made on held-out seeds, bench/README.md "Reuse that pays").
//   - Known weakness, measured there: every C starts at 0, so in a task whose rewards are positive the source that
//     acts first earns confidence first and tends to keep the lead (a weak first prior is kept; an early random
//     pick of the agent's own source can drop a good prior). Optimistic initial confidences
//     (drop_optimistic_start) were measured against it: no start improved on zero beyond noise on the tuning
//     seeds, and the larger ones were clearly worse (bench/README.md).
//   - The agent's own confidence C_K: its own TD table (learned, as the reimplementation's CQ), or its own value
//     estimate max_a Q(s, a) (q_value: trained by every step whoever acted, so an agent that has learned to do
//     better than the prior somewhere takes over there; its table row is then unused).
//   - Where a prior is picked but gives no action (a model with no classifier for it), the agent's own source
//     acts. When its own source acts, the action is epsilon-greedy on Q (counted explore / exploit); a prior's
//     action is counted as a model decision, so the JSON fields are those of PPR.
//   - The main learner is untouched: it learns from every executed action at its own alpha (the
//     reimplementation also scales alpha by the prior's confidence; that is not done here).
//   - Asking for demonstrations (IJCAI's "selectively request additional demonstrations"): an optional Ask hook
//     sees each decision's confidences before the rule does and may answer with the demonstrator's own action;
//     that action is executed and credited to the first prior (the demonstrator's model), so C_0 learns the
//     return of following the demonstrator there. Which states ask, the budget and the refit of the model are the
//     hook's (host side, bench/asking.hpp). With NoAsk, the default, the hook is never called; the selector still
//     holds a null pointer and a 64-bit counter (cartpole-drop-demo on the M4: +16 B flash, +16 B RAM).
// Cost per decision: (K + 1) sums of n tile weights for the decision and one (same_source) or K + 1 (best_source)
// for the bootstrap, one model query when a prior acts, n adds for the update (M4: 3,602 instructions with
// Cartpole's 16 tiles and a GPHAT prior, cartpole-bench). Draws: hard one (two when exploring sources), soft
// one, plus the agent's own epsilon-greedy draws when its source acts. No heap, integer-only for Fixed weights.
#pragma once

#include "chatrl/agent.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/ppr.hpp"
#include "chatrl/rng.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

namespace chatrl {

enum class DropRule : std::uint8_t { hard, soft };
enum class DropUpdate : std::uint8_t { raw, confidence_weighted };
enum class DropBootstrap : std::uint8_t { best_source, same_source };
/// The agent's own confidence: a TD table of its own like a prior's (the reimplementation's CQ), or its value
/// estimate max_a Q(s, a), which every step trains whoever acted.
enum class DropOwn : std::uint8_t { learned, q_value };

template <class Unit>
struct DropParams {
  DropRule rule = DropRule::hard;
  DropUpdate update = DropUpdate::raw;
  Unit beta;     ///< the confidences' step size, divided by the active tiles (as the learner's alpha)
  Unit epsilon;  ///< the agent's own exploration (epsilon-greedy on Q when its source acts)
  DropBootstrap bootstrap = DropBootstrap::best_source;
  DropOwn own = DropOwn::learned;
  Unit explore{};  ///< hard rule: the chance of a uniformly random source instead of the best
};

/// No demonstration requests (the default hook, and the MCU's).
struct NoAsk {};

/// The confidence weights: NumSources x Memory (the priors, then the agent's own source), zero at start.
template <class Weight, std::size_t NumSources, std::size_t Memory>
struct DropTable {
  static constexpr std::size_t NUM_SOURCES = NumSources;
  static constexpr std::size_t MEMORY = Memory;
  std::array<std::array<Weight, Memory>, NumSources> weights{};
};

/// An optimistic start: every source's confidence c0 in every state (each weight c0 / n, n the active tiles per
/// state), so that under the hard rule each source is tried in a state before it is trusted or dropped there (zero
/// starts let the first source that earns reward keep the lead). c0 should bound the return from above.
template <std::size_t NumActive, class Weight, std::size_t NumSources, std::size_t Memory>
constexpr void drop_optimistic_start(DropTable<Weight, NumSources, Memory>& t, Weight c0) noexcept {
  const Weight w = c0 / static_cast<std::int32_t>(NumActive);
  for (auto& row : t.weights)
    for (auto& v : row) v = w;
}

/// tanh on [-1, 1] by Lambert's continued fraction, x (15 + x^2) / (15 + 6 x^2): the same rational on every
/// scalar (exact at 0, within 4e-4 of tanh on [-1, 1], odd, increasing).
template <class S>
constexpr S tanh_unit(S x) noexcept {
  const S x2 = x * x;
  const S fifteen = S::from_int(15);
  return x * (fifteen + x2) / (fifteen + S::from_int(6) * x2);
}

/// DRoP over K priors (each a confidence model; all of one type, held by pointer like PprSelector's) and the
/// agent's own Q. Table is a DropTable<Weight, K + 1, M>; NumActive the agent's active tiles per state. Ask: NoAsk,
/// or a hook with `bool answer(const Obs&, const Values& confidences, std::size_t& action)` that returns true
/// (and an action below N) when it asked the demonstrator, held by pointer.
template <class Model, std::size_t K, class Table, std::size_t NumActive, class P = Probability, class Ask = NoAsk>
class DropSelector {
 public:
  static constexpr bool LEARNS = true;  ///< the agent passes its tiles and feeds learn() / learn_terminal()
  static constexpr std::size_t NUM_PRIORS = K;
  static constexpr std::size_t NUM_SOURCES = K + 1;
  static constexpr std::size_t OWN = K;  ///< the agent's own source
  using Weight = std::remove_cv_t<std::remove_reference_t<decltype(std::declval<Table>().weights[0][0])>>;
  using Unit = unit_t<Weight>;
  using Params = DropParams<Unit>;
  using Tiles = std::array<std::uint32_t, NumActive>;
  using Values = std::array<Weight, K + 1>;
  static_assert(K >= 1, "DRoP needs at least one prior");
  static_assert(Table::NUM_SOURCES == K + 1, "the table holds one row per prior and one for the agent");

  constexpr DropSelector(Params p, const std::array<const Model*, K>& priors, Table& table,
                         Ask* ask = nullptr) noexcept
      : params_(p), beta_n_(p.beta / static_cast<std::int32_t>(NumActive)), priors_(priors), table_(&table),
        ask_(ask) {}

  /// C_k(s) for every source at these tiles (q: Q(s, .), the agent's own confidence under DropOwn::q_value).
  template <class V, std::size_t N>
  constexpr Values confidences(const Tiles& tiles, const std::array<V, N>& q) const noexcept {
    Values c{};
    for (std::size_t k = 0; k < K; ++k) c[k] = value(k, tiles);
    if (params_.own == DropOwn::q_value) {
      Weight best = q[0];
      for (const V& v : q) best = best < v ? v : best;
      c[OWN] = best;
    } else {
      c[OWN] = value(OWN, tiles);
    }
    return c;
  }

  /// One decision at the state whose tiles are `tiles` (obs for the model, q for the agent's own action).
  template <class Obs, class V, std::size_t N>
  constexpr std::size_t select(const Obs& obs, const Tiles& tiles, const std::array<V, N>& q, Pcg32& rng,
                               bool& greedy) noexcept {
    const Values c = confidences(tiles, q);
    if constexpr (!std::is_same_v<Ask, NoAsk>) {
      std::size_t asked = N;
      if (ask_ != nullptr && ask_->answer(obs, c, asked) && asked < N) {
        ++counts_.model;
        ++acted_[0];
        ++asked_;
        greedy = true;
        last_ = {true, 0, c[0], Unit::one(), tiles};
        return asked;
      }
    }
    std::size_t source = params_.rule == DropRule::hard ? pick_hard(c, rng) : pick_soft(c, rng);
    std::size_t action = N;
    Unit offline = Unit::one();
    if (source < K) {
      const auto pred = priors_[source]->predict(model_input(obs));
      if (pred.action < N) {
        action = pred.action;
        offline = convert<Unit>(pred.confidence);
        ++counts_.model;
        greedy = true;
      } else {
        source = OWN;
      }
    }
    if (source == OWN) {
      bool explored = false;
      action = epsilon_greedy(q, params_.epsilon, rng, explored);
      greedy = !explored;
      if (explored) {
        ++counts_.explore;
      } else {
        ++counts_.exploit;
      }
    }
    ++acted_[source];
    last_ = {true, source, c[source], offline, tiles};
    return action;
  }

  /// The reward (over duration tau, discounted by gamma^tau) that followed the last decision, and the new state's
  /// tiles and Q values.
  template <class V, std::size_t N>
  constexpr void learn(Weight reward, Unit discount, const Tiles& next, const std::array<V, N>& next_q) noexcept {
    if (!last_.valid) return;
    if (params_.own == DropOwn::q_value && last_.source == OWN) return;  // the learner's own update trains it
    Weight boot{};
    if (params_.bootstrap == DropBootstrap::same_source) {
      boot = value(last_.source, next);  // one row: the only one this bootstrap reads
    } else {
      const Values c = confidences(next, next_q);
      boot = c[0];
      for (const Weight v : c) boot = boot < v ? v : boot;
    }
    update(target_reward(reward) + mul<Weight>(boot, discount));
  }
  /// The episode ended in a terminal state after `reward`.
  constexpr void learn_terminal(Weight reward) noexcept {
    if (last_.valid && !(params_.own == DropOwn::q_value && last_.source == OWN)) update(target_reward(reward));
    last_.valid = false;
  }
  constexpr void end_episode() noexcept { last_.valid = false; }

  constexpr const PprCounts& counts() const noexcept { return counts_; }
  /// Decisions taken by each source (the priors, then the agent's own); asked ones count for the first prior.
  constexpr const std::array<std::uint64_t, K + 1>& acted() const noexcept { return acted_; }
  /// Decisions the Ask hook answered.
  constexpr std::uint64_t asked() const noexcept { return asked_; }
  constexpr const Params& params() const noexcept { return params_; }
  constexpr const Table& table() const noexcept { return *table_; }

 private:
  struct Last {
    bool valid = false;
    std::size_t source = 0;
    Weight value{};  ///< C_source(s) when it acted
    Unit offline{};  ///< the prior's offline confidence there (one for the agent's own)
    Tiles tiles{};
  };

  /// C_k at these tiles. Fixed weights sum in 64 bits and saturate once (the same as tile-by-tile saturating adds
  /// unless a partial sum leaves the format's range), as QFunction's bounded sums do.
  constexpr Weight value(std::size_t k, const Tiles& tiles) const noexcept {
    const auto& w = table_->weights[k];
    if constexpr (is_fixed_v<Weight>) {
      std::int64_t sum = 0;
      for (const std::uint32_t t : tiles) sum += w[t % Table::MEMORY].raw();
      return Weight::from_wide_raw(sum);
    } else {
      Weight v{};
      for (const std::uint32_t t : tiles) v += w[t % Table::MEMORY];
      return v;
    }
  }
  constexpr Weight target_reward(Weight r) const noexcept {
    return params_.update == DropUpdate::confidence_weighted && last_.source < K ? mul<Weight>(r, last_.offline) : r;
  }
  constexpr void update(Weight target) noexcept {
    const Weight step = mul<Weight>(target - last_.value, beta_n_);
    for (const std::uint32_t t : last_.tiles) table_->weights[last_.source][t % Table::MEMORY] += step;
  }

  /// The best source (ties to the lowest index: the priors first), or with probability explore a random one.
  constexpr std::size_t pick_hard(const Values& c, Pcg32& rng) const noexcept {
    if (rng.uniform01<Unit>() < params_.explore) return rng.below(static_cast<std::uint32_t>(NUM_SOURCES));
    std::size_t best = 0;
    for (std::size_t k = 1; k < NUM_SOURCES; ++k)
      if (c[best] < c[k]) best = k;
    return best;
  }
  /// A source drawn with probability (tanh(C_k / m) + 1) / sum_j (tanh(C_j / m) + 1), m = max_j |C_j|.
  constexpr std::size_t pick_soft(const Values& c, Pcg32& rng) const noexcept {
    Weight m{};
    for (const Weight v : c) {
      const Weight a = v < Weight{} ? -v : v;
      m = m < a ? a : m;
    }
    std::array<Weight, K + 1> w{};
    Weight total{};
    for (std::size_t k = 0; k < NUM_SOURCES; ++k) {
      const Weight r = m == Weight{} ? Weight{} : c[k] / m;
      w[k] = tanh_unit(r) + Weight::one();
      total += w[k];
    }
    const Weight u = total * rng.uniform01<Weight>();
    Weight cumulative{};
    for (std::size_t k = 0; k + 1 < NUM_SOURCES; ++k) {
      cumulative += w[k];
      if (u < cumulative) return k;
    }
    return OWN;
  }

  Params params_;
  Unit beta_n_;
  std::array<const Model*, K> priors_;
  Table* table_;
  Ask* ask_;
  Last last_{};
  PprCounts counts_{};
  std::array<std::uint64_t, K + 1> acted_{};
  std::uint64_t asked_ = 0;
};

}  // namespace chatrl
