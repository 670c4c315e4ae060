// SPDX-License-Identifier: MIT
// J48 against Weka 3.6 (issue #7): Stats.addErrs at known values, and whole trees: the fixture files under
// data/weka/ are Weka 3.6.14's own `J48 -t <file> -no-cv` output (Debian package weka 3.6.14-3); our port
// must print the same tree character for character. Then the flattened tree in core agrees with the
// trainer on every training row.
#include <catch2/catch.hpp>

#include "tools/tools_test_util.hpp"

#include "chat-train/report_cmd.hpp"
#include "chatrl/train/j48.hpp"
#include "chatrl/train/tree_fit.hpp"

#include <chatrl/confidence/tree.hpp>
#include <chatrl/ppr.hpp>

#include <string>
#include <type_traits>

using tools_test::data;

TEST_CASE("j48: addErrs matches Weka's Stats.addErrs at CF = 0.25", "[tools][j48]") {
  using chat_train::j48::add_errs;
  // Vectors from the research notes (chat-method.md section 3.1), computed with Weka's formula.
  CHECK(add_errs(6, 0, 0.25) == Approx(1.237797).margin(1e-6));
  CHECK(add_errs(2, 0, 0.25) == Approx(1.0).margin(1e-6));
  CHECK(add_errs(10, 1, 0.25) == Approx(1.412562).margin(1e-6));
  CHECK(add_errs(20, 4, 0.25) == Approx(1.873831).margin(1e-6));
  CHECK(add_errs(100, 10, 0.25) == Approx(2.749611).margin(1e-6));
  CHECK(add_errs(3, 0.5, 0.25) == Approx(1.077214).margin(1e-6));
  CHECK(add_errs(5, 4.6, 0.25) == Approx(0.4).margin(1e-12));  // e + 0.5 >= N: N - e
  CHECK(add_errs(5, 1, 0.6) == 0);                                // CF > 0.5 is ignored, as in Weka
}

TEST_CASE("j48: normal_inverse (AS 241) gives Weka's z for CF = 0.25", "[tools][j48]") {
  CHECK(chat_train::j48::normal_inverse(0.75) == Approx(0.6744897501960817).epsilon(1e-15));
  CHECK(chat_train::j48::normal_inverse(0.5) == 0);
  CHECK(chat_train::j48::normal_inverse(0.975) == Approx(1.959963984540054).epsilon(1e-14));
  CHECK(chat_train::j48::normal_inverse(1e-10) == Approx(-6.361340902404056).epsilon(1e-13));
}

TEST_CASE("j48: iris, glass and diabetes give Weka 3.6's pruned tree, character for character", "[tools][j48]") {
  const char* sets[] = {"iris", "glass", "diabetes"};
  for (const char* name : sets) {
    CAPTURE(name);
    const chat_train::Demo d = chat_train::read_arff(data(std::string("good/") + name + ".arff"));
    const chat_train::j48::J48 tree(chat_train::j48_data(d, -1), {});
    CHECK(tree.to_weka_string() == tools_test::slurp(data(std::string("weka/j48_") + name + ".txt")));
  }
}

TEST_CASE("j48: iris has Weka's shape and leaf confidences (48/1 -> 47/48)", "[tools][j48]") {
  const chat_train::Demo d = chat_train::read_arff(data("good/iris.arff"));
  const chat_train::j48::J48 tree(chat_train::j48_data(d, -1), {});
  CHECK(tree.num_leaves() == 5);
  CHECK(tree.num_nodes() == 9);
  CHECK(tree.depth() == 4);
  const double versicolor[] = {6.0, 2.9, 4.5, 1.5};  // petalwidth <= 1.7, petallength <= 4.9: (48.0/1.0)
  const auto p = tree.distribution(versicolor);
  CHECK(tree.classify(versicolor) == 1);
  CHECK(p[1] == Approx(47.0 / 48.0));
}

