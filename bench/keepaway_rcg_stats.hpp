// SPDX-License-Identifier: MIT
// keepaway_rcg_stats.hpp: the data README's per-episode statistics (episode_stats.csv) and the contested-ball
// profile, computed from game-log shows (keepaway_rcg.hpp) by the same code for the real server's logs and for
// chatrl's runs (host only).
//   - episode_stats: one episode's statistics from its shows S..E (show E for the kick counters);
//   - log_stats / log_contest: every episode of a read log (.rcg and .kwy), checked to lie inside it;
//   - StatsObserver: the same for a chatrl run as it plays, through format and parse (the log's rounding).
#pragma once

#include "keepaway_rcg.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace chatrl::bench::rcg {


// ---- statistics ----

/// The data README's episode_stats.csv columns for one episode.
struct EpisodeStats {
  std::int64_t start = 0, end = 0;
  char cause = 'o';
  std::int64_t keeper_kicks = 0, taker_kicks = 0, keeper_kick_cmds = 0, taker_kick_cmds = 0;
  std::int64_t passes = 0, passes_clean = 0;
  std::int64_t keeper_kickable_cycles = 0, taker_kickable_cycles = 0, free_ball_cycles = 0;
  double mean_free_ball_speed = std::nan("");       ///< m/cycle; NaN without a free-ball cycle
  double min_taker_dist_to_holder = std::nan("");   ///< m; NaN if no keeper ever had the ball
  double mean_taker_dist_to_holder = std::nan("");
  std::int64_t duration() const { return end - start; }
};

/// "Within 1.085 m": centre distance below player_size + ball_size + kickable_margin (strict).
inline constexpr double WITHIN_M = 1.085;

/// Statistics of the episode whose shows are shows[first .. first + n] (S .. E: n = E - S cycles and show E,
/// which holds the kick counters and flags of the last step).
inline EpisodeStats episode_stats(const std::vector<Show>& shows, std::size_t first, std::size_t n, char cause) {
  EpisodeStats st;
  st.start = shows[first].time;
  st.end = shows[first + n].time;
  st.cause = cause;
  const auto find = [](const Show& s, bool keeper, int unum) -> const ShowPlayer* {
    for (const ShowPlayer& p : s.players)
      if (p.keeper == keeper && p.unum == unum) return &p;
    return nullptr;
  };
  // Kicks: counter differences from show S to show E; commands: the kick flag of shows S+1 .. E.
  for (const ShowPlayer& p : shows[first + n].players) {
    const ShowPlayer* q = find(shows[first], p.keeper, p.unum);
    const std::int64_t d = static_cast<std::int64_t>(p.kicks) - (q != nullptr ? static_cast<std::int64_t>(q->kicks) : 0);
    (p.keeper ? st.keeper_kicks : st.taker_kicks) += d;
  }
  for (std::size_t t = first + 1; t <= first + n; ++t)
    for (const ShowPlayer& p : shows[t].players)
      if ((p.flags & ka::RCG_KICK) != 0) ++(p.keeper ? st.keeper_kick_cmds : st.taker_kick_cmds);

  int possessor = -1;  // uniform number of the current possessor
  bool have_clean = false, taker_since_clean = false, touched = false;
  double free_speed = 0, dist_sum = 0, dist_min = INFINITY;
  std::int64_t holder_cycles = 0;
  for (std::size_t t = first; t < first + n; ++t) {
    const Show& s = shows[t];
    int holder = -1;
    double holder_d = INFINITY;
    bool keeper_within = false, taker_within = false, possessor_within = false;
    const ShowPlayer* holder_p = nullptr;
    for (const ShowPlayer& p : s.players) {
      const double d = std::hypot(p.x - s.bx, p.y - s.by);
      if (!(d < WITHIN_M)) continue;
      if (!p.keeper) {
        taker_within = true;
        continue;
      }
      keeper_within = true;
      if (p.unum == possessor) possessor_within = true;
      if (d < holder_d) {
        holder_d = d;
        holder = p.unum;
        holder_p = &p;
      }
    }
    if (keeper_within) ++st.keeper_kickable_cycles;
    if (taker_within) ++st.taker_kickable_cycles;
    if (touched && !keeper_within && !taker_within) {
      ++st.free_ball_cycles;
      free_speed += std::hypot(s.bvx, s.bvy);
    }
    if (keeper_within) touched = true;
    if (holder >= 0) {
      if (possessor < 0) {
        possessor = holder;
        possessor_within = true;
      } else if (!possessor_within) {
        ++st.passes;
        if (have_clean && !taker_since_clean && !taker_within) ++st.passes_clean;
        possessor = holder;
        possessor_within = true;
        have_clean = false;
        taker_since_clean = false;
      }
      double nearest = INFINITY;
      for (const ShowPlayer& p : s.players)
        if (!p.keeper) nearest = std::min(nearest, std::hypot(p.x - holder_p->x, p.y - holder_p->y));
      if (std::isfinite(nearest)) {
        dist_sum += nearest;
        dist_min = std::min(dist_min, nearest);
        ++holder_cycles;
      }
    }
    if (possessor >= 0 && possessor_within && !taker_within) {
      have_clean = true;
      taker_since_clean = false;
    } else if (taker_within) {
      taker_since_clean = true;
    }
  }
  if (st.free_ball_cycles > 0) st.mean_free_ball_speed = free_speed / static_cast<double>(st.free_ball_cycles);
  if (holder_cycles > 0) {
    st.min_taker_dist_to_holder = dist_min;
    st.mean_taker_dist_to_holder = dist_sum / static_cast<double>(holder_cycles);
  }
  return st;
}

