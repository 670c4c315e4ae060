// SPDX-License-Identifier: MIT
// chat-train play --keys (issue #6): a human's key presses replayed from a file, for both domains. The recorded
// file is checked against the domain code itself: its actions are the keys, and replaying those actions in the
// same simulator gives the same states bit for bit. Plus quitting, a key file that runs out, and bad key files.
#include <catch2/catch.hpp>

#include "tools/tools_test_util.hpp"

#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/domains/mario/features.hpp"
#include "chatrl/domains/mario/level.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

using tools_test::run;

namespace {

namespace ka = chatrl::domains::keepaway;
namespace mario = chatrl::domains::mario;
using chatrl::Q16_16;

/// Replays a demonstration's actions as a Keepaway Brain and checks each decision's state against its row.
struct Replay {
  const chat_train::Demo& d;
  std::size_t next = 0;
  std::size_t mismatches = 0;
  std::size_t take(const ka::Features<Q16_16>& f) {
    if (next >= d.rows()) {
      ++mismatches;
      return 0;
    }
    for (std::size_t j = 0; j < f.size(); ++j)
      if (d.at(next, j) != static_cast<double>(f[j].raw()) / 65536.0) ++mismatches;
    return static_cast<std::size_t>(d.action[next++]);
  }
  std::size_t start(int, const ka::Features<Q16_16>& f) { return take(f); }
  std::size_t step(int, std::int32_t, const ka::Features<Q16_16>& f) { return take(f); }
  void end(int, std::int32_t) {}
};

}  // namespace

TEST_CASE("play: keepaway key presses become the rows of K1's decisions", "[tools][play]") {
  tools_test::Scratch s("play-keepaway");
  const std::string keys = s.path("keys.txt"), out = s.path("human.csv");
  // Hold, then a Pass1 and a Pass2 early in the first episode, then hold until the end.
  tools_test::spit(keys, "# a human at the keyboard\nh h h 1\nh*4 2   # pass to the far teammate\nh*5000\n");
  const auto r = run({"play", "--domain", "keepaway", "--keys", keys, "--episodes", "2", "--seed", "4", "--out", out});
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  const chat_train::Demo d = chat_train::read_csv(out);
  CHECK(d.domain == "keepaway");
  CHECK(d.extra_meta == std::vector<std::pair<std::string, std::string>>{{"source", "human"}, {"seed", "4"}, {"era", "v19"}});
  REQUIRE(d.rows() > 9);
  const std::vector<int> first(d.action.begin(), d.action.begin() + 9);
  CHECK(first == std::vector<int>{0, 0, 0, 1, 0, 0, 0, 0, 2});
  for (std::size_t i = 9; i < d.rows(); ++i) CHECK(d.action[i] == 0);
  CHECK(d.episode.front() == 0);
  CHECK(d.episode.back() == 1);

  // The same game, driven by the recorded actions: the same states, bit for bit, and two episodes exactly.
  Replay replay{d};
  ka::Game<Q16_16> game(ka::Era::v19, 4);
  std::vector<double> seconds;
  for (int e = 0; e < 2; ++e) seconds.push_back(game.episode(replay).duration() / 10.0);
  CHECK(replay.mismatches == 0);
  CHECK(replay.next == d.rows());
  CHECK(r.out.find("keepaway human: 2 episodes, " + std::to_string(d.rows()) + " rows") != std::string::npos);
  const auto st = chat_train::record::stats_of(seconds);
  CHECK(r.out.find("duration (s): mean " + chat_train::record::fmt(st.mean, 2)) != std::string::npos);
}

TEST_CASE("play: mario keys are the 12 actions, one per tick", "[tools][play]") {
  tools_test::Scratch s("play-mario");
  const std::string keys = s.path("keys.txt"), out = s.path("human.csv");
  // Every key once (ids 0..11 in order), then run right, jumping (right + jump) now and then, to the end.
  std::string text = "s a d w x q e z c i u o\n";
  for (int i = 0; i < 100; ++i) text += "d*20 e*12\n";  // 3,200 ticks: past the time limit
  tools_test::spit(keys, text);
  const auto r = run({"play", "--domain", "mario", "--keys", keys, "--episodes", "1", "--out", out});
  REQUIRE(r.status == 0);
  const chat_train::Demo d = chat_train::read_csv(out);
  CHECK(d.domain == "mario");
  CHECK(d.extra_meta == std::vector<std::pair<std::string, std::string>>{{"source", "human"}, {"level_seed", "0"}});
  REQUIRE(d.rows() > 12);
  for (int a = 0; a < 12; ++a) CHECK(d.action[static_cast<std::size_t>(a)] == a);
  CHECK(d.action[12] == 2);  // d: RIGHT
  CHECK(d.action[32] == 6);  // e: RIGHT_JUMP

  auto level = std::make_unique<mario::Level>();
  mario::generate_level(*level, {0, 0, mario::MAX_LENGTH_TILES, true});
  auto env = std::make_unique<mario::Env<mario::Px>>();
  env->reset(*level);
  std::size_t mismatches = 0, row = 0;
  for (; row < d.rows() && !env->done(); ++row) {
    for (std::size_t j = 0; j < mario::NUM_FEATURES; ++j)
      if (d.at(row, j) != env->features()[j]) ++mismatches;
    env->step(static_cast<std::size_t>(d.action[row]));
  }
  CHECK(mismatches == 0);
  CHECK(row == d.rows());
  CHECK(env->done());  // the file holds the whole episode, to its last tick
  CHECK(r.out.find("score (points): mean " + chat_train::record::fmt(env->score(), 1)) != std::string::npos);
}

