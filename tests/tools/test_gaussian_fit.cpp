// SPDX-License-Identifier: MIT
// test_gaussian_fit.cpp: chat-train's GPHAT fit on a demonstration where one action is too rare for a
// covariance: chat-train refuses it with a located error; chat-bench's options fit the other actions and leave
// that one without a classifier (skip_sparse_actions), so the model never proposes it, or fit every action with
// EM's diagonal Gaussians when one is too rare for a full covariance (diagonal_if_sparse).
#include <catch2/catch.hpp>

#include "tools/tools_test_util.hpp"

#include "chatrl/train/gaussian_fit.hpp"

#include <filesystem>
#include <fstream>
#include <string>

namespace ct = chat_train;

namespace {
/// 40 rows of actions 0 and 1 in two separated blobs, and `rare` rows of action 2.
std::string write_sparse_demo(const tools_test::Scratch& s, int rare = 1) {
  const std::string path = s.path("sparse" + std::to_string(rare) + ".csv");
  std::ofstream out(path);
  out << "# chatrl-demo v1 domain=toy features=2 actions=3 source=scripted\n";
  out << "episode,x,y,action\n";
  for (int i = 0; i < 20; ++i) {
    out << "0," << (i % 5) * 0.1 << "," << (i / 5) * 0.1 << ",0\n";
    out << "0," << 5 + (i % 5) * 0.1 << "," << 5 + (i / 5) * 0.1 << ",1\n";
  }
  for (int i = 0; i < rare; ++i) out << "0," << 10 + i * 0.5 << ",-10,2\n";
  return path;
}
}  // namespace

TEST_CASE("gaussian fit: an action with one row is refused, or skipped on request", "[tools][gaussian]") {
  tools_test::Scratch s("gaussian-sparse");
  const ct::FitData f = ct::prepare_fit_data(write_sparse_demo(s));
  ct::HeaderContext h;
  h.name = "sparse";
  h.kind = "gaussian";
  ct::GaussianFitOptions o;
  o.full_covariance = false;
  try {
    ct::fit_gaussian(f, o, h, 0);
    FAIL("a one-row action must be refused");
  } catch (const ct::Error& e) {
    const std::string what = e.what();
    CHECK(what.find("sparse1.csv:43:1") != std::string::npos);  // the row of action 2 (line 43)
    CHECK(what.find("action 2 has 1 rows") != std::string::npos);
  }
  o.skip_sparse_actions = true;
  const ct::GaussianFitResult r = ct::fit_gaussian(f, o, h, 0);
  REQUIRE(r.clusters_per_action.size() == 3);
  CHECK(r.clusters_per_action[0] >= 1);
  CHECK(r.clusters_per_action[1] >= 1);
  CHECK(r.clusters_per_action[2] == 0);
  for (const auto& c : r.model.clusters) CHECK(c.action != 2);
  bool noted = false;
  for (const auto& n : r.notes) noted = noted || n.find("action 2 has 1 rows, too few for a covariance") != std::string::npos;
  CHECK(noted);
  CHECK(r.training_accuracy == Approx(40.0 / 41.0));  // every row of the fitted actions, not the skipped one
}