/// Throws unless the episode's shows S .. E are in the log (shows not empty).
inline void check_inside(const std::vector<Show>& shows, const KwyEpisode& ep, const std::string& rcg_path) {
  const std::int64_t t0 = shows.front().time, t1 = shows.back().time;
  if (ep.start < t0 || ep.end > t1)
    throw UsageError(rcg_path + ": error: episode " + std::to_string(ep.episode) + " (cycles " +
                     std::to_string(ep.start) + "-" + std::to_string(ep.end) + ") is not inside the log's shows " +
                     std::to_string(t0) + "-" + std::to_string(t1));
}

/// Statistics of every episode of a log: the .kwy's episodes that lie inside the shows (the first one, which
/// starts at the kick-off, left out when `skip_first`).
inline std::vector<EpisodeStats> log_stats(const std::vector<Show>& shows, const std::vector<KwyEpisode>& eps,
                                           bool skip_first, const std::string& rcg_path) {
  std::vector<EpisodeStats> out;
  if (shows.empty()) return out;
  const std::int64_t t0 = shows.front().time;
  for (std::size_t e = skip_first ? 1 : 0; e < eps.size(); ++e) {
    check_inside(shows, eps[e], rcg_path);
    out.push_back(episode_stats(shows, static_cast<std::size_t>(eps[e].start - t0),
                                static_cast<std::size_t>(eps[e].end - eps[e].start), eps[e].cause));
  }
  return out;
}

/// How the ball is contested while a keeper has it, by the distance of the nearest taker to the ball: per bin,
/// the cycles with a keeper within 1.085 m, and what the holder and that taker do in the step to the next show
/// (kick flag; dash and turn counters), how often the holder has lost the ball in the next show, and how far the
/// taker came closer. The bins: taker within 1.085 m, 1.085-2, 2-3, 3-5 and beyond 5 m.
struct ContestProfile {
  static constexpr int BINS = 5;
  static constexpr const char* BIN_NAMES[BINS] = {"< 1.085", "1.085-2", "2-3", "3-5", "> 5"};
  std::array<double, BINS> cycles{}, holder_kicks{}, holder_turns{}, holder_dashes{}, lost{}, taker_dashes{},
      taker_turns{}, closing_m{};
  std::size_t episodes = 0;