TEST_CASE("play: q keeps the finished episodes; a key file that runs out drops the unfinished one", "[tools][play]") {
  tools_test::Scratch s("play-quit");
  const std::string keys = s.path("keys.txt"), one = s.path("one.csv"), quit = s.path("quit.csv"),
                    short_out = s.path("short.csv");
  tools_test::spit(keys, "h*5000\n");
  REQUIRE(run({"play", "--domain", "keepaway", "--keys", keys, "--episodes", "1", "--out", one}).status == 0);
  const std::size_t rows = chat_train::read_csv(one).rows();
  // Quit three decisions into the second episode: the file is the one-episode file.
  tools_test::spit(keys, "h*" + std::to_string(rows + 3) + " q h h h\n");
  REQUIRE(run({"play", "--domain", "keepaway", "--keys", keys, "--episodes", "5", "--out", quit}).status == 0);
  CHECK(tools_test::slurp(quit) == tools_test::slurp(one));
  // Keys that end inside the second episode: the same file, and a note on stderr.
  tools_test::spit(keys, "h*" + std::to_string(rows + 3) + "\n");
  const auto r = run({"play", "--domain", "keepaway", "--keys", keys, "--episodes", "5", "--out", short_out});
  REQUIRE(r.status == 0);
  CHECK(tools_test::slurp(short_out) == tools_test::slurp(one));
  CHECK(r.err == "play: " + keys + " ends inside episode 2; recorded 1 finished episodes\n");
}

TEST_CASE("play: bad key files are one located error, exit 2, nothing written", "[tools][play]") {
  tools_test::Scratch s("play-bad");
  const std::string keys = s.path("keys.txt"), old = s.path("old.csv");
  struct Bad {
    const char* domain;
    const char* text;
    std::string where_message;
  };
  const std::vector<Bad> bad = {
      {"keepaway", "h h\nh p h\n", "2:3: error: unknown key 'p' for keepaway (keys: h 1 2 q)"},
      {"keepaway", "h*0\n", "1:3: error: repeat count 0 out of range [1, 1000000]"},
      {"keepaway", "h*x\n", "1:3: error: repeat count must be an integer, got 'x'"},
      {"keepaway", "hh\n", "1:1: error: expected a key or KEY*COUNT, got 'hh'"},
      {"mario", "d d Q\nd k\n", "2:3: error: unknown key 'k' for mario (keys: s a d w x q e z c i u o Q)"},
      {"keepaway", "h\th\x01\n", "1:4: error: unexpected control character 0x01"},
      {"keepaway", "# nothing\nh h\n", "3:1: error: the key file ends before the first episode is over (2 keys used): "
                                       "nothing written"},
      {"mario", "", "1:1: error: the key file ends before the first episode is over (0 keys used): nothing written"},
  };
  for (const auto& b : bad) {
    tools_test::spit(keys, b.text);
    tools_test::spit(old, "precious\n");
    CAPTURE(b.text);
    const auto r = run({"play", "--domain", b.domain, "--keys", keys, "--out", old});
    CHECK(r.status == chat_train::EXIT_BAD_INPUT);
    CHECK(r.err == keys + ":" + b.where_message + "\n");
    CHECK(r.out.empty());
    CHECK(tools_test::slurp(old) == "precious\n");
    CHECK_FALSE(std::filesystem::exists(old + ".tmp"));
  }
  // A key file is capped at MAX_KEYS presses (10 x h*1000000 is exactly the cap; one more is refused).
  std::string huge;
  for (int i = 0; i < 10; ++i) huge += "h*1000000 ";
  tools_test::spit(keys, huge + "\n  h\n");
  const auto big = run({"play", "--domain", "keepaway", "--keys", keys, "--out", old});
  CHECK(big.status == chat_train::EXIT_BAD_INPUT);
  CHECK(big.err == keys + ":2:3: error: more than 10000000 key presses in one file\n");
  CHECK(tools_test::slurp(old) == "precious\n");
  const std::string missing = s.path("no-keys.txt");
  const auto r = run({"play", "--domain", "mario", "--keys", missing, "--out", old});
  CHECK(r.status == chat_train::EXIT_BAD_INPUT);
  CHECK(r.err == missing + ":1:1: error: cannot open file: No such file or directory\n");
  const auto o = run({"play", "--domain", "mario", "--keys", keys, "--seed", "3", "--out", old});
  CHECK(o.err == "chat-train: error: option '--seed' applies to --domain keepaway only\n");
}

