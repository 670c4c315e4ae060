// SPDX-License-Identifier: MIT
// em.hpp: Weka 3.6's EM clusterer (weka/clusterers/EM.java, SimpleKMeans.java; research notes chat-method.md
// section 3.2) on numeric data: diagonal Gaussians, initialised from the best of 10 SimpleKMeans runs, iterated
// until the mean log-likelihood gains < 1e-6 (at most 100 iterations), sigma floored at minStdDev = 1e-6 via the
// attribute's std-dev; the number of clusters chosen by greedy 10-fold cross-validated log-likelihood (N = -1).
// java.util.Random is reproduced exactly, so the fold shuffles and k-means seeds follow Weka's sequence.
// Host-only (double, heap).
#pragma once

#include "chatrl/java_random.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <set>
#include <stdexcept>
#include <vector>

namespace chat_train::em {

/// java.util.Random (core's integer one) plus nextDouble: the exact sequence Weka draws from.
class JavaRandom : public chatrl::JavaRandom {
 public:
  explicit JavaRandom(std::int64_t seed) : chatrl::JavaRandom(static_cast<std::uint64_t>(seed)) {}
  double next_double() { return static_cast<double>(next_53()) * 0x1.0p-53; }
};

/// Rows of numeric data (one action's demonstrations), row-major.
struct Matrix {
  std::size_t rows = 0, cols = 0;
  std::vector<double> v;
  const double* row(std::size_t r) const { return v.data() + r * cols; }
  double at(std::size_t r, std::size_t c) const { return v[r * cols + c]; }
};

/// Instances.randomize: Fisher-Yates from the end with nextInt(j + 1).
inline void randomize(std::vector<std::size_t>& idx, JavaRandom& r) {
  for (std::size_t j = idx.size() - 1; j > 0 && !idx.empty(); --j)
    std::swap(idx[j], idx[static_cast<std::size_t>(r.next_int(static_cast<std::int32_t>(j + 1)))]);
}

/// Instances.trainCV / testCV fold boundaries.
inline void fold_bounds(std::size_t n, std::size_t folds, std::size_t fold, std::size_t& first, std::size_t& count) {
  count = n / folds;
  std::size_t offset = n % folds;
  if (fold < n % folds) {
    ++count;
    offset = fold;
  }
  first = fold * (n / folds) + offset;
}

/// Sample variance (n - 1), 0 for n <= 1 or negative rounding (Instances.variance).
inline double variance(const Matrix& m, const std::vector<std::size_t>& rows, std::size_t c) {
  double sum = 0, sq = 0, w = 0;
  for (auto r : rows) {
    const double x = m.at(r, c);
    sum += x;
    sq += x * x;
    w += 1;
  }
  if (w <= 1) return 0;
  const double v = (sq - (sum * sum / w)) / (w - 1);
  return v < 0 ? 0 : v;
}

/// weka.experiment.Stats std-dev: +inf for a single value, NaN for none.
inline double stats_std_dev(const Matrix& m, const std::vector<std::size_t>& rows, std::size_t c) {
  if (rows.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (rows.size() == 1) return std::numeric_limits<double>::infinity();
  double sum = 0, sq = 0;
  for (auto r : rows) {
    sum += m.at(r, c);
    sq += m.at(r, c) * m.at(r, c);
  }
  const double n = static_cast<double>(rows.size());
  double s = (sq - (sum * sum) / n) / (n - 1);
  if (s < 0) s = 0;
  return std::sqrt(s);
}

struct KMeansResult {
  std::size_t k = 0;
  std::vector<std::vector<double>> centroids, std_devs;
  std::vector<std::size_t> sizes;
  double squared_error = 0;
};

/// SimpleKMeans' attributes normalised to [0, 1] over `rows`: (x - lo) / (hi - lo), 0 for a constant attribute.
/// Row i of `rows` normalised is x[i d .. i d + d); kmeans reads these instead of normalising every distance's
/// terms again (the same doubles: the same expression on the same values).
struct Normalised {
  std::size_t d = 0;
  std::vector<double> lo, hi, x;
  double of(double v, std::size_t c) const { return hi[c] == lo[c] ? 0.0 : (v - lo[c]) / (hi[c] - lo[c]); }
  const double* row(std::size_t i) const { return x.data() + i * d; }
};

inline Normalised normalise(const Matrix& m, const std::vector<std::size_t>& rows) {
  Normalised z;
  z.d = m.cols;
  z.lo.assign(z.d, std::numeric_limits<double>::infinity());
  z.hi.assign(z.d, -std::numeric_limits<double>::infinity());
  for (auto r : rows)
    for (std::size_t c = 0; c < z.d; ++c) {
      z.lo[c] = std::min(z.lo[c], m.at(r, c));
      z.hi[c] = std::max(z.hi[c], m.at(r, c));
    }
  z.x.resize(rows.size() * z.d);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t c = 0; c < z.d; ++c) z.x[i * z.d + c] = z.of(m.at(rows[i], c), c);
  return z;
}

/// SimpleKMeans.buildClusterer with Euclidean distance on attributes normalised to [0, 1] over `rows` (z:
/// normalise(m, rows), shared by EM's 10 runs on the same rows).
inline KMeansResult kmeans(const Matrix& m, const std::vector<std::size_t>& rows, const Normalised& z, std::size_t k,
                           std::int32_t seed) {
  const std::size_t d = m.cols, n = rows.size();
  std::vector<double> cz;  // the centroids normalised, kk x d, formed once an iteration
  auto dist = [&](std::size_t i, std::size_t c) {
    const double* a = z.row(i);
    const double* b = cz.data() + c * d;
    double s = 0;
    for (std::size_t j = 0; j < d; ++j) {
      const double t = a[j] - b[j];
      s += t * t;
    }
    return std::sqrt(s);
  };
  KMeansResult res;
  JavaRandom rnd(seed);
  std::vector<std::size_t> init = rows;
  std::set<std::vector<double>> seen;  // DecisionTableHashKey: identical instances are one centroid
  for (std::size_t j = n; j-- > 0;) {
    const auto pick = static_cast<std::size_t>(rnd.next_int(static_cast<std::int32_t>(j + 1)));
    std::vector<double> v(m.row(init[pick]), m.row(init[pick]) + d);
    if (seen.insert(v).second) res.centroids.push_back(v);
    std::swap(init[j], init[pick]);
    if (res.centroids.size() == k) break;
  }
  std::size_t kk = res.centroids.size();
  std::vector<std::size_t> assign(n, 0);
  std::vector<std::vector<std::size_t>> members;
  std::vector<double> sq_err;
  bool converged = false;
  int iterations = 0;
  while (!converged) {
    ++iterations;
    converged = true;
    sq_err.assign(kk, 0.0);
    cz.resize(kk * d);
    for (std::size_t c = 0; c < kk; ++c)
      for (std::size_t j = 0; j < d; ++j) cz[c * d + j] = z.of(res.centroids[c][j], j);
    for (std::size_t i = 0; i < n; ++i) {
      double best = static_cast<double>(std::numeric_limits<std::int32_t>::max());
      std::size_t bc = 0;
      for (std::size_t c = 0; c < kk; ++c) {
        const double dd = dist(i, c);
        if (dd < best) {
          best = dd;
          bc = c;
        }
      }
      sq_err[bc] += best * best;
      if (bc != assign[i]) converged = false;
      assign[i] = bc;
    }
    members.assign(kk, {});
    for (std::size_t i = 0; i < n; ++i) members[assign[i]].push_back(rows[i]);
    std::vector<std::vector<double>> next;
    std::vector<std::vector<std::size_t>> kept;
    for (std::size_t c = 0; c < kk; ++c) {
      if (members[c].empty()) continue;
      std::vector<double> mean(d, 0.0);
      for (auto r : members[c])
        for (std::size_t a = 0; a < d; ++a) mean[a] += m.at(r, a);
      for (auto& x : mean) x /= static_cast<double>(members[c].size());
      next.push_back(mean);
      kept.push_back(members[c]);
    }
    if (next.size() != kk) {  // empty clusters vanish (Weka renumbers the survivors)
      kk = next.size();
      if (!converged) {
        // assignments refer to old numbering; Weka keeps going and reassigns next iteration
      }
      members = kept;
    }
    res.centroids = next;
    if (iterations == 500) converged = true;  // SimpleKMeans -I 500
  }
  res.k = kk;
  res.squared_error = 0;
  for (double e : sq_err) res.squared_error += e;
  res.sizes.clear();
  res.std_devs.clear();
  for (std::size_t c = 0; c < kk; ++c) {
    res.sizes.push_back(members[c].size());
    std::vector<double> sd(d);
    for (std::size_t a = 0; a < d; ++a) sd[a] = std::sqrt(variance(m, members[c], a));
    res.std_devs.push_back(sd);
  }
  return res;
}

inline KMeansResult kmeans(const Matrix& m, const std::vector<std::size_t>& rows, std::size_t k, std::int32_t seed) {
  return kmeans(m, rows, normalise(m, rows), k, seed);
}

struct Options {
  int num_clusters = -1;         ///< -N; -1 chooses by cross-validation
  int max_iterations = 100;      ///< -I
  double min_std_dev = 1e-6;     ///< -M
  std::int32_t seed = 100;       ///< -S
  std::size_t max_clusters = 64; ///< safety cap on the CV search (Weka 3.6 has none)
};

/// A fitted mixture of diagonal Gaussians.
struct Model {
  std::size_t k = 0, d = 0;
  std::vector<double> prior;                 ///< k
  std::vector<std::vector<double>> mean, sd; ///< k x d
  double log_likelihood = 0;                 ///< mean per instance, from the last E-step
  std::vector<std::vector<double>> weights;  ///< rows x k responsibilities from the last E-step
  std::vector<double> cv_log_likelihood;     ///< CV score per k tried (1, 2, ...)
  int iterations = 0;
};

class EmptyCluster : public std::runtime_error {
 public:
  EmptyCluster() : std::runtime_error("Cluster empty!") {}
};

class Em {
 public:
  Em(const Matrix& m, Options o) : m_(m), o_(o), rr_(o.seed) {}

