// SPDX-License-Identifier: MIT
// Tests for bench/svg.hpp and bench/io.hpp: a plot holds its title, axes, legend and band and is
// deterministic; an atomic write replaces the file whole and a failed one leaves the old file untouched.
#include "io.hpp"
#include "svg.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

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
                    Catch::Contains("no/such/dir/x.json: error: cannot create no/such/dir/x.json.tmp: No such file"));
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
    CHECK_THROWS_WITH(out.add("no/such/dir/b.txt", "x"), Catch::Contains("no/such/dir/b.txt: error: cannot create"));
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
