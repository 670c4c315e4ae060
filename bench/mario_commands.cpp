// SPDX-License-Identifier: MIT
// mario_commands.cpp: `chat-bench eval --domain mario` (the baseline policies over level seeds, the research
// notes' table 4.2) and `chat-bench learn --domain mario` (no-prior Q-learning on a fixed level, CHAT section
// 5 parameters, trials in parallel). Scores are the sum of per-tick rewards = final intermediate reward + 1.
#include "commands.hpp"
#include "report.hpp"
#include "runner.hpp"

#include "chatrl/domains/mario/demonstrators.hpp"
#include "chatrl/domains/mario/agent.hpp"
#include "chatrl/domains/mario/policies.hpp"

#include <chrono>
#include <climits>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace chatrl::bench {

int mario_eval(const Args& args);
int mario_learn(const Args& args);

namespace {

namespace mario = chatrl::domains::mario;

inline constexpr std::uint64_t AGENT_STREAM = 0x6167656e74ULL;  // agent RNGs, apart from the level streams

using runner::seconds_since;

mario::Policy parse_policy(const std::string& p) {
  if (p == "noop") return mario::Policy::noop;
  if (p == "random") return mario::Policy::random;
  if (p == "forward-jumper") return mario::Policy::forward_jumper;
  return mario::Policy::forward_jumper_run;
}

/// Engine ticks per second with no features and no policy: random action keys, one core.
double engine_speed(std::int64_t episodes, std::uint64_t seed, std::int32_t difficulty) {
  auto level = std::make_unique<mario::Level>();
  auto engine = std::make_unique<mario::Engine<mario::Px>>();
  Pcg32 rng(seed, AGENT_STREAM);
  std::int64_t ticks = 0;
  double busy = 0;
  for (std::int64_t e = 0; e < episodes; ++e) {
    mario::generate_level(*level, {seed + static_cast<std::uint64_t>(e), difficulty, mario::MAX_LENGTH_TILES, true});
    const auto t0 = std::chrono::steady_clock::now();
    engine->reset(*level);
    // The forward jumper's key pattern without its features: RIGHT, JUMP held for 8 ticks of every 9.
    for (std::int32_t t = 0; !engine->done(); ++t) {
      engine->set_keys(static_cast<std::uint8_t>(mario::key::RIGHT | (t % 9 != 0 ? mario::key::JUMP : 0)));
      engine->tick();
    }
    busy += seconds_since(t0);
    ticks += engine->ticks();
    (void)rng;
  }
  return busy > 0 ? static_cast<double>(ticks) / busy : 0.0;
}

/// One learning trial: per episode its score, win (1/0) and ticks; the trial's busy seconds.
struct LearnCurve {
  std::vector<double> scores, wins, ticks;
  double seconds = 0;
  std::size_t agent_bytes = 0;  ///< sizeof the agent: its Q-table, the learner's trace index and scratch
};

template <std::size_t Memory>
struct LearnRun {
  using Agent = mario::Agent<Q16_16, Memory>;
  using Unit = typename Agent::Unit;
  using Curve = LearnCurve;

