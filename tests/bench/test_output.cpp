// SPDX-License-Identifier: MIT
// Tests for bench/svg.hpp and bench/io.hpp: a plot holds its title, axes, legend and band and is
// deterministic; an atomic write replaces the file whole and a failed one leaves the old file untouched.
#include "cli.hpp"
#include "io.hpp"
#include "svg.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace {
std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("svg: a learning-curve plot has title, axis labels, legend entries and a band", "[svg]") {
  chatrl::bench::Plot p{"Keepaway <3v2>", "training time (hours)", "episode duration (s)", {}};
  p.series.push_back({"no-prior", {0, 1, 2}, {5, 6, 7}, {4, 5, 6}, {6, 7, 8}});
  p.series.push_back({"GPHAT", {0, 1, 2}, {8, 9, 10}, {}, {}});
  const std::string svg = chatrl::bench::render_svg(p);
  CHECK(svg.rfind("<svg", 0) == 0);
  CHECK(svg.find("Keepaway &lt;3v2&gt;") != std::string::npos);
  CHECK(svg.find("training time (hours)") != std::string::npos);
  CHECK(svg.find("episode duration (s)") != std::string::npos);
  CHECK(svg.find(">no-prior</text>") != std::string::npos);
  CHECK(svg.find(">GPHAT</text>") != std::string::npos);
  CHECK(svg.find("<polygon") != std::string::npos);  // one band, for the series that has one
  CHECK(svg.find("<polygon", svg.find("<polygon") + 1) == std::string::npos);
  CHECK(svg == chatrl::bench::render_svg(p));
}

TEST_CASE("io: atomic writes replace whole files and never clobber on failure", "[io]") {
  const std::string path = "chatrl_io_test.txt";
  chatrl::bench::write_file_atomic(path, "old\n");
  chatrl::bench::write_file_atomic(path, "new\n");
  CHECK(slurp(path) == "new\n");
  CHECK_THROWS_WITH(chatrl::bench::write_file_atomic("no/such/dir/x.json", "x"),
                    Catch::Contains("no/such/dir/x.json: error: no such directory: no/such/dir"));
  std::remove(path.c_str());
}