TEST_CASE("play --label: a person's key for every state of a file, after --base's rows", "[tools][play]") {
  tools_test::Scratch s("play-label");
  const std::string states = s.path("asked.csv"), base = s.path("base.csv"), keys = s.path("keys.txt"),
                    out = s.path("labelled.csv"), with_base = s.path("with-base.csv");
  REQUIRE(run({"record", "--domain", "keepaway", "--source", "novice", "--episodes", "1", "--seed", "3", "--out", states})
              .status == 0);
  REQUIRE(run({"record", "--domain", "keepaway", "--source", "simple-response", "--episodes", "2", "--seed", "5",
               "--out", base})
              .status == 0);
  const chat_train::Demo in = chat_train::read_csv(states), b = chat_train::read_csv(base);
  REQUIRE(in.rows() >= 3);
  // Pass2, Pass1, then Hold for every other state.
  tools_test::spit(keys, "2 1 h*" + std::to_string(in.rows() - 2) + "\n");
  const auto r = run({"play", "--domain", "keepaway", "--label", states, "--keys", keys, "--out", out});
  REQUIRE(r.status == 0);
  const chat_train::Demo d = chat_train::read_csv(out);
  REQUIRE(d.rows() == in.rows());
  CHECK(d.x == in.x);  // the states themselves, value for value
  CHECK(d.action[0] == 2);
  CHECK(d.action[1] == 1);
  CHECK(std::count(d.action.begin() + 2, d.action.end(), 0) == static_cast<long>(in.rows() - 2));
  CHECK(d.extra_meta == std::vector<std::pair<std::string, std::string>>{{"source", "human-label"}, {"states", states}});
  CHECK(r.out == "keepaway human labels: " + std::to_string(in.rows()) + " of " + std::to_string(in.rows()) +
                     " states, " + std::to_string(in.rows()) + " rows -> " + out + "\n");
  // --base: its rows first, unchanged; the labelled states as its next episode (2: its episodes are 0 and 1).
  REQUIRE(run({"play", "--domain", "keepaway", "--label", states, "--base", base, "--keys", keys, "--out", with_base})
              .status == 0);
  const chat_train::Demo w = chat_train::read_csv(with_base);
  REQUIRE(w.rows() == b.rows() + in.rows());
  CHECK(std::vector<int>(w.action.begin(), w.action.begin() + static_cast<long>(b.rows())) == b.action);
  CHECK(std::vector<int>(w.action.begin() + static_cast<long>(b.rows()), w.action.end()) == d.action);
  CHECK(w.episode.back() == 2);
  // q after two states keeps those two.
  tools_test::spit(keys, "1 1 q\n");
  REQUIRE(run({"play", "--domain", "keepaway", "--label", states, "--keys", keys, "--out", out}).status == 0);
  CHECK(chat_train::read_csv(out).rows() == 2);
}

TEST_CASE("play --label: a short key file, a wrong domain or a game option is an error, nothing written",
          "[tools][play]") {
  tools_test::Scratch s("play-label-bad");
  const std::string states = s.path("asked.csv"), mario = s.path("mario.csv"), keys = s.path("keys.txt"),
                    old = s.path("old.csv");
  REQUIRE(run({"record", "--domain", "keepaway", "--source", "novice", "--episodes", "1", "--out", states}).status == 0);
  REQUIRE(run({"record", "--domain", "mario", "--source", "player", "--episodes", "1", "--out", mario}).status == 0);
  const std::size_t n = chat_train::read_csv(states).rows();
  tools_test::spit(old, "precious\n");
  tools_test::spit(keys, "h h\n");
  auto r = run({"play", "--domain", "keepaway", "--label", states, "--keys", keys, "--out", old});
  CHECK(r.status == chat_train::EXIT_BAD_INPUT);
  CHECK(r.err == keys + ":2:1: error: the key file ends after 2 of " + std::to_string(n) + " states: nothing written\n");
  r = run({"play", "--domain", "keepaway", "--label", mario, "--keys", keys, "--out", old});
  CHECK(r.status == chat_train::EXIT_BAD_INPUT);
  CHECK(r.err == mario + ":1:1: error: a keepaway demonstration has domain=keepaway and 13 features, got domain=mario "
                         "and 27\n");
  r = run({"play", "--domain", "keepaway", "--label", states, "--keys", keys, "--episodes", "3", "--out", old});
  CHECK(r.err == "chat-train: error: option '--episodes' does not apply to --label (no game is played)\n");
  r = run({"play", "--domain", "keepaway", "--base", states, "--keys", keys, "--out", old});
  CHECK(r.err == "chat-train: error: option '--base' needs --label\n");
  tools_test::spit(keys, "q\n");
  r = run({"play", "--domain", "keepaway", "--label", states, "--keys", keys, "--out", old});
  CHECK(r.err == "chat-train: error: quit before the first state was labelled: nothing written\n");
  CHECK(tools_test::slurp(old) == "precious\n");
}
