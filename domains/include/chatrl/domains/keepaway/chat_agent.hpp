// SPDX-License-Identifier: MIT
// keepaway/chat_agent.hpp: CHAT keepers (Wang & Taylor 2017, section 6): the framework's SMDP SARSA keepers
// (agent.hpp's Keepers: one chatrl::Agent per keeper, the team's state variables x 32 tilings; 13 for 3v2) whose
// every decision goes through probabilistic policy reuse (the agent's PprSelector, CHAT's Algorithm 1) with a
// confidence model of a demonstration: with
// probability phi the model is asked, its action taken where confidence >= T, else the default action a0
// (Hold); otherwise epsilon-greedy on Q. Each keeper is its own agent, as in the framework's one process per keeper,
// so each has its own phi, decayed per decision (PhiD = 0.999, section 4.3). With phi0 = 0 this is learning
// with no prior. It is a Brain for Players::decide. RAM: LearningKeepers' plus N x sizeof(PprSelector); the model is
// held by pointer (a header model stays in flash), so it must outlive the keepers. DropKeepers: the same keepers
// with DRoP (drop.hpp) in place of PPR, each keeper with its own confidence tables (the prior's and its own, over
// its active tiles, 416 for 3v2): no phi, no threshold.
#pragma once

#include "chatrl/agent.hpp"
#include "chatrl/drop.hpp"
#include "chatrl/domains/keepaway/agent.hpp"
#include "chatrl/domains/keepaway/features.hpp"
#include "chatrl/domains/keepaway/spec.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/ppr.hpp"
#include "chatrl/rng.hpp"
#include "chatrl/sarsa.hpp"
#include "chatrl/tile_coding.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>

namespace chatrl::domains::keepaway {

inline constexpr std::size_t HOLD = 0;

/// A model that is never confident: with it (or with phi0 = 0) ChatKeepers learn with no prior.
template <class Conf, class T = Team3v2>
struct NoModel {
  using Confidence = Conf;
  static constexpr std::size_t NUM_FEATURES = T::NUM_STATE_VARS;
  static constexpr std::size_t NUM_ACTIONS = T::NUM_ACTIONS;
  template <class S>
  constexpr confidence::Prediction<Conf> predict(const std::array<S, NUM_FEATURES>&) const noexcept {
    return {HOLD, Conf{}};
  }
};

/// CHAT keepers: W the weight format, Model the confidence model (held by pointer: it must outlive them).
template <class W, class Model, std::size_t Memory = DEFAULT_MEMORY, class T = Team3v2>
class ChatKeepers : public Keepers<W, Memory, KeeperTables::per_keeper, PprSelector<Model, probability_t<W>>, T> {
  using P_ = probability_t<W>;
  using Base = Keepers<W, Memory, KeeperTables::per_keeper, PprSelector<Model, P_>, T>;

 public:
  using Unit = typename Base::Unit;
  using Params = KeeperParams<Unit>;
  using P = P_;
  using Confidence = typename Model::Confidence;
  static_assert(Model::NUM_FEATURES == T::NUM_STATE_VARS, "a Keepaway model reads the team's state variables");
  static_assert(Model::NUM_ACTIONS == T::NUM_ACTIONS, "a Keepaway model answers Hold or one of the N - 1 passes");

  static constexpr Params params_of(ParamSet p) noexcept { return keeper_params<Unit>(p); }
  /// CHAT's Keepaway settings: phi0 = PhiD = 0.999, a0 = Hold, epsilon from the learner's parameters.
  static constexpr PprParams<P, Confidence> ppr_params(Confidence threshold, P epsilon) noexcept {
    return {P::from_ratio(999, 1000), P::from_ratio(999, 1000), threshold, HOLD, epsilon};
  }

  /// p.epsilon is not used: exploration is reuse's epsilon.
  ChatKeepers(Params p, PprParams<P, Confidence> reuse, const Model& model, std::uint64_t seed) noexcept
      : Base(p.learner, PprSelector<Model, P>(reuse, model), seed) {}
  /// The keepers keep a reference to the model: a temporary would dangle.
  ChatKeepers(Params, PprParams<P, Confidence>, const Model&&, std::uint64_t) = delete;

