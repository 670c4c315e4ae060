// SPDX-License-Identifier: MIT
// Tests for bench/runner.hpp: the parallel trial driver keeps job order whatever the threads finish first, counts
// every unit of progress, and rethrows a job's failure only after every other job has run; learn<L> and eval<E>
// parse before they run, and block_means keeps the short last block.
#include "runner.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace runner = chatrl::bench::runner;
using chatrl::bench::Args;

namespace {

/// A learn<L> domain whose trial t returns t squared, taking longer for small t (so threads finish out of order).
struct SquaresLearn {
  struct Options {
    std::int64_t trials, threads;
  };
  using Trial = std::int64_t;
  static inline std::vector<std::int64_t> reported;
  static inline int parsed = 0;
  static const char* help() { return "usage: squares\n"; }
  static Options parse(const Args& args) {
    ++parsed;
    Options o{args.integer("trials", 5, 1, 100), args.integer("threads", 2, 1, 8)};
    args.reject_unused();
    return o;
  }
  static std::int64_t jobs(const Options& o) { return o.trials; }
  static std::int64_t threads(const Options& o) { return o.threads; }
  static std::string progress_label(const Options&) { return "squares"; }
  static std::size_t units(const Options& o) { return static_cast<std::size_t>(o.trials * 3); }
  static Trial run_trial(const Options& o, std::int64_t t, runner::Counter& done) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5 * (o.trials - t)));
    done += 3;
    return t * t;
  }
  static int report(const Options&, const std::vector<Trial>& trials, double wall_s) {
    reported = trials;
    return wall_s >= 0 ? 0 : 1;
  }
};

int learn_words(std::vector<std::string> words) {
  return runner::run_words(runner::learn<SquaresLearn>, std::move(words));
}

}  // namespace

TEST_CASE("runner: run_trials returns results in job order and counts every unit", "[runner]") {
  runner::Counter units{0};
  const auto out = runner::run_trials<std::int64_t>(7, 3, "test", 70, [&](std::int64_t j, runner::Counter& done) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2 * (7 - j)));
    done += 10;
    units += 10;
    return 100 + j;
  });
  REQUIRE(out.size() == 7);
  for (std::int64_t j = 0; j < 7; ++j) CHECK(out[static_cast<std::size_t>(j)] == 100 + j);
  CHECK(units.load() == 70);
}

TEST_CASE("runner: a failing job is rethrown after every other job ran", "[runner]") {
  std::atomic<int> ran{0};
  auto failing = [&](std::int64_t j, runner::Counter&) -> int {
    ++ran;
    if (j == 1) throw std::runtime_error("job 1 failed");
    return static_cast<int>(j);
  };
  CHECK_THROWS_WITH(runner::run_trials<int>(6, 2, "test", 6, failing), "job 1 failed");
  CHECK(ran.load() == 6);
}

TEST_CASE("runner: learn<L> parses, runs every trial on its threads and reports them in order", "[runner]") {
  SquaresLearn::reported.clear();
  CHECK(learn_words({"chat-bench", "learn", "--trials", "6", "--threads", "3"}) == 0);
  CHECK(SquaresLearn::reported == std::vector<std::int64_t>{0, 1, 4, 9, 16, 25});
  // A bad argument stops at parse: nothing runs, nothing is reported.
  SquaresLearn::reported.clear();
  const int parsed = SquaresLearn::parsed;
  CHECK_THROWS_AS(learn_words({"chat-bench", "learn", "--trials", "0"}), chatrl::bench::UsageError);
  CHECK_THROWS_AS(learn_words({"chat-bench", "learn", "--bogus", "1"}), chatrl::bench::UsageError);
  CHECK(SquaresLearn::parsed == parsed + 2);
  CHECK(SquaresLearn::reported.empty());
}

TEST_CASE("runner: block_means averages each block and keeps a short last one", "[runner]") {
  CHECK(runner::block_means({1, 2, 3, 4, 5, 6, 7}, 3) == std::vector<double>{2, 5, 7});
  CHECK(runner::block_means({4, 8}, 5) == std::vector<double>{6});
  CHECK(runner::block_means({}, 5).empty());
}

TEST_CASE("runner: paper_outputs names the table, JSON, CSV and SVG of a run", "[runner]") {
  CHECK(runner::paper_outputs("out", "cartpole") ==
        std::vector<std::string>{"--json", "out/cartpole.json", "--csv", "out/cartpole.csv", "--svg",
                                 "out/cartpole.svg", "--md", "out/cartpole.md"});
}
