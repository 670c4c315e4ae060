// SPDX-License-Identifier: MIT
// chat-train record (issue #6): demonstrations from the scripted and learned demonstrators, checked against an
// independent run of the same domain code (every row is a decision the demonstrator made, feature bits equal),
// determinism (same seed, same bytes), and the bad-option rules (exit 2, one line, nothing written).
#include <catch2/catch.hpp>

#include "tools/tools_test_util.hpp"

#include "chatrl/domains/cartpole/cartpole.hpp"
#include "chatrl/domains/cartpole/demonstrators.hpp"
#include "chatrl/domains/keepaway/demonstrators.hpp"
#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/domains/mario/demonstrators.hpp"
#include "chatrl/domains/mario/level.hpp"

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

using tools_test::run;

namespace {

namespace ka = chatrl::domains::keepaway;
namespace mario = chatrl::domains::mario;
namespace cp = chatrl::domains::cartpole;
using chatrl::Q16_16;

/// A recorded Cartpole value back in Q8.24: the recording writes raw / 2^24, which a double holds exactly.
cp::State cartpole_state(double v) {
  return cp::State::from_raw(static_cast<std::int32_t>(std::ldexp(v, cp::State::FRAC_BITS)));
}

/// A Keepaway Brain that wraps a demonstrator and keeps every decision (features, action) it made.
struct Witness {
  ka::Demonstrator<Q16_16> inner;
  std::vector<double> x;
  std::vector<int> action;
  std::size_t keep(const ka::Features<Q16_16>& f, std::size_t a) {
    for (const auto& v : f) x.push_back(static_cast<double>(v.raw()) / 65536.0);
    action.push_back(static_cast<int>(a));
    return a;
  }
  std::size_t start(int k, const ka::Features<Q16_16>& f) { return keep(f, inner.start(k, f)); }
  std::size_t step(int k, std::int32_t r, const ka::Features<Q16_16>& f) { return keep(f, inner.step(k, r, f)); }
  void end(int k, std::int32_t r) { inner.end(k, r); }
};

}  // namespace

TEST_CASE("record: a keepaway row is each decision of the demonstrator, in the framework's variables", "[tools][record]") {
  tools_test::Scratch s("record-keepaway");
  const std::string out = s.path("demo.csv");
  const auto r = run({"record", "--domain", "keepaway", "--source", "novice", "--episodes", "4", "--seed", "11", "--out", out});
  REQUIRE(r.status == 0);
  const chat_train::Demo d = chat_train::read_csv(out);
  CHECK(d.domain == "keepaway");
  CHECK(d.num_actions == 3);
  CHECK(d.action_names == std::vector<std::string>{"hold", "pass1", "pass2"});
  REQUIRE(d.num_features() == ka::NUM_STATE_VARS);
  CHECK(d.feature_names[ka::K1_C] == "dist_k1_c");
  CHECK(d.feature_names[ka::K1_T1] == "dist_k1_t1");
  CHECK(d.feature_names[ka::K3_ANG_MIN] == "min_ang_k3");
  CHECK(d.extra_meta[0] == std::pair<std::string, std::string>{"source", "novice"});

  // The same demonstrator and game, run here: the same decisions, bit for bit, episode by episode.
  Witness w{ka::Demonstrator<Q16_16>(ka::DemonstratorKind::novice, 11), {}, {}};
  ka::Game<Q16_16> game(ka::Era::v19, 11);
  std::vector<long long> episode;
  std::vector<double> seconds;
  for (long long e = 0; e < 4; ++e) {
    const std::size_t before = w.action.size();
    seconds.push_back(game.episode(w).duration() / 10.0);
    episode.insert(episode.end(), w.action.size() - before, e);
  }
  CHECK(d.x == w.x);
  CHECK(d.action == w.action);
  CHECK(d.episode == episode);
  const chat_train::record::Stats st = chat_train::record::stats_of(seconds);
  CHECK(r.out.find("4 episodes, " + std::to_string(w.action.size()) + " rows") != std::string::npos);
  CHECK(r.out.find("mean " + chat_train::record::fmt(st.mean, 2) + ", std " + chat_train::record::fmt(st.std, 2)) !=
        std::string::npos);
}

