// SPDX-License-Identifier: MIT
// Tests for bench/json.hpp and bench/merge.hpp, the reader and number format behind `chat-bench merge`:
// values written with exact_number read back bit for bit, null reads as NaN, malformed text is refused with
// the file, line and column. The end-to-end check (slices merged == unsliced run) is the bench:merge ctest.
#include "json.hpp"
#include "merge.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using chatrl::bench::UsageError;
namespace json = chatrl::bench::json;

TEST_CASE("exact_number round-trips doubles through the JSON reader", "[bench][merge]") {
  const std::vector<double> v = {0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23, 0.0, -0.0, 123456789.123456789,
                                 std::numeric_limits<double>::min(), std::nan("")};
  const json::Value doc = json::parse("{\"a\": " + chatrl::bench::exact_array(v) + "}", "t.json");
  const json::Reader r(doc, "t.json");
  const std::vector<double> back = r.numbers(doc, "a");
  REQUIRE(back.size() == v.size());
  for (std::size_t i = 0; i + 1 < v.size(); ++i) CHECK(back[i] == v[i]);
  CHECK(std::isnan(back.back()));
}

TEST_CASE("the JSON reader keeps member order and nested values", "[bench][merge]") {
  const json::Value d = json::parse(" {\"z\": [1, {\"k\": \"v\\\"q\"}], \"a\": true, \"n\": null}\n", "t.json");
  REQUIRE(d.members.size() == 3);
  CHECK(d.members[0].first == "z");
  CHECK(d.members[1].first == "a");
  CHECK(d.find("a")->b);
  CHECK(d.find("n")->is(json::Value::Kind::null));
  CHECK(d.find("z")->items[1].find("k")->str == "v\"q");
  CHECK(json::dump(d) == "{\"z\":[1,{\"k\":\"v\"q\"}],\"a\":true,\"n\":null}");
}

TEST_CASE("malformed JSON is refused with file, line and column", "[bench][merge]") {
  const std::vector<std::string> bad = {"",        "{",          "{\"a\": }", "[1, 2",       "{\"a\": 1} x",
                                        "{\"a\" 1}", "[01]",     "[1.]",      "[\"\\u0041\"]", "{\"a\": 1, \"a\": 2}",
                                        "[nul]",   "[1e999]"};
  for (const auto& text : bad) {
    INFO(text);
    try {
      (void)json::parse(text, "slice.json");
      FAIL("accepted malformed JSON");
    } catch (const UsageError& e) {
      CHECK(std::string(e.what()).rfind("slice.json:", 0) == 0);
    }
  }
  std::string deep(100, '[');
  CHECK_THROWS_AS(json::parse(deep, "deep.json"), UsageError);
}

TEST_CASE("the typed reader names the file and the member", "[bench][merge]") {
  const json::Value d = json::parse("{\"a\": \"x\", \"b\": [1, \"y\"]}", "f.json");
  const json::Reader r(d, "f.json");
  CHECK_THROWS_WITH(r.number(d, "a"), "f.json: error: member \"a\" is not a number");
  CHECK_THROWS_WITH(r.number(d, "c"), "f.json: error: missing member \"c\"");
  CHECK_THROWS_WITH(r.numbers(d, "b"), "f.json: error: member \"b\" holds a non-number");
}