TEST_CASE("gaussian fit: a full covariance falls back to diagonal for the whole model on request",
          "[tools][gaussian]") {
  tools_test::Scratch s("gaussian-diagonal");
  const ct::FitData f = ct::prepare_fit_data(write_sparse_demo(s, 2));  // 2 rows: a variance, not a 2 x 2 covariance
  ct::HeaderContext h;
  h.name = "sparse";
  h.kind = "gaussian";
  ct::GaussianFitOptions o;  // full covariance
  o.skip_sparse_actions = true;
  const ct::GaussianFitResult skipped = ct::fit_gaussian(f, o, h, 0);
  CHECK(skipped.full_covariance);
  CHECK(skipped.clusters_per_action[2] == 0);

  o.diagonal_if_sparse = true;
  const ct::GaussianFitResult r = ct::fit_gaussian(f, o, h, 0);
  CHECK_FALSE(r.full_covariance);
  REQUIRE(r.clusters_per_action.size() == 3);
  CHECK(r.clusters_per_action[2] >= 1);  // action 2 now has its (diagonal) classifier
  bool noted = false;
  for (const auto& n : r.notes)
    noted = noted || n.find("action 2 has 2 rows, too few for a full covariance") != std::string::npos;
  CHECK(noted);
  CHECK(r.header.find("diagonal covariance") != std::string::npos);

  // The same model as asking for the diagonal covariance outright.
  ct::GaussianFitOptions d;
  d.full_covariance = false;
  const ct::GaussianFitResult ref = ct::fit_gaussian(f, d, h, 0);
  REQUIRE(ref.model.clusters.size() == r.model.clusters.size());
  for (std::size_t c = 0; c < r.model.clusters.size(); ++c) {
    CHECK(r.model.clusters[c].action == ref.model.clusters[c].action);
    CHECK(r.model.clusters[c].mean == ref.model.clusters[c].mean);
    CHECK(r.model.clusters[c].whiten == ref.model.clusters[c].whiten);
  }
  CHECK(r.training_accuracy == ref.training_accuracy);
}

TEST_CASE("gaussian fit: no selectable action with rows is refused, or never confident on request",
          "[tools][gaussian]") {
  tools_test::Scratch s("gaussian-none");
  const std::string path = s.path("none.csv");
  {
    std::ofstream out(path);
    out << "# chatrl-demo v1 domain=toy features=2 actions=3 source=scripted\n";
    out << "episode,x,y,action\n";
    for (int i = 0; i < 30; ++i) out << "0," << (i % 5) * 0.1 << "," << (i / 5) * 0.1 << ",0\n";
    out << "0,5,5,1\n";  // one row of each selectable action: too few for any covariance
    out << "0,9,-9,2\n";
  }
  const ct::FitData f = ct::prepare_fit_data(path);
  ct::HeaderContext h;
  h.name = "none";
  h.kind = "gaussian";
  ct::GaussianFitOptions o;
  o.actions = {1, 2};
  o.full_covariance = false;
  CHECK_THROWS_WITH(ct::fit_gaussian(f, o, h, 0), Catch::Contains("action 1 has 1 rows"));
  o.skip_sparse_actions = true;
  const ct::GaussianFitResult r = ct::fit_gaussian(f, o, h, 0);
  for (const auto& c : r.model.clusters) CHECK_FALSE(c.selectable);  // only action 0's background clusters
  CHECK(r.clusters_per_action[0] >= 1);
  bool noted = false;
  for (const auto& n : r.notes) noted = noted || n.find("the model is never confident") != std::string::npos;
  CHECK(noted);
  // The double model and the device kernel both decide action 0 at confidence 0, on every row.
  CHECK(r.agreement == 1.0);
  for (std::size_t row = 0; row < f.demo.rows(); ++row) {
    std::size_t a = 9;
    double c = 1;
    ct::gaussian_decide(r.model, f.demo.row(row), a, c);
    CHECK(a == 0);
    CHECK(c == 0.0);
  }
  // A selected action the demonstration never shows: chat-train says so instead of writing a model that can
  // propose nothing.
  ct::GaussianFitOptions absent;
  absent.actions = {2};
  absent.full_covariance = false;
  const ct::FitData f2 = ct::prepare_fit_data(write_sparse_demo(s, 0));  // actions 0 and 1 only
  CHECK_THROWS_WITH(ct::fit_gaussian(f2, absent, h, 0), Catch::Contains("--actions: no selected action has rows"));
}

namespace {
/// The header without its "Regenerate:" line (line 3), which is the command line itself.
std::string without_command(const std::string& header) {
  const auto a = header.find("// Regenerate: ");
  return a == std::string::npos ? header : header.substr(0, a) + header.substr(header.find('\n', a) + 1);
}
}  // namespace