  Model fit() {
    std::vector<std::size_t> all(m_.rows);
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    reseed(o_.seed);
    if (o_.num_clusters < 0) {
      if (m_.rows > 9) {
        k_ = cv_clusters(all);
        reseed(o_.seed);
      } else {
        k_ = 1;
      }
    } else {
      k_ = static_cast<std::size_t>(o_.num_clusters);
    }
    init(all);
    model_.log_likelihood = iterate(all);
    model_.cv_log_likelihood = cv_scores_;
    return model_;
  }

 private:
  void reseed(std::int32_t seed) {
    rr_ = JavaRandom(seed);
    for (int i = 0; i < 10; ++i) rr_.next_double();
  }

  /// EM_Init: best of 10 k-means runs (lowest squared error) gives means, std-devs and priors.
  void init(const std::vector<std::size_t>& rows) {
    KMeansResult best;
    double best_err = std::numeric_limits<double>::max();
    const Normalised z = normalise(m_, rows);
    for (int i = 0; i < 10; ++i) {
      KMeansResult r = kmeans(m_, rows, z, k_, rr_.next_int());
      if (r.squared_error < best_err) {
        best_err = r.squared_error;
        best = std::move(r);
      }
    }
    k_ = best.k;
    model_ = Model{};
    model_.k = k_;
    model_.d = m_.cols;
    model_.mean = best.centroids;
    model_.sd = best.std_devs;
    model_.prior.assign(k_, 0.0);
    double total = 0;
    for (std::size_t c = 0; c < k_; ++c) {
      for (std::size_t a = 0; a < m_.cols; ++a) {
        if (model_.sd[c][a] <= o_.min_std_dev) {
          model_.sd[c][a] = stats_std_dev(m_, rows, a);
          if (model_.sd[c][a] <= o_.min_std_dev) model_.sd[c][a] = o_.min_std_dev;
        }
      }
      model_.prior[c] = static_cast<double>(best.sizes[c]);
      total += model_.prior[c];
    }
    for (auto& p : model_.prior) p /= total;
  }