  static Curve trial(const mario::Level& level, std::int64_t episodes, std::uint64_t seed, std::int64_t t, double alpha,
                     double epsilon, double gamma, mario::TieBreak ties, runner::Counter& done) {
    auto p = mario::default_params<Q16_16>();
    p.alpha = Unit::from_double(alpha);
    p.gamma = Unit::from_double(gamma);
    auto env = std::make_unique<mario::Env<mario::Px>>();
    Pcg32 rng(seed, AGENT_STREAM + static_cast<std::uint64_t>(t));
    auto agent = std::make_unique<Agent>(p, EpsilonGreedy<Unit>(Unit::from_double(epsilon), ties), rng);
    Curve c;
    c.agent_bytes = sizeof(Agent);
    const auto t0 = std::chrono::steady_clock::now();
    for (std::int64_t e = 0; e < episodes; ++e) {
      const auto r = mario::run_episode(*env, level, *agent);
      c.scores.push_back(r.score);
      c.wins.push_back(r.status == mario::Status::win ? 1.0 : 0.0);
      c.ticks.push_back(r.ticks);
      ++done;
    }
    c.seconds = seconds_since(t0);
    return c;
  }
};

/// `chat-bench learn --domain mario` for the runner: trial t draws from Pcg32(seed, agent stream + t).
struct MarioLearn {
  struct Options {
    std::int64_t episodes, trials, block, threads, table_log2;
    std::uint64_t seed;
    double alpha, epsilon, gamma;
    mario::TieBreak ties;
    bool json;
    std::string level_text;
    std::shared_ptr<const mario::Level> level;
  };
  using Trial = LearnCurve;
  static const char* help() {
    return
        "usage: chat-bench learn --domain mario [--method no-prior] [--episodes N=3000] [--trials K=5] [--seed S=1]\n"
        "         [--block B=1000] [--level-seed L=0] [--difficulty D=0] [--table-log2 8|10|12|14|16|18=16]\n"
        "         [--alpha A=0.003125] [--epsilon E=0.1] [--gamma G=0.9] [--ties random|lowest=random]\n"
        "         [--threads T=2] [--json]\n"
        "Q-learning on the 27-feature state hashed into 2^table-log2 entries per action, one fixed level.\n";
  }
  static Options parse(const Args& args) {
    Options o;
    (void)args.choice("method", "no-prior", {"no-prior"});
    o.episodes = args.integer("episodes", 3000, 1, 10000000);
    o.trials = args.integer("trials", 5, 1, 10000);
    o.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, INT64_MAX));
    o.block = args.integer("block", 1000, 1, 10000000);
    const auto level_seed = static_cast<std::uint64_t>(args.integer("level-seed", 0, 0, INT64_MAX));
    const auto difficulty = static_cast<std::int32_t>(args.integer("difficulty", 0, 0, 30));
    o.table_log2 = args.integer("table-log2", 16, 8, 18);
    o.alpha = args.real("alpha", 1.0 / 320.0, 0.0, 1.0);
    o.epsilon = args.real("epsilon", 0.1, 0.0, 1.0);
    o.gamma = args.real("gamma", 0.9, 0.0, 1.0);
    const std::string ties = args.choice("ties", "random", {"random", "lowest"});
    o.threads = args.integer("threads", 2, 1, 256);
    o.json = args.flag("json");
    args.reject_unused();
    if (o.table_log2 % 2 != 0)
      throw UsageError("--table-log2 must be 8, 10, 12, 14, 16 or 18, got " + std::to_string(o.table_log2));
    o.ties = ties == "random" ? mario::TieBreak::random : mario::TieBreak::lowest;
    auto level = std::make_shared<mario::Level>();
    mario::generate_level(*level, {level_seed, difficulty, mario::MAX_LENGTH_TILES, true});
    o.level = level;
    o.level_text = o.json ? "\"level_seed\": " + std::to_string(level_seed) + ", \"difficulty\": " +
                                std::to_string(difficulty)
                          : "level seed " + std::to_string(level_seed) + ", difficulty " + std::to_string(difficulty);
    return o;
  }
  static std::int64_t jobs(const Options& o) { return o.trials; }
  static std::int64_t threads(const Options& o) { return o.threads; }
  static std::string progress_label(const Options&) { return "mario learn episodes"; }
  static std::size_t units(const Options& o) { return static_cast<std::size_t>(o.trials * o.episodes); }
  template <std::size_t Memory>
  static Trial trial_with(const Options& o, std::int64_t t, runner::Counter& done) {
    return LearnRun<Memory>::trial(*o.level, o.episodes, o.seed, t, o.alpha, o.epsilon, o.gamma, o.ties, done);
  }
  static Trial run_trial(const Options& o, std::int64_t t, runner::Counter& done) {
    switch (o.table_log2) {
      case 8: return trial_with<std::size_t{1} << 8>(o, t, done);
      case 10: return trial_with<std::size_t{1} << 10>(o, t, done);
      case 12: return trial_with<std::size_t{1} << 12>(o, t, done);
      case 14: return trial_with<std::size_t{1} << 14>(o, t, done);
      case 16: return trial_with<std::size_t{1} << 16>(o, t, done);
      default: return trial_with<std::size_t{1} << 18>(o, t, done);
    }
  }
  /// The table's entries per action and the agent's RAM (mario::RAM_BYTES) at --table-log2.
  static std::pair<std::size_t, std::size_t> table_size(const Options& o) {
    switch (o.table_log2) {
      case 8: return {std::size_t{1} << 8, mario::RAM_BYTES<Q16_16, std::size_t{1} << 8>};
      case 10: return {std::size_t{1} << 10, mario::RAM_BYTES<Q16_16, std::size_t{1} << 10>};
      case 12: return {std::size_t{1} << 12, mario::RAM_BYTES<Q16_16, std::size_t{1} << 12>};
      case 14: return {std::size_t{1} << 14, mario::RAM_BYTES<Q16_16, std::size_t{1} << 14>};
      case 16: return {std::size_t{1} << 16, mario::RAM_BYTES<Q16_16, std::size_t{1} << 16>};
      default: return {std::size_t{1} << 18, mario::RAM_BYTES<Q16_16, std::size_t{1} << 18>};
    }
  }

  static int report(const Options& o, const std::vector<Trial>& curves, double) {
    const auto [entries, ram_bytes] = table_size(o);
    const std::int64_t episodes = o.episodes, trials = o.trials, block = o.block;
    const std::uint64_t seed = o.seed;
    const double alpha = o.alpha, epsilon = o.epsilon, gamma = o.gamma;
    const mario::TieBreak ties = o.ties;
    std::vector<std::vector<double>> score_blocks, win_blocks;
    double ticks = 0, secs = 0;
    for (const auto& c : curves) {
      score_blocks.push_back(runner::block_means(c.scores, block));
      win_blocks.push_back(runner::block_means(c.wins, block));
      for (double x : c.ticks) ticks += x;
      secs += c.seconds;
    }
    const std::size_t nb = score_blocks.empty() ? 0 : score_blocks[0].size();
    std::vector<double> mean_blocks(nb, 0.0), mean_wins(nb, 0.0);
    for (std::size_t b = 0; b < nb; ++b) {
      for (std::size_t t = 0; t < score_blocks.size(); ++t) {
        mean_blocks[b] += score_blocks[t][b] / static_cast<double>(score_blocks.size());
        mean_wins[b] += win_blocks[t][b] / static_cast<double>(win_blocks.size());
      }
    }
    std::vector<double> last;
    for (const auto& s : score_blocks) last.push_back(s.empty() ? 0.0 : s.back());
    const Summary ls = summarize(last);
    const double rate = secs > 0 ? ticks / secs : 0.0;
    if (o.json) {
      std::printf("{\"domain\": \"mario\", \"method\": \"no-prior\", \"episodes\": %lld, \"trials\": %lld, \"seed\": %llu, "
                  "\"block\": %lld, %s, \"table_entries\": %zu, \"table_bytes\": %zu, \"agent_bytes\": %zu, \"alpha\": %s, "
                  "\"epsilon\": %s, \"gamma\": %s, \"ties\": \"%s\",\n",
                  static_cast<long long>(episodes), static_cast<long long>(trials), static_cast<unsigned long long>(seed),
                  static_cast<long long>(block), o.level_text.c_str(), entries, ram_bytes, curves[0].agent_bytes,
                  json_number(alpha).c_str(), json_number(epsilon).c_str(), json_number(gamma).c_str(),
                  ties == mario::TieBreak::random ? "random" : "lowest");
      std::printf(" \"mean_score_last_block\": %s, \"std_score_last_block\": %s, \"block_mean_score\": %s, "
                  "\"block_win_rate\": %s, \"ticks_per_s_per_trial\": %s,\n \"curves\": [",
                  json_number(ls.mean).c_str(), json_number(ls.std).c_str(), json_array(mean_blocks).c_str(),
                  json_array(mean_wins).c_str(), json_number(rate).c_str());
      for (std::size_t t = 0; t < score_blocks.size(); ++t)
        std::printf("%s%s", t ? ", " : "", json_array(score_blocks[t]).c_str());
      std::printf("]}\n");
      return 0;
    }
    std::printf("Mario, no-prior Q-learning (alpha %.4g, epsilon %.3g, gamma %.3g, %zu-entry table = %zu KiB), %s\n"
                "mean score per block of %lld episodes over %lld trials\n\n| episodes | mean score | win rate |\n|---|---|---|\n",
                alpha, epsilon, gamma, entries, ram_bytes / 1024, o.level_text.c_str(),
                static_cast<long long>(block), static_cast<long long>(trials));
    for (std::size_t b = 0; b < nb; ++b)
      std::printf("| %lld-%lld | %.1f | %.3f |\n", static_cast<long long>(b) * block + 1,
                  std::min<long long>((static_cast<long long>(b) + 1) * block, episodes), mean_blocks[b], mean_wins[b]);
    std::printf("\nlast block: mean %.1f (std over trials %.1f); %.0f ticks/s per trial (engine + features + learner)\n",
                ls.mean, ls.std, rate);
    return 0;
  }
};

