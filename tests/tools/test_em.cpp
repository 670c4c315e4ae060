// SPDX-License-Identifier: MIT
// Weka 3.6 EM port (issue #7): java.util.Random's exact sequence, the number of clusters Weka 3.6.14 selects
// by cross-validation on six data sets (Weka's own output, `java weka.clusterers.EM -t <file>` with the class
// removed), Weka's model on iris, and recovery of the cluster count of a synthetic mixture.
#include <catch2/catch.hpp>

#include "tools/tools_test_util.hpp"

#include "chatrl/train/demo.hpp"
#include "chatrl/train/em.hpp"

#include <cmath>
#include <string>

using chat_train::em::Em;
using chat_train::em::JavaRandom;
using chat_train::em::Matrix;

namespace {

Matrix rows_of(const chat_train::Demo& d, int only) {
  Matrix m;
  m.cols = d.num_features();
  for (std::size_t r = 0; r < d.rows(); ++r)
    if (only < 0 || d.action[r] == only) {
      m.v.insert(m.v.end(), d.row(r), d.row(r) + m.cols);
      ++m.rows;
    }
  return m;
}

double mean_log_density(const chat_train::em::Model& mod, const Matrix& m) {
  double total = 0;
  for (std::size_t r = 0; r < m.rows; ++r) {
    double mx = -1e300, s = 0;
    std::vector<double> a(mod.k);
    for (std::size_t c = 0; c < mod.k; ++c) {
      a[c] = std::log(mod.prior[c]);
      for (std::size_t j = 0; j < m.cols; ++j) {
        const double z = (m.at(r, j) - mod.mean[c][j]) / mod.sd[c][j];
        a[c] += -z * z / 2 - std::log(std::sqrt(2 * M_PI)) - std::log(mod.sd[c][j]);
      }
      mx = std::max(mx, a[c]);
    }
    for (double v : a) s += std::exp(v - mx);
    total += mx + std::log(s);
  }
  return total / static_cast<double>(m.rows);
}

}  // namespace

TEST_CASE("em: JavaRandom reproduces java.util.Random (seed 42)", "[tools][em]") {
  JavaRandom r(42);  // values printed by OpenJDK 17's java.util.Random
  CHECK(r.next_int() == -1170105035);
  CHECK(r.next_double() == 0.05466526274716077);
  CHECK(r.next_int(10) == 4);
  CHECK(r.next_int(1000000007) == 662969970);
  CHECK(r.next_int(16) == 15);
}

TEST_CASE("em: the CV-selected number of clusters is Weka 3.6.14's", "[tools][em]") {
  struct Case {
    const char* file;
    int only;  // rows of this class only (-1: all), class attribute dropped
    std::size_t weka_k;
  };
  const Case cases[] = {{"iris", -1, 5}, {"iris", 0, 3}, {"iris", 1, 2}, {"iris", 2, 3}, {"glass", -1, 2}, {"diabetes", -1, 3}};
  for (const auto& c : cases) {
    CAPTURE(c.file, c.only);
    const auto d = chat_train::read_arff(tools_test::data(std::string("good/") + c.file + ".arff"));
    const Matrix m = rows_of(d, c.only);
    const auto model = Em(m, {}).fit();
    CHECK(model.k == c.weka_k);
  }
}

TEST_CASE("em: iris gives Weka's model (priors, means, std-devs, log-likelihood -1.60803)", "[tools][em]") {
  const auto d = chat_train::read_arff(tools_test::data("good/iris.arff"));
  const Matrix m = rows_of(d, -1);
  const auto model = Em(m, {}).fit();
  REQUIRE(model.k == 5);
  // Weka 3.6.14 printout, cluster 0 and 4 (4 decimals) and the training log likelihood (5 decimals).
  CHECK(model.prior[0] == Approx(0.18).margin(0.005));
  CHECK(model.mean[0][0] == Approx(4.7748).margin(5e-5));
  CHECK(model.sd[0][3] == Approx(0.0557).margin(5e-5));
  CHECK(model.mean[4][2] == Approx(3.8630).margin(5e-5));
  CHECK(model.sd[4][1] == Approx(0.2512).margin(5e-5));
  CHECK(mean_log_density(model, m) == Approx(-1.60803).margin(5e-6));
  // Per class where no log-likelihood decrease occurs: Versicolor -0.59318, Virginica -1.12079.
  CHECK(mean_log_density(Em(rows_of(d, 1), {}).fit(), rows_of(d, 1)) == Approx(-0.59318).margin(5e-6));
  CHECK(mean_log_density(Em(rows_of(d, 2), {}).fit(), rows_of(d, 2)) == Approx(-1.12079).margin(5e-6));
}

TEST_CASE("em: recovers the number of components of a synthetic mixture", "[tools][em]") {
  for (std::size_t true_k : {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{4}}) {
    CAPTURE(true_k);
    Matrix m;
    m.cols = 3;
    JavaRandom r(7);
    for (std::size_t i = 0; i < 600; ++i) {
      const std::size_t comp = i % true_k;
      for (std::size_t j = 0; j < 3; ++j) {
        // Box-Muller; unit-variance components about 12 std-devs apart.
        const double u1 = 1 - r.next_double(), u2 = r.next_double();
        const double z = std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
        m.v.push_back(10.0 * static_cast<double>(comp) * (j == 0 ? 1.0 : -0.5) + z);
      }
      ++m.rows;
    }
    CHECK(Em(m, {}).fit().k == true_k);
  }
}