  /// Per-cluster terms of log_joint that do not depend on the instance, formed once an E-step: 2 s^2 and log s per
  /// attribute, log prior per cluster (the same doubles as forming them for every instance).
  void cluster_terms() {
    const std::size_t d = m_.cols;
    two_ss_.resize(k_ * d);
    log_sd_.resize(k_ * d);
    log_prior_.resize(k_);
    for (std::size_t c = 0; c < k_; ++c) {
      if (!(model_.prior[c] > 0)) throw EmptyCluster();
      for (std::size_t a = 0; a < d; ++a) {
        const double s = model_.sd[c][a];
        two_ss_[c * d + a] = 2 * s * s;
        log_sd_[c * d + a] = std::log(s);
      }
      log_prior_[c] = std::log(model_.prior[c]);
    }
  }

  /// The log of prior x density of instance x under each cluster, into w (k_ values); cluster_terms() first.
  void log_joint(const double* x, std::vector<double>& w) const {
    static const double norm_const = std::log(std::sqrt(2 * M_PI));
    const std::size_t d = m_.cols;
    w.resize(k_);
    for (std::size_t c = 0; c < k_; ++c) {
      double lp = 0;
      for (std::size_t a = 0; a < d; ++a) {
        const double diff = x[a] - model_.mean[c][a];
        lp += -(diff * diff / two_ss_[c * d + a]) - norm_const - log_sd_[c * d + a];
      }
      w[c] = lp + log_prior_[c];
    }
  }

