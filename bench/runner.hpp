// SPDX-License-Identifier: MIT
// runner.hpp: the one runner of chat-bench's commands (host only). Every domain's `experiment`, `merge`, `learn`,
// `eval` and `paper` go through the drivers below; a domain supplies what differs (its options, one job, its
// report) and the runner supplies the rest: arguments checked before any run (a bad one exits 2), jobs on
// --threads threads with progress on stderr, the first job's exception rethrown after every thread stopped,
// outputs written whole or not at all.
//
// experiment<D> and merge<D>: D gives
//   using Options, Job, Row;  static const char* help();  static std::string label();
//   static Options parse_options(const Args&);          static int load_inputs(Options&);  // 0 or an exit code
//   static auto context(const Options&);               // what every job reads (a level); a pointer-like value
//   static Job job(std::int64_t trial, const std::string& method);
//   static void run_job(const Options&, const Context&, Job&);
//   static Row row_of(const Options&, const Job&);     static std::size_t num_bins(const Options&);
//   static void read_row(const json::Reader&, const json::Value&, Row&);   // merge: the domain's raw columns
//   static MergeOutputs summarize(const Options&, const std::vector<Row>&, double wall_s);
//   episodic.hpp's Episodic<Task> is that struct for every domain whose training time is counted in episodes
//   (Mario, Cartpole, a user's own task): the Task gives its environment, agent, demonstrator and measure.
// learn<L>: L gives
//   using Options, Trial;  static const char* help();  static Options parse(const Args&);
//   static std::int64_t jobs(const Options&), threads(const Options&);   // one job per trial (and scalar)
//   static std::string progress_label(const Options&);  static std::size_t units(const Options&);  // progress total
//   static Trial run_trial(const Options&, std::int64_t job, Counter& done);  // adds its units to done as it goes
//   static int report(const Options&, std::vector<Trial>&, double wall_s);
// eval<E>: E gives using Options, Result; help(), parse(args), run(options) -> Result, report(options, result, wall_s).
// paper: each domain lists its runs (PaperRun: a command and its words); run_paper runs them in order.
#pragma once

#include "cli.hpp"
#include "experiment.hpp"
#include "io.hpp"
#include "merge.hpp"
#include "report.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace chatrl::bench::runner {

namespace ex = experiment;

/// The files asked for and any the caller's `more(files)` stages (a domain's own outputs), all of them published
/// or none (OutputFiles), then the tables on stdout: a failure prints no results and replaces no file.
template <class More>
void write_outputs(const MergeOutputs& paths, const MergeOutputs& out, More&& more) {
  OutputFiles files;
  if (!paths.md.empty()) files.add(paths.md, out.md);
  if (!paths.json.empty()) files.add(paths.json, out.json);
  if (!paths.csv.empty()) files.add(paths.csv, out.csv);
  if (!paths.svg.empty()) files.add(paths.svg, out.svg);
  more(files);
  files.commit();
  std::fputs(out.md.c_str(), stdout);
}
inline void write_outputs(const MergeOutputs& paths, const MergeOutputs& out) {
  write_outputs(paths, out, [](OutputFiles&) {});
}

/// Whether D stages outputs of its own from the finished jobs (`static void stage_outputs(const Options&, const
/// std::vector<Job>&, OutputFiles&)`), published with the run's tables or not at all.
template <class D, class = void>
struct has_stage_outputs : std::false_type {};
template <class D>
struct has_stage_outputs<D, std::void_t<decltype(D::stage_outputs(std::declval<const typename D::Options&>(),
                                                                  std::declval<const std::vector<typename D::Job>&>(),
                                                                  std::declval<OutputFiles&>()))>> : std::true_type {};

/// `chat-bench experiment --domain D`.
template <class D>
int experiment(const Args& args) {
  if (args.flag("help")) {
    std::fputs(D::help(), stdout);
    return 0;
  }
  typename D::Options o = D::parse_options(args);
  if (const int rc = D::load_inputs(o); rc != 0) return rc;
  const auto ctx = D::context(o);
  std::vector<typename D::Job> jobs;
  for (std::int64_t t = o.range.first; t < o.range.second; ++t)
    for (const auto& m : o.methods) jobs.push_back(D::job(t, m));
  const auto t0 = std::chrono::steady_clock::now();
  ex::run_parallel(jobs, o.threads, D::label(), [&](typename D::Job& j) { D::run_job(o, ctx, j); });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<typename D::Row> rows;
  for (const auto& j : jobs) rows.push_back(D::row_of(o, j));
  write_outputs({o.json_path, o.csv_path, o.svg_path, o.md_path}, D::summarize(o, rows, wall), [&](OutputFiles& f) {
    if constexpr (has_stage_outputs<D>::value) D::stage_outputs(o, jobs, f);  // a domain's own (Keepaway: --ask-log)
  });
  return 0;
}

/// `chat-bench merge` of D's experiment slices.
template <class D>
int merge(const std::vector<MergeSlice>& slices, const MergeOutputs& paths) {
  const auto o = merged_options<typename D::Options>(slices, D::parse_options);
  double wall = 0;
  const auto rows = merged_rows<typename D::Row>(slices, o, D::num_bins(o), D::read_row, wall);
  write_outputs(paths, D::summarize(o, rows, wall));
  return 0;
}