TEST_CASE("record: a mario row is each tick of the scripted player", "[tools][record]") {
  tools_test::Scratch s("record-mario");
  const std::string out = s.path("demo.csv");
  const auto r = run({"record", "--domain", "mario", "--source", "player", "--episodes", "2", "--seed", "3", "--out", out});
  REQUIRE(r.status == 0);
  const chat_train::Demo d = chat_train::read_csv(out);
  CHECK(d.domain == "mario");
  CHECK(d.num_actions == mario::NUM_ACTIONS);
  REQUIRE(d.num_features() == mario::NUM_FEATURES);
  CHECK(d.feature_names[mario::feature::CAN_JUMP] == "can_jump");
  CHECK(d.feature_names[mario::feature::OBSTACLE + 2] == "obstacle_ahead_head");

  auto level = std::make_unique<mario::Level>();
  mario::generate_level(*level, {0, 0, mario::MAX_LENGTH_TILES, true});
  auto env = std::make_unique<mario::Env<mario::Px>>();
  mario::ScriptedPlayer player(3);
  std::size_t row = 0;
  std::vector<double> scores;
  for (long long e = 0; e < 2; ++e) {
    env->reset(*level);
    player.reset();
    while (!env->done()) {
      const std::size_t a = player.act(env->features());
      REQUIRE(row < d.rows());
      for (std::size_t j = 0; j < mario::NUM_FEATURES; ++j) REQUIRE(d.at(row, j) == env->features()[j]);
      REQUIRE(d.action[row] == static_cast<int>(a));
      REQUIRE(d.episode[row] == e);
      ++row;
      env->step(a);
    }
    scores.push_back(env->score());
  }
  CHECK(row == d.rows());
  const chat_train::record::Stats st = chat_train::record::stats_of(scores);
  CHECK(r.out.find("score (points): mean " + chat_train::record::fmt(st.mean, 1)) != std::string::npos);
}

TEST_CASE("record: a cartpole row is each step of the demonstrator, from run_controller_episode's draws",
          "[tools][record][cartpole]") {
  tools_test::Scratch s("record-cartpole");
  for (const cp::Demonstrator who : {cp::Demonstrator::pd, cp::Demonstrator::mediocre}) {
    const std::string source = cp::to_string(who);
    const std::string out = s.path(source + ".csv");
    constexpr long long EPISODES = 3;
    constexpr std::uint64_t SEED = 7;
    CAPTURE(source, SEED);
    const auto r = run({"record", "--domain", "cartpole", "--source", source, "--episodes", std::to_string(EPISODES),
                        "--seed", std::to_string(SEED), "--out", out});
    REQUIRE(r.status == 0);
    const chat_train::Demo d = chat_train::read_csv(out);
    CHECK(d.domain == "cartpole");
    CHECK(d.num_actions == cp::NUM_ACTIONS);
    CHECK(d.action_names == std::vector<std::string>{"left", "right"});
    CHECK(d.feature_names == std::vector<std::string>{"x", "x_dot", "theta", "theta_dot"});
    CHECK(d.extra_meta[0] == std::pair<std::string, std::string>{"source", source});

    // Row count: the episode lengths run_controller_episode gives for the same seed (what `chat-bench eval` runs).
    const cp::LinearController<cp::State> controller(who);
    chatrl::Pcg32 bench_rng(SEED, cp::STREAM);
    cp::CartPole<cp::State> bench_env;
    std::vector<double> steps;
    std::size_t total = 0;
    for (long long e = 0; e < EPISODES; ++e) {
      steps.push_back(cp::run_controller_episode(bench_env, controller, bench_rng));
      total += static_cast<std::size_t>(steps.back());
    }
    REQUIRE(d.rows() == total);
    if (who == cp::Demonstrator::pd) CHECK(total == 3 * cp::MAX_EPISODE_STEPS);

    // The same controller and draws, run here: every row is the state before a step, bit for bit, and the action
    // the demonstrator took there; the generator ends where the benchmark's did (same number of draws).
    chatrl::Pcg32 rng(SEED, cp::STREAM);
    cp::CartPole<cp::State> env;
    std::size_t row = 0;
    for (long long e = 0; e < EPISODES; ++e) {
      env.reset(rng);
      while (env.steps() < cp::MAX_EPISODE_STEPS) {
        const auto obs = env.observation();
        const std::size_t a = controller.act(obs, rng);
        REQUIRE(row < d.rows());
        for (std::size_t j = 0; j < cp::NUM_FEATURES; ++j) REQUIRE(cartpole_state(d.at(row, j)) == obs[j]);
        REQUIRE(d.action[row] == static_cast<int>(a));
        REQUIRE(d.episode[row] == e);
        ++row;
        if (env.step(a)) break;
      }
    }
    CHECK(row == d.rows());
    CHECK(rng.state() == bench_rng.state());
    const chat_train::record::Stats st = chat_train::record::stats_of(steps);
    CHECK(r.out.find("cartpole " + source + ": 3 episodes, " + std::to_string(total) + " rows") != std::string::npos);
    CHECK(r.out.find("episode steps: mean " + chat_train::record::fmt(st.mean, 1) + ", std " +
                     chat_train::record::fmt(st.std, 1)) != std::string::npos);
  }
}