  /// E-step: mean log-likelihood; with change_weights, responsibilities and priors are re-estimated.
  double e_step(const std::vector<std::size_t>& rows, bool change_weights) {
    double llk = 0;
    if (change_weights) model_.weights.assign(rows.size(), std::vector<double>(k_, 0.0));
    if (!rows.empty()) cluster_terms();  // an empty cluster throws at the first instance, as Weka's does
    std::vector<double> a, e(k_);
    for (std::size_t l = 0; l < rows.size(); ++l) {
      log_joint(m_.row(rows[l]), a);
      const double mx = *std::max_element(a.begin(), a.end());
      double sum = 0;
      for (std::size_t c = 0; c < k_; ++c) {
        e[c] = std::exp(a[c] - mx);
        sum += e[c];
      }
      llk += mx + std::log(sum);
      if (change_weights)
        for (std::size_t c = 0; c < k_; ++c) model_.weights[l][c] = e[c] / sum;
    }
    if (change_weights) {
      std::vector<double> p(k_, 0.0);
      double t = 0;
      for (const auto& w : model_.weights)
        for (std::size_t c = 0; c < k_; ++c) p[c] += w[c];
      for (double v : p) t += v;
      for (std::size_t c = 0; c < k_; ++c) model_.prior[c] = p[c] / t;
    }
    return llk / static_cast<double>(rows.size());
  }

  void m_step(const std::vector<std::size_t>& rows) {
    const std::size_t d = m_.cols;
    mean_prev_ = model_.mean;  // new_estimators keeps the previous model (m_modelNormalPrev)
    sd_prev_ = model_.sd;
    for (std::size_t c = 0; c < k_; ++c) {
      for (std::size_t a = 0; a < d; ++a) {
        double s0 = 0, s1 = 0, s2 = 0;
        for (std::size_t l = 0; l < rows.size(); ++l) {
          const double x = m_.at(rows[l], a), w = model_.weights[l][c];
          s0 += x * w;
          s2 += w;
          s1 += x * x * w;
        }
        if (s2 <= 0) {
          model_.sd[c][a] = std::numeric_limits<double>::max();
          model_.mean[c][a] = o_.min_std_dev;
          continue;
        }
        double var = (s1 - (s0 * s0 / s2)) / s2;
        if (var < 0) var = 0;
        double sd = std::sqrt(var);
        if (sd <= o_.min_std_dev) {
          sd = stats_std_dev(m_, rows, a);
          if (sd <= o_.min_std_dev) sd = o_.min_std_dev;
        }
        if (sd <= 0 || std::isinf(sd)) sd = o_.min_std_dev;
        model_.sd[c][a] = sd;
        model_.mean[c][a] = s0 / s2;
      }
    }
  }