/// `chat-bench eval --domain mario`: a policy's episodes; episode e plays level seed L if given, else S + e.
struct MarioEval {
  struct Options {
    std::string policy;
    std::int64_t episodes;
    std::uint64_t seed;
    std::int32_t difficulty;
    std::int64_t train_episodes;
    bool fixed_level;
    std::uint64_t level_seed;
    bool speed, json;
  };
  struct Result {
    std::vector<double> scores, dist, ticks, fitness;
    double wins = 0, total_ticks = 0, busy = 0, engine_rate = 0;
  };
  static const char* help() {
    return
        "usage: chat-bench eval --domain mario --policy noop|random|forward-jumper|forward-jumper-run|player|\n"
        "         learned-policy [--train-episodes 2000]\n"
        "         [--episodes N=50] [--seed S=0] [--difficulty D=0] [--level-seed L] [--engine-speed] [--json]\n"
        "Episode e plays level seed L if given, else S + e. The policy's RNG is Pcg32(S, agent stream).\n"
        "--engine-speed also times the engine alone (no features, no policy) over the same levels.\n";
  }
  static Options parse(const Args& args) {
    Options o;
    o.policy = args.choice("policy", "random",
                           {"noop", "random", "forward-jumper", "forward-jumper-run", "player", "learned-policy"});
    o.episodes = args.integer("episodes", 50, 1, 10000000);
    o.seed = static_cast<std::uint64_t>(args.integer("seed", 0, 0, INT64_MAX));
    o.difficulty = static_cast<std::int32_t>(args.integer("difficulty", 0, 0, 30));
    o.train_episodes = args.integer("train-episodes", 2000, 0, 100000000);
    o.fixed_level = args.has("level-seed");
    o.level_seed = static_cast<std::uint64_t>(args.integer("level-seed", 0, 0, INT64_MAX));
    o.speed = args.flag("engine-speed");
    o.json = args.flag("json");
    args.reject_unused();
    return o;
  }
  static Result run(const Options& o) {
    const auto& [policy, episodes, seed, difficulty, train_episodes, fixed_level, level_seed, speed, json] = o;
    auto level = std::make_unique<mario::Level>();
    auto env = std::make_unique<mario::Env<mario::Px>>();
    Pcg32 rng(seed, AGENT_STREAM);
    mario::ScriptedPlayer player(seed);  // the paper's human demonstrator, scripted (demonstrators.hpp)
    // chat-train record's learned demonstrator: --train-episodes of Q-learning on the first level, then greedy.
    using Learned = mario::Agent<Q16_16, std::size_t{1} << 16>;
    Pcg32 train_rng(seed ^ 0x747261696e696e67ULL, AGENT_STREAM);
    auto learned = policy == "learned-policy" ? std::make_unique<Learned>(mario::default_params<Q16_16>(),
                                                                          mario::default_selector<Q16_16>(), train_rng)
                                              : nullptr;
    if (learned) {
      mario::generate_level(*level, {fixed_level ? level_seed : seed, difficulty, mario::MAX_LENGTH_TILES, true});
      Progress tp("mario eval: training learned-policy episodes", static_cast<std::size_t>(train_episodes));
      for (std::int64_t e = 0; e < train_episodes; ++e) {
        mario::run_episode(*env, *level, *learned);
        tp.tick(static_cast<std::size_t>(e + 1));
      }
    }
    Result res;
    auto& [scores, dist, ticks, fitness, wins, total_ticks, busy, engine_rate] = res;
    Progress progress("mario eval episodes", static_cast<std::size_t>(episodes));
    for (std::int64_t e = 0; e < episodes; ++e) {
      const std::uint64_t ls = fixed_level ? level_seed : seed + static_cast<std::uint64_t>(e);
      if (e == 0 || !fixed_level) mario::generate_level(*level, {ls, difficulty, mario::MAX_LENGTH_TILES, true});
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = policy == "player"  ? mario::run_scripted_episode(*env, *level, player)
                     : learned != nullptr ? mario::run_greedy_episode(*env, *level, *learned)
                                          : mario::run_policy_episode(*env, *level, parse_policy(policy), rng);
      busy += seconds_since(t0);
      scores.push_back(r.score);
      dist.push_back(r.distance_px);
      ticks.push_back(r.ticks);
      fitness.push_back(r.fitness);
      wins += r.status == mario::Status::win ? 1 : 0;
      total_ticks += r.ticks;
      progress.tick(static_cast<std::size_t>(e + 1));
    }
    engine_rate = speed ? engine_speed(episodes, fixed_level ? level_seed : seed, difficulty) : 0.0;
    return res;
  }
  static int report(const Options& o, const Result& res, double) {
    const auto& [policy, episodes, seed, difficulty, train_episodes, fixed_level, level_seed, speed, json] = o;
    const auto& [scores, dist, ticks, fitness, wins, total_ticks, busy, engine_rate] = res;
    const Summary s = summarize(scores), d = summarize(dist), t = summarize(ticks), f = summarize(fitness);
    const double win_rate = wins / static_cast<double>(episodes);
    const double rate = busy > 0 ? total_ticks / busy : 0.0;
    if (json) {
      std::printf("{\"domain\": \"mario\", \"policy\": \"%s\", \"episodes\": %lld, \"seed\": %llu, \"difficulty\": %d, "
                  "\"level_seed\": %s, \"mean_score\": %s, \"std_score\": %s, \"win_rate\": %s, \"mean_distance_px\": %s, "
                  "\"mean_ticks\": %s, \"mean_fitness\": %s, \"ticks_per_s\": %s, \"engine_ticks_per_s\": %s}\n",
                  policy.c_str(), static_cast<long long>(episodes), static_cast<unsigned long long>(seed), difficulty,
                  fixed_level ? std::to_string(level_seed).c_str() : "null", json_number(s.mean).c_str(),
                  json_number(s.std).c_str(), json_number(win_rate).c_str(), json_number(d.mean).c_str(),
                  json_number(t.mean).c_str(), json_number(f.mean).c_str(), json_number(rate).c_str(),
                  speed ? json_number(engine_rate).c_str() : "null");
      return 0;
    }
    std::printf("Mario, policy %s, difficulty %d, %lld episodes (%s)\n", policy.c_str(), difficulty,
                static_cast<long long>(episodes), fixed_level ? "fixed level" : "level seed = seed + episode");
    std::printf("score %.1f +- %.1f (std), win rate %.3f, distance %.0f px, ticks %.0f, weighted fitness %.0f\n", s.mean,
                s.std, win_rate, d.mean, t.mean, f.mean);
    std::printf("%.0f ticks/s (engine + features + policy)", rate);
    if (speed) std::printf(", %.0f ticks/s engine alone", engine_rate);
    std::printf("\n");
    return 0;
  }
};

}  // namespace

int mario_eval(const Args& args) { return runner::eval<MarioEval>(args); }

int mario_learn(const Args& args) { return runner::learn<MarioLearn>(args); }

}  // namespace chatrl::bench