TEST_CASE("gaussian fit: chat-train fit's default fits a demonstration with an action seen once", "[tools][gaussian]") {
  tools_test::Scratch s("gaussian-cli-sparse");
  const std::string in = write_sparse_demo(s), out = s.path("sparse_model.hpp");
  // --covariance auto (the default): diagonal for every action, no classifier for action 2; one warning line.
  const auto r = tools_test::run({"fit", "--model", "gaussian", "--in", in, "--out", out});
  CHECK(r.status == 0);
  CHECK(r.err == in + ":43:1: warning: too few rows for a full covariance of 2 features (3): action 2 has 1; fitted "
                      "diagonal covariances for every action, no classifier for action 2 (a variance needs 2 rows); "
                      "--covariance full refuses instead\n");
  const std::string header = tools_test::slurp(out);
  CHECK(header.find("namespace chatrl::models::sparse_model {") != std::string::npos);  // --name from --out
  CHECK(header.find("// action 2 has 1 rows, too few for a full covariance of 2 features: diagonal covariance for "
                    "every action\n") != std::string::npos);
  CHECK(header.find("// action 2 has 1 rows, too few for a covariance: no classifier\n") != std::string::npos);
  CHECK(header.find("\"--covariance diagonal --confidence posterior_cluster") != std::string::npos);
  CHECK(header.find("diagonal covariance, ridge") != std::string::npos);
  // --covariance full still refuses it: the located error, exit 2, nothing written.
  const std::string full_out = s.path("full.hpp");
  const auto f = tools_test::run({"fit", "--model", "gaussian", "--in", in, "--out", full_out, "--covariance", "full"});
  CHECK(f.status == chat_train::EXIT_BAD_INPUT);
  CHECK(f.err == in + ":43:1: error: too few rows for a covariance: action 2 has 1 rows, a full covariance of 2 "
                      "features needs 3 (or use --covariance diagonal)\n");
  CHECK(f.out.empty());
  CHECK_FALSE(std::filesystem::exists(full_out));
  const auto bad = tools_test::run({"fit", "--model", "gaussian", "--in", in, "--out", full_out, "--covariance", "x"});
  CHECK(bad.status == chat_train::EXIT_BAD_INPUT);
  CHECK(bad.err == "chat-train: error: --covariance must be auto, full or diagonal\n");
}

TEST_CASE("gaussian fit: --covariance auto with two rows of an action keeps its classifier, diagonal",
          "[tools][gaussian]") {
  tools_test::Scratch s("gaussian-cli-two");
  const std::string in = write_sparse_demo(s, 2), out = s.path("m.hpp");
  const auto r = tools_test::run({"fit", "--model", "gaussian", "--in", in, "--out", out, "--name", "two"});
  CHECK(r.status == 0);
  CHECK(r.err == in + ":43:1: warning: too few rows for a full covariance of 2 features (3): action 2 has 2; fitted "
                      "diagonal covariances for every action; --covariance full refuses instead\n");
  CHECK(r.out.find("clusters per action [") != std::string::npos);
  CHECK(r.out.find(", 0]") == std::string::npos);  // action 2 has its clusters
}

TEST_CASE("gaussian fit: --covariance auto is full, byte for byte, when every action has the rows",
          "[tools][gaussian]") {
  tools_test::Scratch s("gaussian-cli-auto");
  const std::string in = tools_test::data("good/iris.arff");
  const std::string a = s.path("a.hpp"), f = s.path("f.hpp");
  const auto ra = tools_test::run({"fit", "--model", "gaussian", "--in", in, "--out", a, "--name", "iris"});
  const auto rf =
      tools_test::run({"fit", "--model", "gaussian", "--in", in, "--out", f, "--name", "iris", "--covariance", "full"});
  REQUIRE(ra.status == 0);
  REQUIRE(rf.status == 0);
  CHECK(ra.err.empty());  // no warning
  CHECK(ra.out == rf.out);
  CHECK(without_command(tools_test::slurp(a)) == without_command(tools_test::slurp(f)));
}