  /// iterate(): E, convergence test, M; an empty cluster restarts from a new seed (after 5, one cluster fewer).
  double iterate(const std::vector<std::size_t>& rows) {
    std::int32_t seed = o_.seed;
    int restarts = 0;
    for (;;) {
      try {
        double llk = 0, old = 0;
        for (int i = 0; i < o_.max_iterations; ++i) {
          old = llk;
          llk = e_step(rows, true);
          model_.iterations = i + 1;
          if (i > 0 && (llk - old) < 1e-6) {
            if (llk - old < 0) {  // the likelihood fell: Weka 3.6.14 reverts the Gaussians to the previous
              model_.mean = mean_prev_;  // M-step's; its final model keeps the latest priors (checked against
              model_.sd = sd_prev_;      // weka.jar 3.6.14 output)
            }
            break;
          }
          m_step(rows);
        }
        return llk;
      } catch (const EmptyCluster&) {
        ++seed;
        ++restarts;
        rr_ = JavaRandom(seed);
        for (int z = 0; z < 10; ++z) {
          rr_.next_double();
          rr_.next_int();
        }
        if (restarts > 5) {
          if (k_ > 1) --k_;
          restarts = 0;
        }
        init(rows);
      }
    }
  }

  /// CVClusters: k = 1, 2, ... while the 10-fold mean test log-likelihood improves; the last improving k.
  std::size_t cv_clusters(const std::vector<std::size_t>& all) {
    double best = -std::numeric_limits<double>::max();
    std::size_t k = 1;
    const std::size_t folds = std::min<std::size_t>(10, all.size());
    std::int32_t seed = o_.seed;
    int restarts = 0;
    for (;;) {
      JavaRandom cvr(o_.seed);
      std::vector<std::size_t> copy = all;
      randomize(copy, cvr);
      double total = 0;
      bool ok = true, stop = false;
      for (std::size_t f = 0; f < folds; ++f) {
        std::size_t first = 0, count = 0;
        fold_bounds(copy.size(), folds, f, first, count);
        std::vector<std::size_t> train, test;
        for (std::size_t i = 0; i < copy.size(); ++i) (i >= first && i < first + count ? test : train).push_back(copy[i]);
        randomize(train, cvr);  // trainCV(folds, f, random) shuffles its result
        if (k > train.size()) {
          stop = true;
          break;
        }
        reseed(seed);
        k_ = k;
        try {
          init(train);
          iterate(train);
          total += e_step(test, false);
        } catch (const EmptyCluster&) {
          ++seed;
          ++restarts;
          ok = false;
          break;
        }
      }
      if (stop || restarts > 5) break;
      if (!ok) continue;  // the same k again with the next seed
      restarts = 0;
      seed = o_.seed;
      total /= static_cast<double>(folds);
      cv_scores_.push_back(total);
      if (total > best && k < o_.max_clusters) {
        best = total;
        ++k;
      } else {
        if (total > best) return k;  // capped
        break;
      }
    }
    return k > 1 ? k - 1 : 1;
  }

  const Matrix& m_;
  Options o_;
  JavaRandom rr_;
  std::size_t k_ = 1;
  Model model_;
  std::vector<std::vector<double>> mean_prev_, sd_prev_;
  std::vector<double> cv_scores_;
  std::vector<double> two_ss_, log_sd_, log_prior_;  // cluster_terms()
};

}  // namespace chat_train::em
