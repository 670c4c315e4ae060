// SPDX-License-Identifier: MIT
// Tests for bench/keepaway_rcg.hpp and keepaway_rcg_stats.hpp (the soccer server's game log and the data
// README's per-episode statistics) and the KS statistics of bench/stats.hpp that `chat-bench compare` reports:
//   - the statistics of the real server's game log reproduce episode_stats.csv, column for column, on two
//     fixtures cut from the shared data (the first 3 hand and 7 hold episodes, tests/bench/data/keepaway-real-mini) and, when the shared data folder is
//     there, on all 908 episodes of the four published logs;
//   - chatrl's shows survive format -> parse (the server's rounding), its kick counters and flags agree with the
//     kick commands, and --rcg's file reads back as the run's episodes;
//   - malformed and truncated logs give file:line errors.
#include "keepaway_rcg_stats.hpp"
#include "keepaway_real.hpp"
#include "tools/tools_test_util.hpp"

#include "chatrl/domains/keepaway/policies.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>


namespace {

namespace ka = chatrl::domains::keepaway;
namespace rcg = chatrl::bench::rcg;
using chatrl::Q16_16;
using chatrl::bench::UsageError;

std::string fixture(const std::string& name) {
  return (std::filesystem::path(__FILE__).parent_path() / "data" / "keepaway-real-mini" / name).string();
}

/// The shared data folder (../shared/data/keepaway-real beside the repository, or $CHATRL_KEEPAWAY_REAL), or "".
std::string real_dir() {
  if (const char* env = std::getenv("CHATRL_KEEPAWAY_REAL")) return env;
  const auto d = std::filesystem::path(__FILE__).parent_path() / ".." / ".." / ".." / "shared" / "data" / "keepaway-real";
  return std::filesystem::exists(d / "episode_stats.csv") ? d.string() : std::string();
}

std::vector<std::string> fields(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return chatrl::bench::split_csv_line(line);
}

/// Checks computed statistics against episode_stats.csv rows of `run`; returns the number of rows checked.
std::size_t check_against_csv(const std::vector<rcg::EpisodeStats>& got, const std::string& csv, const std::string& run) {
  std::ifstream in(csv);
  REQUIRE(in);
  std::string line;
  std::getline(in, line);
  std::size_t rows = 0, k = 0;
  while (std::getline(in, line)) {
    const auto f = fields(line);
    if (f.size() < 20 || f[1] != run) continue;
    REQUIRE(k < got.size());
    const rcg::EpisodeStats& s = got[k++];
    CAPTURE(run, f[3]);
    CHECK(s.start == std::stoll(f[4]));
    CHECK(s.end == std::stoll(f[5]));
    CHECK(std::string(1, s.cause) == f[7]);
    CHECK(s.keeper_kicks == std::stoll(f[8]));
    CHECK(s.taker_kicks == std::stoll(f[9]));
    CHECK(s.keeper_kick_cmds == std::stoll(f[10]));
    CHECK(s.taker_kick_cmds == std::stoll(f[11]));
    CHECK(s.passes == std::stoll(f[12]));
    CHECK(s.passes_clean == std::stoll(f[13]));
    CHECK(s.keeper_kickable_cycles == std::stoll(f[14]));
    CHECK(s.taker_kickable_cycles == std::stoll(f[15]));
    CHECK(s.free_ball_cycles == std::stoll(f[16]));
    const auto real = [](const std::string& v, double ours) {
      if (v.empty()) return std::isnan(ours);
      return std::fabs(ours - std::stod(v)) <= 5.01e-5;  // the CSV has 4 decimals
    };
    CHECK(real(f[17], s.mean_free_ball_speed));
    CHECK(real(f[18], s.min_taker_dist_to_holder));
    CHECK(real(f[19], s.mean_taker_dist_to_holder));
    ++rows;
  }
  CHECK(k == got.size());
  return rows;
}

using tools_test::Scratch;

using tools_test::spit;

std::string error_of(const std::string& path) {
  try {
    (void)rcg::read_rcg(path);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("rcg: the real server's game log gives episode_stats.csv's every column (fixtures)", "[rcg]") {
  for (const char* name : {"hand", "hold"}) {
    const std::string base = std::string("v19-") + name + "-log";
    const auto shows = rcg::read_rcg(fixture(base + ".rcg.gz"));
    const auto eps = rcg::read_kwy(fixture(base + ".kwy"));
    CHECK(shows.front().time == 0);
    CHECK(shows.back().time == eps.back().end);
    for (const auto& s : shows) CHECK(s.players.size() == 5);  // 3 keepers, 2 takers active
    const auto stats = rcg::log_stats(shows, eps, true, base);
    CHECK(check_against_csv(stats, fixture("episode_stats.csv"), base) == eps.size() - 1);
  }
}

TEST_CASE("rcg: all 908 episodes of the shared data's four game logs", "[rcg]") {
  const std::string dir = real_dir();
  if (dir.empty()) {
    WARN("../shared/data/keepaway-real not found (set CHATRL_KEEPAWAY_REAL): only the fixtures are checked");
    return;
  }
  std::size_t total = 0;
  for (const std::string run : {"v19-hand-log", "v19-random-log", "v19-hold-log", "variants/v19-hold-O0-log"}) {
    const auto shows = rcg::read_rcg(dir + "/" + run + ".rcg.gz");
    const auto eps = rcg::read_kwy(dir + "/" + run + ".kwy");
    const auto stats = rcg::log_stats(shows, eps, true, run);
    total += check_against_csv(stats, dir + "/episode_stats.csv", std::filesystem::path(run).filename().string());
  }
  CHECK(total == 908);
}

namespace {
/// Records every show of a chatrl run, and the commands, for the checks below.
struct Capture : rcg::ShowObserver<Q16_16> {
  std::vector<rcg::Show> shows;
  std::vector<ka::Commands<Q16_16>> cmds;
  std::vector<ka::World<Q16_16>> before;
  void cycle(const ka::World<Q16_16>& b, const ka::Commands<Q16_16>& c, const ka::World<Q16_16>& a, ka::EndCause e) {
    before.push_back(b);
    cmds.push_back(c);
    rcg::ShowObserver<Q16_16>::cycle(b, c, a, e);
  }
  void on_show(rcg::Show s, ka::EndCause) override { shows.push_back(std::move(s)); }
};
}  // namespace

TEST_CASE("rcg: chatrl's shows read back as written, with the server's counters", "[rcg]") {
  ka::Game<Q16_16> game(ka::Era::v19, 7);
  ka::BenchmarkPolicy<Q16_16> brain(ka::PolicyKind::hand, 7);
  Capture cap;
  for (int e = 0; e < 5; ++e) (void)game.episode(brain, cap);
  REQUIRE(cap.shows.size() > 100);
  std::uint32_t kick_cmds = 0, faults = 0, kicks_in_reach = 0;
  for (std::size_t t = 0; t < cap.shows.size(); ++t) {
    std::string line;
    rcg::format_show_line(line, cap.shows[t]);
    REQUIRE(line.back() == '\n');
    line.pop_back();
    const rcg::Show back = rcg::parse_show_line(line, "mem", t + 1);
    std::string again;
    rcg::format_show_line(again, back);
    again.pop_back();
    CHECK(again == line);  // the printed values are exactly the parsed ones
    CHECK(back.time == cap.shows[t].time);
    REQUIRE(back.players.size() == 5);
    for (std::size_t i = 0; i < 5; ++i) {
      const auto& p = back.players[i];
      // The world the kick was decided in, in double: within the kickable area (player_size + ball_size +
      // kickable_margin, 1.085 m) the kick reaches the ball, else it is a fault (rcssserver Player::kick).
      const ka::World<Q16_16>& w = cap.before[t];
      const double reach = std::hypot(w.ball.pos.x.to_double() - w.players[i].pos.x.to_double(),
                                      w.ball.pos.y.to_double() - w.players[i].pos.y.to_double());
      const std::uint32_t before = t == 0 ? 0 : cap.shows[t - 1].players[i].kicks;
      if (cap.cmds[t][i].type == ka::CommandType::kick) {
        ++kick_cmds;
        CHECK((p.flags & ka::RCG_KICK) != 0);
        if (reach < 1.085 - 1e-4) {
          CHECK((p.flags & ka::RCG_KICK_FAULT) == 0);
          CHECK(p.kicks == before + 1);
          ++kicks_in_reach;
        } else if (reach > 1.085 + 1e-4) {
          CHECK((p.flags & ka::RCG_KICK_FAULT) != 0);
          CHECK(p.kicks == before);
          ++faults;
        }
      } else {
        CHECK((p.flags & (ka::RCG_KICK | ka::RCG_KICK_FAULT)) == 0);
        CHECK(p.kicks == before);
      }
    }
  }
  CHECK(kicks_in_reach > 20);
  CHECK(kicks_in_reach + faults <= kick_cmds);
}

TEST_CASE("rcg: a streamed chatrl log reads back as its run, statistics included", "[rcg]") {
  Scratch s("stream");
  const std::string path = s.path("run.rcg");
  ka::Game<Q16_16> game(ka::Era::v19, 3);
  ka::Game<Q16_16> twin(ka::Era::v19, 3);
  ka::BenchmarkPolicy<Q16_16> brain(ka::PolicyKind::hand, 3), brain2(ka::PolicyKind::hand, 3);
  std::vector<rcg::KwyEpisode> eps;
  {
    rcg::RcgWriter<Q16_16> w(path, game.world(), game.sim().rules());
    for (int e = 0; e < 4; ++e) {
      const auto r = game.episode(brain, w);
      eps.push_back({r.episode, r.start, r.end, ka::end_code(r.cause)});
    }
    CHECK(!std::filesystem::exists(path));  // only the .tmp until finish()
    chatrl::host_io::StagedFile staged = w.finish();
    CHECK(!std::filesystem::exists(path));  // finish() stages it: published with the run's other outputs
    CHECK(std::filesystem::exists(path + ".tmp"));
    CHECK(staged.publish().empty());
  }
  CHECK(std::filesystem::exists(path));
  CHECK(!std::filesystem::exists(path + ".tmp"));
  const auto shows = rcg::read_rcg(path);
  CHECK(shows.front().time == 0);
  CHECK(shows.back().time == eps.back().end);
  // The same statistics from the file as from the observer that never wrote one.
  rcg::StatsObserver<Q16_16> obs(twin.world());
  for (int e = 0; e < 4; ++e) (void)twin.episode(brain2, obs);
  const auto from_file = rcg::log_stats(shows, eps, false, path);
  REQUIRE(from_file.size() == obs.stats().size());
  for (std::size_t i = 0; i < from_file.size(); ++i) {
    CHECK(from_file[i].start == obs.stats()[i].start);
    CHECK(from_file[i].passes == obs.stats()[i].passes);
    CHECK(from_file[i].keeper_kicks == obs.stats()[i].keeper_kicks);
    CHECK(from_file[i].keeper_kickable_cycles == obs.stats()[i].keeper_kickable_cycles);
    CHECK(from_file[i].mean_taker_dist_to_holder == obs.stats()[i].mean_taker_dist_to_holder);
  }
  // An unfinished writer leaves nothing behind.
  {
    rcg::RcgWriter<Q16_16> w(s.path("dropped.rcg"), game.world(), game.sim().rules());
    (void)game.episode(brain, w);
  }
  CHECK(!std::filesystem::exists(s.path("dropped.rcg")));
  CHECK(!std::filesystem::exists(s.path("dropped.rcg.tmp")));
  // Neither does a finished one that is never published (another output of the run failed).
  {
    rcg::RcgWriter<Q16_16> w(s.path("unpublished.rcg"), game.world(), game.sim().rules());
    (void)game.episode(brain, w);
    const chatrl::host_io::StagedFile staged = w.finish();
  }
  CHECK(!std::filesystem::exists(s.path("unpublished.rcg")));
  CHECK(!std::filesystem::exists(s.path("unpublished.rcg.tmp")));
}

TEST_CASE("rcg: malformed and truncated logs give file:line errors", "[rcg]") {
  Scratch s("bad");
  const std::string good = chatrl::bench::read_file_maybe_gzip(fixture("v19-hold-log.rcg.gz"));
  // Header (23 lines) and the first shows.
  std::size_t cut = 0;
  for (int i = 0; i < 26; ++i) cut = good.find('\n', cut) + 1;
  const std::string head = good.substr(0, cut);
  const auto bad = [&](const std::string& name, const std::string& text) {
    spit(s.path(name), text);
    return error_of(s.path(name));
  };
  CHECK(error_of(s.path("missing.rcg")).find("missing.rcg: error: cannot open") != std::string::npos);
  CHECK(bad("empty.rcg", "") == s.path("empty.rcg") + ":1: error: empty game log");
  CHECK(bad("v4.rcg", "ULG4\n") == s.path("v4.rcg") + ":1: error: not a version 5 text game log (expected ULG5, got 'ULG4')");
  // Cut in the middle of a show line: no newline at the end.
  CHECK(bad("cut.rcg", head + good.substr(cut, 700)) ==
        s.path("cut.rcg") + ":27: error: truncated log (last line has no newline)");
  // A show line cut short but ended by a newline.
  CHECK(bad("short.rcg", head + good.substr(cut, 700) + "\n").rfind(s.path("short.rcg") + ":27: error: ", 0) == 0);
  // A gap in the cycles.
  std::string gap = head;
  const std::size_t next = good.find('\n', cut) + 1;
  gap += good.substr(next, good.find('\n', next) + 1 - next);  // show 4 after show 2
  CHECK(bad("gap.rcg", gap) == s.path("gap.rcg") + ":27: error: show 4 after show 2 (cycles must follow one another)");
  // A bad number and an unknown line.
  std::string nan_line = head + "(show 3 ((b) nan -6 0 0))\n";
  CHECK(bad("nan.rcg", nan_line) == s.path("nan.rcg") + ":27: error: bad number 'nan'");
  CHECK(bad("junk.rcg", head + "hello\n") == s.path("junk.rcg") + ":27: error: unexpected line 'hello'");
  // A .kwy whose sizes are not 3v2, and one with a broken line.
  spit(s.path("4v3.kwy"), "# Keepers: 4\n# Takers:  3\n");
  try {
    (void)rcg::read_kwy(s.path("4v3.kwy"));
    FAIL("no error");
  } catch (const UsageError& e) {
    CHECK(std::string(e.what()) == s.path("4v3.kwy") + ":1: error: the log has 4 keepers, expected 3");
  }
  spit(s.path("bad.kwy"), "1\t0\t33\t33\tt\n2\t33\t55\t21\to\n");
  try {
    (void)rcg::read_kwy(s.path("bad.kwy"));
    FAIL("no error");
  } catch (const UsageError& e) {
    CHECK(std::string(e.what()) == s.path("bad.kwy") + ":2: error: duration 21 is not end - start");
  }
  // Numbers out of range (sscanf's %lld would be undefined on the first) and a trailing field.
  const std::string expected = "error: expected 'episode start end duration o|t' (whole numbers 0 to 10^15), got '";
  for (const std::string line : {"1\t0\t99999999999999999999\t33\tt", "1\t0\t-33\t33\tt", "1\t0\t33\t33\tt\tx"}) {
    spit(s.path("range.kwy"), line + "\n");
    try {
      (void)rcg::read_kwy(s.path("range.kwy"));
      FAIL("no error for " + line);
    } catch (const UsageError& e) {
      CHECK(std::string(e.what()) == s.path("range.kwy") + ":1: " + expected + line + "'");
    }
  }
  spit(s.path("long.kwy"), "# Keepers: 30000000000\n");
  CHECK_THROWS_WITH(rcg::read_kwy(s.path("long.kwy")), s.path("long.kwy") + ":1: error: a header number is too long");
  // A header and no episodes, an empty file and a directory: errors, not an empty list (compare used to drop the
  // per-episode statistics without a word).
  spit(s.path("header.kwy"), "# Keepers: 3\n# Takers:  2\n# Region:  20 x 20\n#\n");
  CHECK_THROWS_WITH(rcg::read_kwy(s.path("header.kwy")),
                    s.path("header.kwy") + ":4: error: no episodes (the header and no episode lines)");
  spit(s.path("empty.kwy"), "");
  CHECK_THROWS_WITH(rcg::read_kwy(s.path("empty.kwy")),
                    s.path("empty.kwy") + ":1: error: no episodes (the header and no episode lines)");
  std::filesystem::create_directory(s.path("dir.kwy"));
  CHECK_THROWS_WITH(rcg::read_kwy(s.path("dir.kwy")), s.path("dir.kwy") + ": error: is a directory, not a file");
}
