// SPDX-License-Identifier: MIT
// Golden tests of chat-train's demonstration readers and writers (issue #6, "Format"): CSV comments, CRLF,
// quoting, episode column, canonical output, exact double round trips, ARFF both ways.
#include <catch2/catch.hpp>

#include "tools/tools_test_util.hpp"

#include "chatrl/train/demo.hpp"

#include <cstdint>
#include <cstring>
#include <string>

using chat_train::Demo;
using tools_test::data;

TEST_CASE("csv: reads meta, episodes, comments, blanks and padded or quoted numbers", "[tools][csv]") {
  const Demo d = chat_train::read_csv(data("good/basic.csv"));
  CHECK(d.domain == "toy");
  CHECK(d.num_actions == 3);
  REQUIRE(d.num_features() == 2);
  CHECK(d.feature_names[0] == "x");
  CHECK(d.feature_names[1] == "y");
  REQUIRE(d.extra_meta.size() == 1);
  CHECK(d.extra_meta[0].first == "source");
  CHECK(d.extra_meta[0].second == "scripted");
  CHECK(d.has_episode);
  REQUIRE(d.rows() == 4);
  CHECK(d.at(0, 0) == 0.5);
  CHECK(d.at(0, 1) == -1.25);
  CHECK(d.at(1, 0) == 1e-3);
  CHECK(d.at(2, 0) == 3.5);
  CHECK(d.at(3, 0) == 4);
  CHECK(std::signbit(d.at(3, 1)));  // "-0" stays negative zero
  CHECK(d.action == std::vector<int>{0, 1, 2, 0});
  CHECK(d.episode == std::vector<long long>{0, 0, 1, 1});
  CHECK(d.line == std::vector<std::size_t>{4, 7, 8, 9});  // comments and blank lines keep their line numbers
}

TEST_CASE("csv: CRLF line ends read like LF", "[tools][csv]") {
  const Demo d = chat_train::read_csv(data("good/crlf.csv"));
  REQUIRE(d.rows() == 2);
  CHECK(d.feature_names == std::vector<std::string>{"x", "y"});
  CHECK(d.at(1, 0) == -3);
  CHECK(d.action == std::vector<int>{0, 1});
}

TEST_CASE("csv: quoted names keep commas, doubled quotes and inner blanks, the writer re-quotes them", "[tools][csv]") {
  const Demo d = chat_train::read_csv(data("good/quoted.csv"));
  REQUIRE(d.num_features() == 3);
  CHECK(d.feature_names[0] == "dist, m");
  CHECK(d.feature_names[1] == "say \"hi\"");
  CHECK(d.feature_names[2] == " padded ");
  const std::string text = chat_train::to_csv(d);
  CHECK(text ==
        "# chatrl-demo v1 domain=toy features=3 actions=2\n"
        "\"dist, m\",\"say \"\"hi\"\"\",\" padded \",action\n"
        "1,2,3,1\n");
}

TEST_CASE("csv: canonical output is fixed (episode first, shortest round-trip numbers, LF)", "[tools][csv]") {
  const Demo d = chat_train::read_csv(data("good/basic.csv"));
  CHECK(chat_train::to_csv(d) ==
        "# chatrl-demo v1 domain=toy features=2 actions=3 source=scripted\n"
        "episode,x,y,action\n"
        "0,0.5,-1.25,0\n"
        "0,0.001,2,1\n"
        "1,3.5,7,2\n"
        "1,4,-0,0\n");
}