TEST_CASE("record: replaying a cartpole recording's actions reproduces its states, and its rows follow the control law",
          "[tools][record][cartpole]") {
  tools_test::Scratch s("record-cartpole-replay");
  for (const cp::Demonstrator who : {cp::Demonstrator::pd, cp::Demonstrator::mediocre}) {
    const std::string source = cp::to_string(who);
    const std::string out = s.path(source + ".csv");
    CAPTURE(source);
    REQUIRE(run({"record", "--domain", "cartpole", "--source", source, "--episodes", "4", "--seed", "3", "--out", out})
                .status == 0);
    const chat_train::Demo d = chat_train::read_csv(out);
    const cp::LinearController<cp::State> controller(who);
    // From each episode's first row, the recorded actions alone drive the simulator through every later row (no
    // generator: the recording holds the slips), and the episode ends where the recording does: a failure, or 500.
    cp::CartPole<cp::State> env;
    std::size_t noiseless = 0;
    for (std::size_t row = 0; row < d.rows(); ++row) {
      CAPTURE(row);
      cp::CartPole<cp::State>::Observation obs{};
      for (std::size_t j = 0; j < cp::NUM_FEATURES; ++j) obs[j] = cartpole_state(d.at(row, j));
      const bool first = row == 0 || d.episode[row] != d.episode[row - 1];
      if (first) {
        env.place(obs);
      } else {
        REQUIRE(env.observation() == obs);
      }
      if (controller.decide(obs) == static_cast<std::size_t>(d.action[row])) ++noiseless;
      const bool failed = env.step(static_cast<std::size_t>(d.action[row]));
      const bool last = row + 1 == d.rows() || d.episode[row + 1] != d.episode[row];
      REQUIRE(last == (failed || env.steps() == cp::MAX_EPISODE_STEPS));
    }
    // 5 % of the steps are a coin flip, so about 2.5 % disagree with the noiseless law: 4 % bounds it with
    // margin (at least 2,000 pd rows; the mediocre demonstrator's 4 episodes are about 340).
    const double agree = static_cast<double>(noiseless) / static_cast<double>(d.rows());
    CAPTURE(noiseless, d.rows());
    CHECK(agree > 0.96);
    if (who == cp::Demonstrator::pd) CHECK(d.rows() == 4 * cp::MAX_EPISODE_STEPS);
  }
}