  /// Adds the episode whose shows are shows[first .. first + n] (as episode_stats).
  void add(const std::vector<Show>& shows, std::size_t first, std::size_t n) {
    ++episodes;
    const auto same = [](const Show& s, const ShowPlayer& p) -> const ShowPlayer* {
      for (const ShowPlayer& q : s.players)
        if (q.keeper == p.keeper && q.unum == p.unum) return &q;
      return nullptr;
    };
    for (std::size_t t = first; t + 1 < first + n; ++t) {
      const Show &s = shows[t], &next = shows[t + 1];
      const ShowPlayer *holder = nullptr, *taker = nullptr;
      double hd = INFINITY, td = INFINITY;
      for (const ShowPlayer& p : s.players) {
        const double d = std::hypot(p.x - s.bx, p.y - s.by);
        if (p.keeper && d < hd) {
          hd = d;
          holder = &p;
        } else if (!p.keeper && d < td) {
          td = d;
          taker = &p;
        }
      }
      if (holder == nullptr || taker == nullptr || !(hd < WITHIN_M)) continue;
      const ShowPlayer *h1 = same(next, *holder), *t1 = same(next, *taker);
      if (h1 == nullptr || t1 == nullptr) continue;
      const int b = td < WITHIN_M ? 0 : td < 2 ? 1 : td < 3 ? 2 : td < 5 ? 3 : 4;
      const auto k = static_cast<std::size_t>(b);
      cycles[k] += 1;
      if ((h1->flags & ka::RCG_KICK) != 0) holder_kicks[k] += 1;
      if (h1->turns > holder->turns) holder_turns[k] += 1;
      if (h1->dashes > holder->dashes) holder_dashes[k] += 1;
      if (!(std::hypot(h1->x - next.bx, h1->y - next.by) < WITHIN_M)) lost[k] += 1;
      if (t1->dashes > taker->dashes) taker_dashes[k] += 1;
      if (t1->turns > taker->turns) taker_turns[k] += 1;
      closing_m[k] += td - std::hypot(t1->x - next.bx, t1->y - next.by);
    }
  }
};

/// The contest profile of a log's episodes (the same selection as log_stats; bounds checked there).
inline ContestProfile log_contest(const std::vector<Show>& shows, const std::vector<KwyEpisode>& eps, bool skip_first,
                                  const std::string& rcg_path) {
  ContestProfile p;
  if (shows.empty()) return p;
  const std::int64_t t0 = shows.front().time;
  for (std::size_t e = skip_first ? 1 : 0; e < eps.size(); ++e) {
    check_inside(shows, eps[e], rcg_path);
    p.add(shows, static_cast<std::size_t>(eps[e].start - t0), static_cast<std::size_t>(eps[e].end - eps[e].start));
  }
  return p;
}

/// The statistics of a run's episodes, from the shows as a log reader would parse them (format, then parse:
/// the same rounding and the same code as for the real server's logs).
template <class S>
class StatsObserver : public ShowObserver<S> {
 public:
  explicit StatsObserver(const ka::World<S>& start) { shows_.push_back(reparse(show_of(start, ka::ShowCounters<S>{}.counters()))); }
  const std::vector<EpisodeStats>& stats() const {
    this->check();
    return stats_;
  }
  const ContestProfile& contest() const {
    this->check();
    return contest_;
  }

 protected:
  void on_show(Show s, ka::EndCause c) override {
    shows_.push_back(reparse(s));
    if (c == ka::EndCause::none) return;
    stats_.push_back(episode_stats(shows_, 0, shows_.size() - 1, ka::end_code(c)));
    contest_.add(shows_, 0, shows_.size() - 1);
    Show next = std::move(shows_.back());
    shows_.clear();
    shows_.push_back(std::move(next));
  }

 private:
  Show reparse(const Show& s) {
    line_.clear();
    format_show_line(line_, s);
    line_.pop_back();
    return parse_show_line(line_, "chatrl", 0);
  }
  std::vector<Show> shows_;
  std::vector<EpisodeStats> stats_;
  ContestProfile contest_;
  std::string line_;
};

}  // namespace chatrl::bench::rcg