TEST_CASE("csv: write then read is the identity, bit for bit, on awkward doubles", "[tools][csv]") {
  tools_test::Scratch s("csv-roundtrip");
  Demo d;
  d.domain = "rt";
  d.num_actions = 2;
  d.feature_names = {"a", "b", "c"};
  const double values[] = {0.1, -2.5e-300, 1.7976931348623157e308, 4.9406564584124654e-324, 1.0 / 3.0,
                           -0.0, 123456789.123456789, 2.2250738585072014e-308, 65535.99998474121};
  std::uint64_t lcg = 12345;
  for (int r = 0; r < 200; ++r) {
    for (int j = 0; j < 3; ++j) {
      lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
      double v = values[(lcg >> 33) % 9];
      if (j == 2) {  // a random bit pattern that is a finite double
        std::uint64_t bits = lcg;
        std::memcpy(&v, &bits, sizeof v);
        if (!std::isfinite(v)) v = 1.5;
      }
      d.x.push_back(v);
    }
    d.action.push_back(r % 2);
    d.line.push_back(static_cast<std::size_t>(r + 3));
  }
  chat_train::write_csv(d, s.path("rt.csv"));
  const Demo back = chat_train::read_csv(s.path("rt.csv"));
  REQUIRE(back.rows() == d.rows());
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    CAPTURE(i, d.x[i]);
    std::uint64_t a = 0, b = 0;
    std::memcpy(&a, &d.x[i], 8);
    std::memcpy(&b, &back.x[i], 8);
    CHECK(a == b);
  }
  CHECK(back.action == d.action);
  CHECK(chat_train::to_csv(back) == chat_train::to_csv(d));
}

TEST_CASE("arff: Weka's iris reads with its labels, CSV -> ARFF -> CSV is the identity", "[tools][arff]") {
  tools_test::Scratch s("arff-roundtrip");
  const Demo iris = chat_train::read_arff(data("good/iris.arff"));
  CHECK(iris.domain == "iris");
  CHECK(iris.rows() == 150);
  CHECK(iris.num_features() == 4);
  CHECK(iris.num_actions == 3);
  CHECK(iris.action_names == std::vector<std::string>{"Iris-setosa", "Iris-versicolor", "Iris-virginica"});
  chat_train::write_csv(iris, s.path("iris.csv"));
  const Demo csv = chat_train::read_csv(s.path("iris.csv"));
  CHECK(csv.action_names == iris.action_names);  // kept in `# action i = label` comments
  chat_train::write_arff(csv, s.path("iris2.arff"));
  const Demo arff = chat_train::read_arff(s.path("iris2.arff"));
  chat_train::write_csv(arff, s.path("iris3.csv"));
  CHECK(tools_test::slurp(s.path("iris3.csv")) == tools_test::slurp(s.path("iris.csv")));
  CHECK(arff.x == iris.x);
  CHECK(arff.action == iris.action);

  const Demo basic = chat_train::read_csv(data("good/basic.csv"));
  const std::string a = chat_train::to_arff(basic);
  CHECK(a ==
        "% chatrl-demo v1 domain=toy features=2 actions=3 source=scripted\n"
        "@relation toy\n\n"
        "@attribute episode numeric\n"
        "@attribute x numeric\n"
        "@attribute y numeric\n"
        "@attribute action {0,1,2}\n\n"
        "@data\n"
        "0,0.5,-1.25,0\n"
        "0,0.001,2,1\n"
        "1,3.5,7,2\n"
        "1,4,-0,0\n");
  tools_test::spit(s.path("basic.arff"), a);
  const Demo back = chat_train::read_arff(s.path("basic.arff"));
  CHECK(chat_train::to_csv(back) == chat_train::to_csv(basic));
}

TEST_CASE("arff: quoted attribute names, case-insensitive keywords, comments", "[tools][arff]") {
  tools_test::Scratch s("arff-quoted");
  tools_test::spit(s.path("q.arff"),
                   "% a comment\n@RELATION 'my data'\n@Attribute 'dist m' REAL\n@attribute \"it's\" numeric\n"
                   "@attribute class {a,b}\n@DATA\n% rows\n1,2,b\n 3 , 4 , 'a'\n");
  const Demo d = chat_train::read_arff(s.path("q.arff"));
  CHECK(d.domain == "my_data");
  CHECK(d.feature_names == std::vector<std::string>{"dist m", "it's"});
  CHECK(d.action == std::vector<int>{1, 0});
  CHECK(d.at(1, 1) == 4);
  const Demo back = [&] {
    chat_train::write_arff(d, s.path("q2.arff"));
    return chat_train::read_arff(s.path("q2.arff"));
  }();
  CHECK(back.feature_names == d.feature_names);
  CHECK(back.action_names == d.action_names);
}