TEST_CASE("record: the same options give the same bytes, another seed other bytes", "[tools][record]") {
  tools_test::Scratch s("record-determinism");
  struct Case {
    std::vector<std::string> args;
  };
  const std::vector<Case> cases = {
      {{"--domain", "keepaway", "--source", "simple-response", "--episodes", "3"}},
      {{"--domain", "keepaway", "--source", "complex-strategy", "--episodes", "3"}},
      {{"--domain", "keepaway", "--source", "learned-policy", "--episodes", "2", "--train-hours", "0.05"}},
      {{"--domain", "mario", "--source", "player", "--episodes", "1"}},
      {{"--domain", "mario", "--source", "learned-policy", "--episodes", "1", "--train-episodes", "3",
        "--play-epsilon", "0.1"}},
      {{"--domain", "cartpole", "--source", "pd", "--episodes", "2"}},
      {{"--domain", "cartpole", "--source", "mediocre", "--episodes", "5"}},
  };
  for (const auto& c : cases) {
    std::vector<std::string> files;
    for (const char* seed : {"5", "5", "6"}) {
      std::vector<std::string> a = {"record"};
      a.insert(a.end(), c.args.begin(), c.args.end());
      files.push_back(s.path("d" + std::to_string(files.size()) + ".csv"));
      for (const char* x : {"--seed", seed, "--out"}) a.emplace_back(x);
      a.push_back(files.back());
      CAPTURE(c.args[1], c.args[3], seed);
      REQUIRE(run(a).status == 0);
    }
    CAPTURE(c.args[1], c.args[3]);
    CHECK(tools_test::slurp(files[0]) == tools_test::slurp(files[1]));
    CHECK(tools_test::slurp(files[0]) != tools_test::slurp(files[2]));
    CHECK_FALSE(std::filesystem::exists(files[0] + ".tmp"));
  }
}

TEST_CASE("record: the meta line names the source, seed and rules", "[tools][record]") {
  tools_test::Scratch s("record-meta");
  const std::string out = s.path("d.csv");
  REQUIRE(run({"record", "--domain", "keepaway", "--source", "simple-response", "--episodes", "1", "--seed", "9",
               "--era", "2003", "--out", out})
              .status == 0);
  const std::string text = tools_test::slurp(out);
  CHECK(text.rfind("# chatrl-demo v1 domain=keepaway features=13 actions=3 source=simple-response seed=9 era=2003\n"
                   "# action 0 = hold\n# action 1 = pass1\n# action 2 = pass2\n"
                   "episode,dist_k1_c,dist_k1_k2,dist_k1_k3,dist_k1_t1,dist_k1_t2,dist_k2_c,dist_k3_c,dist_t1_c,"
                   "dist_t2_c,min_dist_k2_t,min_dist_k3_t,min_ang_k2,min_ang_k3,action\n",
                   0) == 0);
  // ARFF by extension, with the same meta line.
  const std::string arff = s.path("d.arff");
  REQUIRE(run({"record", "--domain", "mario", "--source", "player", "--episodes", "1", "--out", arff}).status == 0);
  CHECK(tools_test::slurp(arff).rfind("% chatrl-demo v1 domain=mario features=27 actions=12 source=player seed=1 "
                                      "level_seed=0\n@relation mario\n",
                                      0) == 0);
  const std::string cart = s.path("c.csv");
  REQUIRE(run({"record", "--domain", "cartpole", "--source", "mediocre", "--episodes", "1", "--seed", "4", "--out",
               cart})
              .status == 0);
  CHECK(tools_test::slurp(cart).rfind("# chatrl-demo v1 domain=cartpole features=4 actions=2 source=mediocre seed=4\n"
                                      "# action 0 = left\n# action 1 = right\n"
                                      "episode,x,x_dot,theta,theta_dot,action\n",
                                      0) == 0);
}