using Counter = std::atomic<std::int64_t>;

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// fn(job, done) for job in [0, jobs) on `threads` threads, results in job order. Each job adds its progress
/// units (episodes, simulated cycles) to `done`; the calling thread shows them against `units` every 100 ms.
/// The first exception a job throws is rethrown after every thread stopped.
template <class Trial, class Fn>
std::vector<Trial> run_trials(std::int64_t jobs, std::int64_t threads, const std::string& label, std::size_t units,
                              Fn fn) {
  std::vector<Trial> out(static_cast<std::size_t>(jobs));
  Counter next{0}, done{0}, finished{0};
  std::mutex mu;
  std::exception_ptr failure;
  auto worker = [&] {
    for (std::int64_t j = next++; j < jobs; j = next++) {
      try {
        out[static_cast<std::size_t>(j)] = fn(j, done);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
      }
      ++finished;
    }
  };
  std::vector<std::thread> pool;
  const std::int64_t n = threads < jobs ? threads : jobs;
  for (std::int64_t i = 0; i < n; ++i) pool.emplace_back(worker);
  Progress progress(label, units);
  while (finished.load() < jobs) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    progress.tick(static_cast<std::size_t>(done.load()));
  }
  for (auto& th : pool) th.join();
  progress.tick(units);
  if (failure) std::rethrow_exception(failure);
  return out;
}

/// `chat-bench learn --domain D`.
template <class L>
int learn(const Args& args) {
  if (args.flag("help")) {
    std::fputs(L::help(), stdout);
    return 0;
  }
  const typename L::Options o = L::parse(args);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<typename L::Trial> trials =
      run_trials<typename L::Trial>(L::jobs(o), L::threads(o), L::progress_label(o), L::units(o),
                                    [&](std::int64_t job, Counter& done) { return L::run_trial(o, job, done); });
  return L::report(o, trials, seconds_since(t0));
}

/// `chat-bench eval --domain D`.
template <class E>
int eval(const Args& args) {
  if (args.flag("help")) {
    std::fputs(E::help(), stdout);
    return 0;
  }
  const typename E::Options o = E::parse(args);
  const auto t0 = std::chrono::steady_clock::now();
  const typename E::Result r = E::run(o);
  return E::report(o, r, seconds_since(t0));
}

/// Mean of each block of `block` consecutive values (the last block may be shorter).
inline std::vector<double> block_means(const std::vector<double>& v, std::int64_t block) {
  std::vector<double> out;
  const auto b = static_cast<std::size_t>(block);
  for (std::size_t first = 0; first < v.size(); first += b) {
    const std::size_t last = std::min(v.size(), first + b);
    double sum = 0;
    for (std::size_t e = first; e < last; ++e) sum += v[e];
    out.push_back(sum / static_cast<double>(last - first));
  }
  return out;
}

/// Runs a chat-bench command on a command line of its own (words[0] = "chat-bench", words[1] = the verb).
inline int run_words(int (*fn)(const Args&), std::vector<std::string> words) {
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  const Args inner(static_cast<int>(argv.size()), argv.data(), 2, {"help"});
  return fn(inner);
}

/// What `chat-bench paper` asks of every domain: the full run (10 trials) or --quick (2 trials, short runs).
struct PaperScale {
  bool quick = false;
  std::string threads = "2";
  std::string trials() const { return quick ? "2" : "10"; }
};

/// One run of `chat-bench paper`: `command` on `words` (which name OUT/<file>.md, .json, .csv and .svg).
struct PaperRun {
  std::string what, file;
  int (*command)(const Args&);
  std::vector<std::string> words;
};

/// The words that send a run's table, JSON, CSV and SVG to OUT/<file>.*.
inline std::vector<std::string> paper_outputs(const std::string& out, const std::string& file) {
  const std::string name = out + "/" + file;
  return {"--json", name + ".json", "--csv", name + ".csv", "--svg", name + ".svg", "--md", name + ".md"};
}

/// Runs every domain's paper runs in order; the first that fails stops the rest with its exit code.
inline int run_paper(const std::vector<PaperRun>& runs, const std::string& out) {
  // Every run's outputs checked before the first run: a bad one found at the last would leave the others written.
  for (const PaperRun& r : runs)
    for (std::size_t i = 0; i + 1 < r.words.size(); ++i) {
      const std::string& w = r.words[i];
      if (w != "--json" && w != "--csv" && w != "--svg" && w != "--md") continue;
      const std::string why = chatrl::host_io::output_path_problem(r.words[i + 1]);
      if (!why.empty()) throw UsageError(r.words[i + 1] + ": error: " + why);
    }
  for (const PaperRun& r : runs) {
    std::fprintf(stderr, "paper: %s -> %s/%s.md\n", r.what.c_str(), out.c_str(), r.file.c_str());
    if (const int rc = run_words(r.command, r.words); rc != 0) return rc;
  }
  std::fprintf(stderr, "paper: done; tables in %s/*.md\n", out.c_str());
  return 0;
}

}  // namespace chatrl::bench::runner