  P phi(int keeper) const noexcept { return this->agent_of(keeper).selector().phi(); }
};

namespace detail {
/// DropKeepers' confidence tables, a base so that they exist before the keepers that point at them.
template <class W, std::size_t K, std::size_t Memory, class T = Team3v2>
struct DropTables {
  using Table = DropTable<W, K + 1, Memory>;
  std::array<Table, static_cast<std::size_t>(T::NUM_KEEPERS)> drop_tables{};
};
template <class W, class Model, std::size_t K, std::size_t Memory, class Ask = NoAsk, class T = Team3v2>
using drop_selector_t = DropSelector<Model, K, DropTable<W, K + 1, Memory>,
                                     TileCoder<KeepawayCmac<Memory, T>>::NUM_ACTIVE, probability_t<W>, Ask>;
}  // namespace detail

/// DRoP keepers over K priors: W the weight format, Model the priors' confidence model type (held by pointer: they
/// must outlive the keepers). RAM: LearningKeepers' plus 3 x (K + 1) x Memory x sizeof(W) confidence weights
/// (3 x 128 KiB for one prior at 2^14, Q16.16).
/// Ask: drop.hpp's demonstration-request hook (NoAsk: none), one for all the keepers (one demonstrator, one
/// budget).
template <class W, class Model, std::size_t K = 1, std::size_t Memory = DEFAULT_MEMORY, class Ask = NoAsk,
          class T = Team3v2>
class DropKeepers
    : private detail::DropTables<W, K, Memory, T>,
      public Keepers<W, Memory, KeeperTables::per_keeper, detail::drop_selector_t<W, Model, K, Memory, Ask, T>, T> {
  using Tables = detail::DropTables<W, K, Memory, T>;
  using Selector = detail::drop_selector_t<W, Model, K, Memory, Ask, T>;
  using Base = Keepers<W, Memory, KeeperTables::per_keeper, Selector, T>;
  using Coder = TileCoder<KeepawayCmac<Memory, T>>;

 public:
  using Unit = typename Base::Unit;
  using Params = KeeperParams<Unit>;
  using DropParamsType = DropParams<Unit>;
  using Priors = std::array<const Model*, K>;
  static_assert(Model::NUM_FEATURES == T::NUM_STATE_VARS, "a Keepaway model reads the team's state variables");

  static constexpr Params params_of(ParamSet p) noexcept { return keeper_params<Unit>(p); }
  /// DRoP's Keepaway settings: beta = the learner's alpha, epsilon the learner's, the confidences bootstrapped on
  /// the acting source, the agent's own a table of its own, a random source with probability 0.001 (bench/README.md
  /// "Online confidence": chosen on held-out seeds).
  static constexpr DropParamsType drop_params(ParamSet p, DropRule rule, DropUpdate update) noexcept {
    const Params k = params_of(p);
    return {rule,          update,           k.learner.alpha,        k.epsilon, DropBootstrap::same_source,
            DropOwn::learned, Unit::from_ratio(1, 1000)};
  }

  DropKeepers(Params p, const DropParamsType& drop, const Priors& priors, std::uint64_t seed,
              Ask* ask = nullptr) noexcept
      : Tables(), Base(p.learner, selectors(drop, priors, *this, ask), seed) {}

  /// Every keeper's confidences start at c0 (drop_optimistic_start); call before the first episode.
  void optimistic_start(W c0) noexcept {
    for (auto& t : this->drop_tables) drop_optimistic_start<Coder::NUM_ACTIVE>(t, c0);
  }

  /// Keeper k's selector: its confidence tables and the decisions each source took.
  const Selector& selector_of(int keeper) const noexcept { return this->agent_of(keeper).selector(); }

 private:
  static typename Base::Selectors selectors(const DropParamsType& d, const Priors& m, Tables& t, Ask* ask) noexcept {
    return selectors(d, m, t, ask, std::make_index_sequence<static_cast<std::size_t>(T::NUM_KEEPERS)>{});
  }
  template <std::size_t... I>
  static typename Base::Selectors selectors(const DropParamsType& d, const Priors& m, Tables& t, Ask* ask,
                                            std::index_sequence<I...>) noexcept {
    return {Selector(d, m, t.drop_tables[I], ask)...};
  }
};

}  // namespace chatrl::domains::keepaway
