// SPDX-License-Identifier: MIT
// soak_commands.cpp: `chat-bench soak --domain keepaway`, a long run of the fixed-point learner looking for
// numeric trouble. Three learning keepers (LearningKeepers<Q16_16>, the paper's SARSA parameters: alpha 0.05,
// epsilon 0.1, gamma 1, lambda 0) play Keepaway 3v2 for --steps simulator cycles (one cycle = 100 ms of play
// with every keeper acting and learning). Checked on the way:
//   weights  after every update, each weight the update touched (lambda = 0: the last decision's 416 tiles of
//            its action) is compared with Q16.16's saturation limits, and every 1e7 cycles all weights are
//            scanned: saturated weights ever seen (must be 0, else exit 1) and the largest |weight|;
//   Q values every action value the keepers evaluate is recomputed from the same tiles: with gamma = 1 and
//            reward = cycles elapsed, a true Q is the episode's remaining time, so it is bounded by the longest
//            episode of the soak: max |Q|, max |Q| / bound and how many evaluated values exceed the bound;
//   drift    episodes and mean episode duration per 1e7 cycles.
#include "commands.hpp"
#include "io.hpp"
#include "report.hpp"

#include "chatrl/domains/keepaway/agent.hpp"
#include "chatrl/domains/keepaway/players.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace chatrl::bench {
namespace {

namespace ka = chatrl::domains::keepaway;

using W = Q16_16;
using S = Q16_16;
using Keepers = ka::LearningKeepers<W>;
using Learner = Keepers::Learner;
using Coder = Keepers::Coder;

constexpr std::int64_t WINDOW_CYCLES = 10000000;
constexpr std::size_t NK = static_cast<std::size_t>(ka::NUM_KEEPERS);
constexpr std::int32_t RAW_MAX = std::numeric_limits<std::int32_t>::max();
constexpr std::int32_t RAW_MIN = std::numeric_limits<std::int32_t>::min();
constexpr std::size_t Q_BINS = 32769;  // ceil(|Q|) in cycles: Q16.16 holds |Q| <= 32768

/// A Brain around the learning keepers: passes every call through, then re-evaluates what the keepers saw.
struct Watch {
  Keepers& inner;
  std::array<Keepers::Tiles, ka::NUM_KEEPERS> tiles{};
  std::array<std::size_t, ka::NUM_KEEPERS> action{};
  std::array<bool, ka::NUM_KEEPERS> pending{};
  std::vector<std::uint64_t> q_hist = std::vector<std::uint64_t>(Q_BINS, 0);  // by ceil(|Q|)
  double max_abs_q = 0, min_q = 0, max_q = 0;
  std::uint64_t q_evaluated = 0, saturated_updates = 0, decisions = 0;
  std::int32_t max_abs_w_raw = 0;
  std::vector<bool> ever_saturated = std::vector<bool>(NK * ka::NUM_ACTIONS * Keepers::Cmac::MEMORY);

  std::uint64_t distinct_saturated() const {
    return static_cast<std::uint64_t>(std::count(ever_saturated.begin(), ever_saturated.end(), true));
  }

  static std::size_t k_index(int k) { return static_cast<std::size_t>(std::clamp(k, 0, ka::NUM_KEEPERS - 1)); }

  void observe(int k, const ka::Features<S>& f, std::size_t a) {
    const std::size_t i = k_index(k);
    Coder::active_tiles(f, tiles[i]);
    typename Learner::Values q{};
    inner.learner_of(k).values(tiles[i], q);
    for (const W& v : q) {
      const double d = v.to_double();
      max_abs_q = std::max(max_abs_q, std::fabs(d));
      min_q = std::min(min_q, d);
      max_q = std::max(max_q, d);
      const auto bin = static_cast<std::size_t>(std::min(std::ceil(std::fabs(d)), static_cast<double>(Q_BINS - 1)));
      ++q_hist[bin];
      ++q_evaluated;
    }
    action[i] = a;
    pending[i] = true;
    ++decisions;
  }
  /// The update that just ran changed the previous decision's tiles of its action: check those weights.
  void check_update(int k) {
    const std::size_t i = k_index(k);
    if (!pending[i]) return;
    const auto& qf = inner.learner_of(k).q();
    for (std::uint32_t t : tiles[i]) {
      const std::int32_t raw = qf.weight(action[i], t).raw();
      if (raw == RAW_MAX || raw == RAW_MIN) {
        ++saturated_updates;
        ever_saturated[(i * ka::NUM_ACTIONS + std::min<std::size_t>(action[i], ka::NUM_ACTIONS - 1)) *
                           Keepers::Cmac::MEMORY +
                       std::min<std::size_t>(t, Keepers::Cmac::MEMORY - 1)] = true;
      }
      max_abs_w_raw = std::max(max_abs_w_raw, raw == RAW_MIN ? RAW_MAX : std::abs(raw));
    }
  }