TEST_CASE("tree: the flattened tree in core answers like the trainer on every training row", "[tools][j48][tree]") {
  static_assert(std::is_same_v<chatrl::ModelConfidence, chatrl::Probability>, "models plug into PPR unconverted");
  for (const char* name : {"iris", "glass", "diabetes"}) {
    for (int ova : {-1, 0, 1}) {
      CAPTURE(name, ova);
      chat_train::FitData f = chat_train::prepare_fit_data(data(std::string("good/") + name + ".arff"));
      const auto jd = chat_train::j48_data(f.demo, ova);
      const chat_train::j48::J48 tree(jd, {});
      const auto flat = chat_train::flatten(tree, ova, f.demo);
      constexpr std::size_t CAP = 256;
      REQUIRE(flat.nodes.size() <= CAP);
      std::array<chatrl::confidence::TreeNode, CAP> nodes{};
      for (std::size_t i = 0; i < flat.nodes.size(); ++i) nodes[i] = flat.nodes[i];
      // Unused slots stay {0, 0, 0}: unreachable, and invalid on purpose only if reached.
      const std::size_t nf = f.demo.num_features();
      for (std::size_t r = 0; r < f.demo.rows(); ++r) {
        std::array<chatrl::Q16_16, 9> x{};
        for (std::size_t j = 0; j < nf; ++j) x[j] = chatrl::Q16_16::from_raw(f.raw[r * nf + j]);
        std::size_t i = 0;  // walk by hand over the padded array (shape differs per data set)
        while (nodes[i].feature != chatrl::confidence::TREE_LEAF)
          i = x[nodes[i].feature].raw() <= nodes[i].value ? i + 1 : nodes[i].next;
        const auto p = tree.distribution(f.demo.row(r));
        const std::size_t c = tree.classify(f.demo.row(r));
        if (ova < 0) {
          CHECK(nodes[i].next == c);
          CHECK(nodes[i].value == chat_train::confidence_raw(p[c]));
        } else {
          CHECK(nodes[i].next == ova);
          CHECK(nodes[i].value == chat_train::confidence_raw(p[1]));
        }
      }
    }
  }
}

TEST_CASE("tree: core Tree walk is bounded and total on corrupt nodes", "[tree]") {
  using chatrl::confidence::TreeNode;
  using chatrl::confidence::TREE_LEAF;
  using Conf = chatrl::ModelConfidence;
  // A cycle (node 1's right child points back to 0), an out-of-range feature, and a bad leaf action.
  static constexpr std::array<TreeNode, 3> bad = {{{0, 0, 2}, {0, 0, 0}, {-5, TREE_LEAF, 9}}};
  static_assert(chatrl::confidence::validate_tree<2, 3>(bad) == chatrl::ModelStatus::child_index);
  constexpr chatrl::confidence::Tree<Conf, 2, 3, 3> t{bad};
  const auto p = t.predict(std::array<chatrl::Q16_16, 2>{chatrl::Q16_16::from_int(-1), chatrl::Q16_16::from_int(5)});
  CHECK(p.action < 3);
  CHECK(p.confidence.raw() >= 0);
  CHECK(p.confidence.raw() <= chatrl::MODEL_CONFIDENCE_ONE_RAW);
  static constexpr std::array<TreeNode, 3> good = {{{65536, 1, 2}, {1 << 29, TREE_LEAF, 2}, {1 << 30, TREE_LEAF, 0}}};
  static_assert(chatrl::confidence::validate_tree<2, 3>(good) == chatrl::ModelStatus::ok);
  constexpr chatrl::confidence::Tree<Conf, 2, 3, 3> g{good};
  // x[1] <= 1.0 goes left (<=, as J48), > goes right.
  static_assert(g.predict(std::array<chatrl::Q16_16, 2>{{chatrl::Q16_16{}, chatrl::Q16_16::from_int(1)}}).action == 2);
  static_assert(g.predict(std::array<chatrl::Q16_16, 2>{{chatrl::Q16_16{}, chatrl::Q16_16::from_raw(65537)}}).action == 0);
  CHECK(g.predict(std::array<chatrl::Q16_16, 2>{{chatrl::Q16_16{}, chatrl::Q16_16::from_int(1)}}).confidence.to_double() == 0.5);
}

TEST_CASE("report: J48 10-fold CV accuracy is Weka's (iris 144/150, glass 143/214, diabetes 567/768)", "[tools][j48]") {
  // Weka 3.6.14 `J48 -t <file>`: "Correctly Classified Instances" under "Stratified cross-validation".
  struct Case {
    const char* name;
    double accuracy;
  };
  for (const Case& c : {Case{"iris", 144.0 / 150}, Case{"glass", 143.0 / 214}, Case{"diabetes", 567.0 / 768}}) {
    CAPTURE(c.name);
    const chat_train::Demo d = chat_train::read_arff(data(std::string("good/") + c.name + ".arff"));
    CHECK(chat_train::j48_cv_accuracy(chat_train::j48_data(d, -1), {}, 10) == Approx(c.accuracy).margin(1e-12));
  }
}

TEST_CASE("report: prints the Table 2 columns", "[tools][report]") {
  const auto r = tools_test::run({"report", "--in", data("good/iris.arff")});
  CHECK(r.status == 0);
  CHECK(r.out.find("| single DT depth | accuracy (train / 10-fold CV) | double DTs depth |") != std::string::npos);
  CHECK(r.out.find("| 4 | 98.00% / 96.00% |") != std::string::npos);
}