TEST_CASE("io: OutputFiles publishes every file or none", "[io]") {
  const std::string a = "chatrl_outputs_a.txt", b = "chatrl_outputs_b.txt";
  chatrl::bench::write_file_atomic(a, "a old\n");
  chatrl::bench::write_file_atomic(b, "b old\n");
  {
    chatrl::bench::OutputFiles out;
    out.add(a, "a new\n");
    CHECK(slurp(a) == "a old\n");  // staged only: a.tmp holds the new content
    CHECK(slurp(a + ".tmp") == "a new\n");
    // The second output cannot be written: the first stays as it was, and its temporary file is gone.
    CHECK_THROWS_WITH(out.add("no/such/dir/b.txt", "x"),
                      Catch::Contains("no/such/dir/b.txt: error: no such directory"));
    CHECK(slurp(a) == "a old\n");
    CHECK(!std::ifstream(a + ".tmp").good());
  }
  {
    chatrl::bench::OutputFiles out;  // dropped uncommitted (an exception on the way): nothing changes
    out.add(a, "a newer\n");
  }
  CHECK(slurp(a) == "a old\n");
  CHECK(!std::ifstream(a + ".tmp").good());
  chatrl::bench::OutputFiles out;
  out.add(a, "a new\n");
  out.add(b, "b new\n");
  out.commit();
  CHECK(slurp(a) == "a new\n");
  CHECK(slurp(b) == "b new\n");
  CHECK(!std::ifstream(a + ".tmp").good());
  CHECK(!std::ifstream(b + ".tmp").good());
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST_CASE("io: output_path_problem refuses what no write could take, before any work", "[io]") {
  namespace fs = std::filesystem;
  using chatrl::host_io::output_path_problem;
  fs::remove_all("chatrl_paths");
  fs::create_directories("chatrl_paths/dir");
  chatrl::bench::write_file_atomic("chatrl_paths/file", "x\n");
  CHECK(output_path_problem("") == "an empty output path");
  CHECK(output_path_problem("chatrl_paths/dir") == "is a directory, not a file");
  CHECK(output_path_problem("chatrl_paths/none/x.json") == "no such directory: chatrl_paths/none");
  CHECK(output_path_problem("chatrl_paths/file/x.json") == "not a directory: chatrl_paths/file");
  CHECK(output_path_problem("chatrl_paths/dir/x.json").empty());
  CHECK(output_path_problem("chatrl_paths/file").empty());  // an existing file is replaced, atomically
  CHECK(output_path_problem("x.json").empty());             // the current directory
  CHECK(output_path_problem("/dev/null") == "not a regular file (a device, FIFO or socket)");
  fs::create_directory("chatrl_paths/dir/y.json.tmp");
  CHECK(output_path_problem("chatrl_paths/dir/y.json") == "chatrl_paths/dir/y.json.tmp is a directory, in the way");
  CHECK(output_path_problem("chatrl_paths/file/../x.json") ==
        "cannot reach chatrl_paths/file/..: " + std::make_error_code(std::errc::not_a_directory).message());
  CHECK(chatrl::host_io::same_output("chatrl_paths/dir/x.json", "chatrl_paths/./dir/../dir/x.json"));
  CHECK(chatrl::host_io::same_output("chatrl_paths/file", fs::absolute("chatrl_paths/file").string()));
  CHECK_FALSE(chatrl::host_io::same_output("chatrl_paths/dir/x.json", "chatrl_paths/dir/y.json"));
  // rename(2) replaces a symlink, not its target: a link and its target are two outputs.
  fs::create_symlink("file", "chatrl_paths/link");
  CHECK_FALSE(chatrl::host_io::same_output("chatrl_paths/link", "chatrl_paths/file"));
  CHECK(chatrl::host_io::outputs_collide("chatrl_paths/out", "chatrl_paths/out.tmp"));  // x and x.tmp
  CHECK(chatrl::host_io::outputs_collide("./chatrl_paths/out.tmp", "chatrl_paths/out"));
  CHECK_FALSE(chatrl::host_io::outputs_collide("chatrl_paths/out", "chatrl_paths/out.csv"));
  fs::remove_all("chatrl_paths");
}

TEST_CASE("io: OutputFiles publishes none when a path became a directory or is named twice", "[io]") {
  namespace fs = std::filesystem;
  const std::string a = "chatrl_pub_a.txt", b = "chatrl_pub_b.txt";
  chatrl::bench::write_file_atomic(a, "a old\n");
  {
    // b turns into a directory after it was staged (the run's end): a is not replaced, no PATH.tmp is left.
    chatrl::bench::OutputFiles out;
    out.add(a, "a new\n");
    out.add(b, "b new\n");
    fs::create_directory(b);
    CHECK_THROWS_WITH(out.commit(), "chatrl_pub_b.txt: error: is a directory, not a file");
    CHECK(slurp(a) == "a old\n");
    CHECK_FALSE(fs::exists(a + ".tmp"));
    CHECK_FALSE(fs::exists(b + ".tmp"));
    fs::remove(b);
  }
  {
    // The same file twice (both staged to one PATH.tmp): refused whole, a keeps its content.
    chatrl::bench::OutputFiles out;
    out.add(a, "a new\n");
    out.add("./" + a, "a other\n");
    CHECK_THROWS_WITH(out.commit(), "./chatrl_pub_a.txt: error: named twice as an output (or as one's PATH.tmp)");
    CHECK(slurp(a) == "a old\n");
    CHECK_FALSE(fs::exists(a + ".tmp"));
  }
  fs::remove(a);
}

TEST_CASE("cli: Args::output checks an output path when it is read, before the command runs", "[io][cli]") {
  namespace fs = std::filesystem;
  fs::remove_all("chatrl_args");
  fs::create_directories("chatrl_args/dir");
  const auto args = [](std::vector<std::string> words) {
    static std::vector<std::string> keep;
    keep = std::move(words);
    static std::vector<char*> argv;
    argv.clear();
    for (auto& w : keep) argv.push_back(w.data());
    return chatrl::bench::Args(static_cast<int>(argv.size()), argv.data(), 0, {});
  };
  {
    const auto a = args({"--json", "chatrl_args/dir/r.json", "--csv", "chatrl_args/dir/r.csv"});
    CHECK(a.output("json") == "chatrl_args/dir/r.json");
    CHECK(a.output("csv") == "chatrl_args/dir/r.csv");
    CHECK(a.output("svg").empty());  // absent
  }
  CHECK_THROWS_WITH(args({"--json", "chatrl_args/dir"}).output("json"),
                    "chatrl_args/dir: error: is a directory, not a file (--json)");
  CHECK_THROWS_WITH(args({"--svg", "chatrl_args/none/p.svg"}).output("svg"),
                    "chatrl_args/none/p.svg: error: no such directory: chatrl_args/none (--svg)");
  {
    const auto a = args({"--json", "chatrl_args/dir/r.json", "--ask-log", "chatrl_args/dir/../dir/r.json"});
    CHECK(a.output("json") == "chatrl_args/dir/r.json");
    CHECK_THROWS_WITH(a.output("ask-log"), "chatrl_args/dir/../dir/r.json: error: named by both --json and --ask-log");
  }
  {
    const auto a = args({"--svg", "chatrl_args/dir/out", "--csv", "chatrl_args/dir/out.tmp"});
    CHECK(a.output("svg") == "chatrl_args/dir/out");
    CHECK_THROWS_WITH(a.output("csv"),
                      "chatrl_args/dir/out.tmp: error: named by both --svg and --csv (one is the other's .tmp)");
  }
  CHECK_THROWS_WITH(args({"--json", ""}), "option --json needs a value, got ''");
  CHECK_THROWS_WITH(args({"--n", " 1"}).integer("n", 0, 0, 9), "--n expects an integer, got ' 1'");
  CHECK_THROWS_WITH(args({"--x", " 0.5"}).real("x", 0, 0, 1), "--x expects a finite number, got ' 0.5'");
  CHECK(args({"--n", "7"}).integer("n", 0, 0, 9) == 7);
  CHECK(fs::is_empty("chatrl_args/dir"));  // nothing was written by any check
  fs::remove_all("chatrl_args");
}