  std::size_t start(int k, const ka::Features<S>& f) {
    const std::size_t a = inner.start(k, f);
    observe(k, f, a);
    return a;
  }
  std::size_t step(int k, std::int32_t r, const ka::Features<S>& f) {
    const std::size_t a = inner.step(k, r, f);
    check_update(k);
    observe(k, f, a);
    return a;
  }
  void end(int k, std::int32_t r) {
    inner.end(k, r);
    check_update(k);
    pending[k_index(k)] = false;
  }
};

struct Scan {
  std::uint64_t saturated = 0;
  std::int32_t max_abs_raw = 0;
};

Scan scan_weights(const Keepers& keepers) {
  Scan s;
  for (int k = 0; k < ka::NUM_KEEPERS; ++k)
    for (const auto& row : keepers.learner_of(k).q().table())
      for (const W& w : row) {
        const std::int32_t raw = w.raw();
        if (raw == RAW_MAX || raw == RAW_MIN) ++s.saturated;
        s.max_abs_raw = std::max(s.max_abs_raw, raw == RAW_MIN ? RAW_MAX : std::abs(raw));
      }
  return s;
}

double raw_to_double(std::int32_t raw) { return static_cast<double>(raw) / 65536.0; }

}  // namespace

int keepaway_soak(const Args& args) {
  if (args.flag("help")) {
    std::printf(
        "usage: chat-bench soak --domain keepaway [--steps N=100000000] [--seed S=1] [--json F]\n"
        "Three learning keepers (Q16.16, paper parameters: alpha 0.05, epsilon 0.1, gamma 1) play Keepaway 3v2\n"
        "for N steps; a step is one 100 ms simulator cycle with all keepers acting and learning (36,000 per\n"
        "simulated hour; 1e8 = 2,778 h). Reports weights that hit Q16.16's saturation limits (exit 1 if any),\n"
        "the largest |weight|, the largest evaluated |Q| against the longest episode (a true Q is the remaining\n"
        "episode time), episodes and mean duration per 1e7 cycles, and wall time. Progress on stderr.\n");
    return 0;
  }
  const std::int64_t steps = args.integer("steps", 100000000, 1, 2000000000);
  const auto seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, INT64_MAX));
  const std::string json_path = args.output("json");
  args.reject_unused();

  const auto params = Keepers::params_of(ka::ParamSet::paper);
  auto keepers = std::make_unique<Keepers>(params, seed * 1000003ULL + 17);
  auto game = std::make_unique<ka::Game<S>>(ka::Era::v19, seed);
  auto watch = std::make_unique<Watch>(Watch{*keepers});

  struct Window {
    std::int64_t episodes = 0;
    double cycles = 0;
  };
  std::vector<Window> windows(static_cast<std::size_t>((steps + WINDOW_CYCLES - 1) / WINDOW_CYCLES));
  std::int64_t elapsed = 0, episodes = 0, next_scan = WINDOW_CYCLES;
  std::int32_t longest = 0, shortest = std::numeric_limits<std::int32_t>::max();
  Scan worst;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_print = t0;
  while (elapsed < steps) {
    const ka::EpisodeRecord rec = game->episode(*watch);
    const std::int32_t d = rec.duration();
    if (d <= 0) throw std::runtime_error("soak: an episode did not end within 1e6 cycles");
    Window& w = windows[std::min(windows.size() - 1, static_cast<std::size_t>(elapsed / WINDOW_CYCLES))];
    ++w.episodes;
    w.cycles += d;
    longest = std::max(longest, d);
    shortest = std::min(shortest, d);
    elapsed += d;
    ++episodes;
    if (elapsed >= next_scan || elapsed >= steps) {
      const Scan s = scan_weights(*keepers);
      worst.saturated = std::max(worst.saturated, s.saturated);
      worst.max_abs_raw = std::max(worst.max_abs_raw, s.max_abs_raw);
      next_scan += WINDOW_CYCLES;
    }
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_print).count() >= 10 || elapsed >= steps) {
      last_print = now;
      const double wall = std::chrono::duration<double>(now - t0).count();
      const double rate = wall > 0 ? static_cast<double>(elapsed) / wall : 0;
      std::fprintf(stderr, "soak: %lld/%lld cycles (%.1f %%), %.0f cycles/s (%.1f simulated h/s), %lld episodes, ETA %.0f s\n",
                   static_cast<long long>(elapsed), static_cast<long long>(steps),
                   100.0 * static_cast<double>(elapsed) / static_cast<double>(steps), rate,
                   rate / static_cast<double>(ka::CYCLES_PER_HOUR), static_cast<long long>(episodes),
                   rate > 0 ? static_cast<double>(std::max<std::int64_t>(0, steps - elapsed)) / rate : 0.0);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::uint64_t saturated_weights = worst.saturated;  // at a scan
  const std::int32_t max_w_raw = std::max(worst.max_abs_raw, watch->max_abs_w_raw);
  const double bound = static_cast<double>(longest);
  std::uint64_t above = 0;
  for (std::size_t b = static_cast<std::size_t>(longest) + 1; b < Q_BINS; ++b) above += watch->q_hist[b];
  const bool failed = saturated_weights > 0 || watch->saturated_updates > 0;

  std::string win_json = "[";
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const Window& w = windows[i];
    const double mean_s = w.episodes ? w.cycles / static_cast<double>(w.episodes) / 10.0 : std::nan("");
    win_json += std::string(i ? ",\n   " : "\n   ") + "{\"from_cycle\": " +
                std::to_string(static_cast<std::int64_t>(i) * WINDOW_CYCLES) + ", \"episodes\": " +
                std::to_string(w.episodes) + ", \"mean_duration_s\": " + json_number(mean_s) + "}";
  }
  win_json += "]";
  const std::string json =
      "{\"domain\": \"keepaway\", \"keepers\": \"LearningKeepers<Q16_16>, paper parameters (alpha 0.05, epsilon 0.1, "
      "gamma 1, lambda 0)\", \"era\": \"v19\", \"seed\": " + std::to_string(seed) +
      ",\n \"steps_requested\": " + std::to_string(steps) + ", \"cycles\": " + std::to_string(elapsed) +
      ", \"simulated_hours\": " + json_number(static_cast<double>(elapsed) / static_cast<double>(ka::CYCLES_PER_HOUR)) +
      ", \"episodes\": " + std::to_string(episodes) + ", \"decisions\": " + std::to_string(watch->decisions) +
      ",\n \"weights\": {\"count\": " + std::to_string(NK * ka::NUM_ACTIONS * Keepers::Cmac::MEMORY) +
      ", \"saturated_at_scans\": " + std::to_string(saturated_weights) +
      ", \"saturated_after_updates\": " + std::to_string(watch->saturated_updates) +
      ", \"distinct_ever_saturated\": " + std::to_string(watch->distinct_saturated()) +
      ", \"max_abs\": " + json_number(raw_to_double(max_w_raw)) + ", \"limit\": " + json_number(raw_to_double(RAW_MAX)) +
      "},\n \"q_values\": {\"evaluated\": " + std::to_string(watch->q_evaluated) + ", \"max_abs_cycles\": " +
      json_number(watch->max_abs_q) + ", \"min_cycles\": " + json_number(watch->min_q) + ", \"max_cycles\": " +
      json_number(watch->max_q) + ", \"bound_cycles\": " + json_number(bound) + ", \"max_abs_over_bound\": " +
      json_number(watch->max_abs_q / bound) + ", \"above_bound\": " + std::to_string(above) +
      "},\n \"episode_duration_s\": {\"longest\": " + json_number(bound / 10.0) + ", \"shortest\": " +
      json_number(static_cast<double>(shortest) / 10.0) + ", \"mean\": " +
      json_number(static_cast<double>(elapsed) / static_cast<double>(episodes) / 10.0) +
      "},\n \"per_1e7_cycles\": " + win_json + ",\n \"wall_s\": " + json_number(wall) +
      ", \"cycles_per_s\": " + json_number(static_cast<double>(elapsed) / wall) +
      ", \"ok\": " + (failed ? "false" : "true") + "}\n";
  if (!json_path.empty()) write_file_atomic(json_path, json);  // the file first: a failure prints no report
  std::printf("Keepaway soak: %lld cycles (%.0f simulated h), %lld episodes, %.1f s wall (%.0f cycles/s)\n"
              "weights: %llu saturated (scans), %llu saturated after updates, max |w| %.4f of %.4f\n"
              "Q: %llu evaluated, max |Q| %.2f cycles, bound (longest episode) %d cycles, max/bound %.3f, %llu above\n"
              "episode duration: mean %.2f s, longest %.1f s, shortest %.1f s\n",
              static_cast<long long>(elapsed), static_cast<double>(elapsed) / static_cast<double>(ka::CYCLES_PER_HOUR),
              static_cast<long long>(episodes), wall, static_cast<double>(elapsed) / wall,
              static_cast<unsigned long long>(saturated_weights),
              static_cast<unsigned long long>(watch->saturated_updates), raw_to_double(max_w_raw),
              raw_to_double(RAW_MAX), static_cast<unsigned long long>(watch->q_evaluated), watch->max_abs_q, longest,
              watch->max_abs_q / bound, static_cast<unsigned long long>(above),
              static_cast<double>(elapsed) / static_cast<double>(episodes) / 10.0, bound / 10.0,
              static_cast<double>(shortest) / 10.0);
  for (std::size_t i = 0; i < windows.size(); ++i)
    std::printf("  cycles %lld..: %lld episodes, mean %.2f s\n", static_cast<long long>(i) * WINDOW_CYCLES,
                static_cast<long long>(windows[i].episodes),
                windows[i].episodes ? windows[i].cycles / static_cast<double>(windows[i].episodes) / 10.0 : 0.0);
  if (failed) {
    std::fprintf(stderr, "chat-bench: error: soak: a Q16.16 weight saturated\n");
    return 1;
  }
  return 0;
}

}  // namespace chatrl::bench