TEST_CASE("record: bad options are one line, exit 2, nothing written, old output untouched", "[tools][record]") {
  tools_test::Scratch s("record-bad");
  const std::string old = s.path("old.csv");
  struct Bad {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Bad> bad = {
      {{"--domain", "chess", "--source", "novice"}, "unknown domain 'chess' (domains: keepaway, mario, cartpole)"},
      {{"--domain", "cartpole", "--source", "novice"}, "unknown cartpole source 'novice' (sources: pd, mediocre)"},
      {{"--domain", "cartpole", "--source", "pd", "--era", "v19"}, "option '--era' applies to --domain keepaway only"},
      {{"--domain", "cartpole", "--source", "pd", "--train-hours", "1"},
       "option '--train-hours' applies to --domain keepaway only"},
      {{"--domain", "cartpole", "--source", "mediocre", "--level-seed", "1"},
       "option '--level-seed' applies to --domain mario only"},
      {{"--domain", "cartpole", "--source", "pd", "--play-epsilon", "0"},
       "option '--play-epsilon' applies to --domain mario only"},
      {{"--domain", "cartpole", "--source", "pd", "--episodes", "-3"}, "option '--episodes' must be in [1, 1000000]"},
      {{"--domain", "keepaway", "--source", "player"},
       "unknown keepaway source 'player' (sources: simple-response, complex-strategy, novice, learned-policy)"},
      {{"--domain", "mario", "--source", "novice"}, "unknown mario source 'novice' (sources: player, learned-policy)"},
      {{"--domain", "keepaway", "--source", "novice", "--episodes", "0"}, "option '--episodes' must be in [1, 1000000]"},
      {{"--domain", "keepaway", "--source", "novice", "--seed", "x"}, "option '--seed' needs an integer, got 'x'"},
      {{"--domain", "keepaway", "--source", "novice", "--level-seed", "1"},
       "option '--level-seed' applies to --domain mario only"},
      {{"--domain", "keepaway", "--source", "novice", "--train-hours", "1"},
       "option '--train-hours' applies to --source learned-policy only"},
      {{"--domain", "keepaway", "--source", "learned-policy", "--train-hours", "0"},
       "option '--train-hours' must be in (0, 1000]"},
      {{"--domain", "keepaway", "--source", "novice", "--era", "1998"}, "option '--era' must be v19 or 2003, got '1998'"},
      {{"--domain", "mario", "--source", "player", "--era", "v19"}, "option '--era' applies to --domain keepaway only"},
      {{"--domain", "mario", "--source", "learned-policy", "--play-epsilon", "2"},
       "option '--play-epsilon' must be in [0, 1]"},
      {{"--source", "novice"}, "missing required option '--domain' (see --help)"},
  };
  for (const auto& b : bad) {
    tools_test::spit(old, "precious\n");
    std::vector<std::string> a = {"record"};
    a.insert(a.end(), b.args.begin(), b.args.end());
    a.emplace_back("--out");
    a.push_back(old);
    CAPTURE(b.message);
    const auto r = run(a);
    CHECK(r.status == chat_train::EXIT_BAD_INPUT);
    CHECK(r.err == "chat-train: error: " + b.message + "\n");
    CHECK(r.out.empty());
    CHECK(tools_test::slurp(old) == "precious\n");
    CHECK_FALSE(std::filesystem::exists(old + ".tmp"));
  }
  // An output that cannot be written is a located error on the output path.
  const std::string nowhere = s.path("no-such-dir/d.csv");
  const auto r = run({"record", "--domain", "keepaway", "--source", "novice", "--episodes", "1", "--out", nowhere});
  CHECK(r.status == chat_train::EXIT_BAD_INPUT);
  CHECK(r.err == nowhere + ":1:1: error: no such directory: " + s.path("no-such-dir") + "\n");
  CHECK_FALSE(std::filesystem::exists(nowhere));
  // An output that is a directory is refused before the recording runs: one line, nothing on stdout, no PATH.tmp.
  const std::string dir = s.path("a-dir");
  std::filesystem::create_directory(dir);
  const auto d = run({"record", "--domain", "cartpole", "--source", "pd", "--episodes", "3", "--out", dir});
  CHECK(d.status == chat_train::EXIT_BAD_INPUT);
  CHECK(d.err == dir + ":1:1: error: is a directory, not a file\n");
  CHECK(d.out.empty());
  CHECK_FALSE(std::filesystem::exists(dir + ".tmp"));
  // An empty value is not a path (it used to write ".tmp" and exit 0).
  const auto e = run({"record", "--domain", "cartpole", "--source", "pd", "--episodes", "1", "--out", ""});
  CHECK(e.status == chat_train::EXIT_BAD_INPUT);
  CHECK(e.err == "chat-train: error: option '--out' needs a value, got ''\n");
  CHECK_FALSE(std::filesystem::exists(".tmp"));
}
