// SPDX-License-Identifier: MIT
// j48.hpp: C4.5 release 8 as Weka 3.6's J48 builds it with its defaults (-C 0.25 -M 2): binary numeric splits
// chosen by gain ratio among attributes with at least average MDL-corrected info gain, thresholds moved to the
// largest training value <= the midpoint, then collapse(), then pessimistic pruning with subtree raising.
// Ported from weka/classifiers/trees/j48/{C45ModelSelection,C45Split,C45PruneableClassifierTree,ClassifierTree,
// Distribution,Stats,InfoGainSplitCrit,GainRatioSplitCrit}.java (research notes chat-method.md section 3.1),
// including their 1e-6 comparison tolerances. Numeric attributes only; no missing values (the demonstration
// format has neither). Host-only (double, heap).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace chat_train::j48 {

// ----------------------------------------------------------------------------- Weka's Utils comparisons
inline constexpr double SMALL = 1e-6;
inline bool gr(double a, double b) { return a - b > SMALL; }
inline bool sm(double a, double b) { return b - a > SMALL; }
inline bool sm_or_eq(double a, double b) { return a - b < SMALL; }
inline bool gr_or_eq(double a, double b) { return b - a < SMALL; }
inline bool eq(double a, double b) { return a - b < SMALL && b - a < SMALL; }

/// Inverse of the standard normal CDF (Wichura 1988, algorithm AS 241, PPND16: ~1e-16 relative accuracy).
inline double normal_inverse(double p) {
  const double q = p - 0.5;
  if (std::fabs(q) <= 0.425) {
    const double r = 0.180625 - q * q;
    return q *
           (((((((r * 2509.0809287301226727 + 33430.575583588128105) * r + 67265.770927008700853) * r +
                45921.953931549871457) * r + 13731.693765509461125) * r + 1971.5909503065514427) * r +
             133.14166789178437745) * r + 3.387132872796366608) /
           (((((((r * 5226.495278852545925 + 28729.085735721942674) * r + 39307.89580009271061) * r +
                21213.794301586595867) * r + 5394.1960214247511077) * r + 687.1870074920579083) * r +
             42.313330701600911252) * r + 1.0);
  }
  double r = q < 0 ? p : 1.0 - p;
  r = std::sqrt(-std::log(r));
  double v = 0;
  if (r <= 5.0) {
    r -= 1.6;
    v = (((((((r * 7.7454501427834140764e-4 + 0.0227238449892691845833) * r + 0.24178072517745061177) * r +
             1.27045825245236838258) * r + 3.64784832476320460504) * r + 5.7694972214606914055) * r +
          4.6303378461565452959) * r + 1.42343711074968357734) /
        (((((((r * 1.05075007164441684324e-9 + 5.475938084995344946e-4) * r + 0.0151986665636164571966) * r +
             0.14810397642748007459) * r + 0.68976733498510000455) * r + 1.6763848301838038494) * r +
          2.05319162663775882187) * r + 1.0);
  } else {
    r -= 5.0;
    v = (((((((r * 2.01033439929228813265e-7 + 2.71155556874348757815e-5) * r + 0.0012426609473880784386) * r +
             0.026532189526576123093) * r + 0.29656057182850489123) * r + 1.7848265399172913358) * r +
          5.4637849111641143699) * r + 6.6579046435011037772) /
        (((((((r * 2.04426310338993978564e-15 + 1.4215117583164458887e-7) * r + 1.8463183175100546818e-5) * r +
             7.868691311456132591e-4) * r + 0.0148753612908506148525) * r + 0.13692988092273580531) * r +
          0.59983220655588793769) * r + 1.0);
  }
  return q < 0 ? -v : v;
}

/// Weka Stats.addErrs: extra errors for a leaf of N (weighted) instances with e errors at confidence CF
/// (C4.5's upper confidence limit of the binomial; CF is a Java float in Weka, 0.25f is exact).
inline double add_errs(double n, double e, double cf) {
  if (cf > 0.5) return 0;  // Weka: "WARNING: CF > 0.5", ignored
  if (e < 1) {
    const double base = n * (1 - std::pow(cf, 1 / n));
    if (e == 0) return base;
    return base + e * (add_errs(n, 1, cf) - base);
  }
  if (e + 0.5 >= n) return std::max(n - e, 0.0);
  const double z = normal_inverse(1 - cf);
  const double f = (e + 0.5) / n;
  const double r =
      (f + (z * z) / (2 * n) + z * std::sqrt((f / n) - (f * f / n) + (z * z / (4 * n * n)))) / (1 + (z * z) / n);
  return (r * n) - e;
}

// ------------------------------------------------------------------------------------------ data, counts
struct Data {
  std::size_t num_features = 0, num_classes = 0;
  std::vector<double> x;    ///< rows x features
  std::vector<int> y;       ///< class per row
  std::vector<std::string> feature_names, class_names;
  std::size_t rows() const { return y.size(); }
  double at(std::size_t r, std::size_t j) const { return x[r * num_features + j]; }
};

using Rows = std::vector<std::size_t>;

/// Weka's Distribution: weighted class counts per bag (every instance has weight 1 here).
struct Distribution {
  std::vector<std::vector<double>> per_class_per_bag;
  std::vector<double> per_bag, per_class;
  double total = 0;

  Distribution(std::size_t bags, std::size_t classes)
      : per_class_per_bag(bags, std::vector<double>(classes, 0.0)), per_bag(bags, 0.0), per_class(classes, 0.0) {}
  void add(std::size_t bag, int cls) {
    const auto c = static_cast<std::size_t>(cls);
    per_class_per_bag[bag][c] += 1;
    per_bag[bag] += 1;
    per_class[c] += 1;
    total += 1;
  }
  void shift(std::size_t from, std::size_t to, int cls) {
    const auto c = static_cast<std::size_t>(cls);
    per_class_per_bag[from][c] -= 1;
    per_bag[from] -= 1;
    per_class_per_bag[to][c] += 1;
    per_bag[to] += 1;
  }
  std::size_t max_class() const {
    double m = 0;
    std::size_t idx = 0;
    for (std::size_t i = 0; i < per_class.size(); ++i)
      if (gr(per_class[i], m)) {
        m = per_class[i];
        idx = i;
      }
    return idx;
  }
  std::size_t max_class(std::size_t bag) const {
    double m = 0;
    std::size_t idx = 0;
    for (std::size_t i = 0; i < per_class.size(); ++i)
      if (gr(per_class_per_bag[bag][i], m)) {
        m = per_class_per_bag[bag][i];
        idx = i;
      }
    return idx;
  }
  std::size_t max_bag() const {
    double m = 0;
    std::size_t idx = 0;
    for (std::size_t i = 0; i < per_bag.size(); ++i)
      if (gr(per_bag[i], m)) {
        m = per_bag[i];
        idx = i;
      }
    return idx;
  }
  double num_incorrect() const { return total - per_class[max_class()]; }
  double num_incorrect(std::size_t bag) const { return per_bag[bag] - per_class_per_bag[bag][max_class(bag)]; }
  /// All bags merged into one (Weka's Distribution(Distribution) copy used by NoSplit).
  Distribution merged() const {
    Distribution d(1, per_class.size());
    d.per_class_per_bag[0] = per_class;
    d.per_bag[0] = total;
    d.per_class = per_class;
    d.total = total;
    return d;
  }
};

inline double log_func(double num) { return num < 1e-6 ? 0 : num * std::log(num) / std::log(2.0); }

inline double old_ent(const Distribution& d) {
  double v = 0;
  for (double c : d.per_class) v += log_func(c);
  return log_func(d.total) - v;
}
inline double new_ent(const Distribution& d) {
  double v = 0;
  for (std::size_t i = 0; i < d.per_bag.size(); ++i) {
    for (double c : d.per_class_per_bag[i]) v += log_func(c);
    v -= log_func(d.per_bag[i]);
  }
  return -v;
}
inline double split_ent(const Distribution& d, double total_inst) {
  double v = 0;
  const double unknown = total_inst - d.total;
  if (gr(d.total, 0)) {
    for (double b : d.per_bag) v -= log_func(b);
    v -= log_func(unknown);
    v += log_func(total_inst);
  }
  return v;
}
inline double info_gain_crit(const Distribution& d, double total_inst, double oldent) {
  const double unknown_rate = (total_inst - d.total) / total_inst;
  double num = (1 - unknown_rate) * (oldent - new_ent(d));
  if (eq(num, 0)) return 0;
  return num / d.total;
}
inline double gain_ratio_crit(const Distribution& d, double total_inst, double numerator) {
  double den = split_ent(d, total_inst);
  if (eq(den, 0)) return 0;
  den = den / total_inst;
  return numerator / den;
}

// ------------------------------------------------------------------------------------------------ model
struct Options {
  double confidence = 0.25;     ///< -C
  double min_objects = 2;       ///< -M
  bool subtree_raising = true;  ///< not -S
  bool prune = true;            ///< not -U
};

/// A split (C45Split on a numeric attribute) or, with att < 0, no split (NoSplit).
struct Split {
  int att = -1;
  double point = 0;
  double info_gain = 0, gain_ratio = 0;
  std::size_t num_subsets = 0;
};

struct Node {
  bool leaf = true, empty = false;
  Split split;
  Distribution dist{1, 1};  ///< the local model's distribution (2 bags for a split, 1 for a leaf)
  Rows train;               ///< m_train: kept for subtree raising
  std::vector<std::unique_ptr<Node>> sons;
};

class J48 {
 public:
  J48(Data data, Options opt) : data_(std::move(data)), opt_(opt) {
    Rows all(data_.rows());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    root_ = build(all);
    collapse(*root_);
    if (opt_.prune) prune(*root_);
  }

  const Node& root() const { return *root_; }
  const Data& data() const { return data_; }

  /// Weka's distributionForInstance for row values v (no missing values).
  std::vector<double> distribution(const double* v) const {
    const Node* n = root_.get();
    const Node* parent = nullptr;
    std::size_t bag = 0;
    while (!n->leaf) {
      bag = which_subset(n->split, v);
      parent = n;
      n = n->sons[bag].get();
    }
    std::vector<double> p(data_.num_classes, 0.0);
    if (n->empty && parent != nullptr) return bag_prob(parent->dist, bag);
    if (!eq(n->dist.total, 0))
      for (std::size_t c = 0; c < p.size(); ++c) p[c] = n->dist.per_class[c] / n->dist.total;
    return p;
  }
  /// classifyInstance: the first maximum of distribution() (Weka's Utils.maxIndex).
  std::size_t classify(const double* v) const {
    const auto p = distribution(v);
    std::size_t best = 0;
    for (std::size_t c = 1; c < p.size(); ++c)
      if (p[c] > p[best]) best = c;
    return best;
  }

  std::size_t num_leaves() const { return count(*root_, true); }
  std::size_t num_nodes() const { return count(*root_, false); }
  /// Decision nodes on the longest root-leaf path (a single leaf has depth 0).
  std::size_t depth() const { return depth_of(*root_); }

  /// The tree as Weka 3.6 prints it (`J48 pruned tree` block), for golden comparisons with Weka itself.
  std::string to_weka_string() const {
    std::string s = opt_.prune ? "J48 pruned tree\n------------------\n" : "J48 unpruned tree\n------------------\n";
    if (root_->leaf) {
      s += ": " + label(*root_, root_->dist, 0);
    } else {
      dump(*root_, 0, s);
    }
    s += "\n\nNumber of Leaves  : \t" + std::to_string(num_leaves()) + "\n";
    s += "\nSize of the tree : \t" + std::to_string(num_nodes()) + "\n";
    return s;
  }

  static std::size_t which_subset(const Split& s, const double* v) {
    return sm_or_eq(v[static_cast<std::size_t>(s.att)], s.point) ? 0 : 1;
  }

  /// Weka's Distribution.prob(class, bag): the bag's distribution, or the whole one for an empty bag.
  static std::vector<double> bag_prob(const Distribution& d, std::size_t bag) {
    std::vector<double> p(d.per_class.size(), 0.0);
    for (std::size_t c = 0; c < p.size(); ++c) {
      if (gr(d.per_bag[bag], 0)) {
        p[c] = d.per_class_per_bag[bag][c] / d.per_bag[bag];
      } else if (!eq(d.total, 0)) {
        p[c] = d.per_class[c] / d.total;
      }
    }
    return p;
  }

 private:
  Distribution dist_of(const Rows& rows) const {
    Distribution d(1, data_.num_classes);
    for (auto r : rows) d.add(0, data_.y[r]);
    return d;
  }
  Distribution dist_of(const Rows& rows, const Split& s) const {
    Distribution d(2, data_.num_classes);
    for (auto r : rows) d.add(which_subset(s, &data_.x[r * data_.num_features]), data_.y[r]);
    return d;
  }

  /// C45Split.buildClassifier for a numeric attribute (handleNumericAttribute), on rows sorted by it.
  Split numeric_split(Rows& rows, std::size_t att, double sum_of_weights, Distribution& best_dist) const {
    Split s;
    s.att = static_cast<int>(att);
    auto value = [&](std::size_t i) { return data_.at(rows[i], att); };
    std::stable_sort(rows.begin(), rows.end(),
                     [&](std::size_t a, std::size_t b) { return data_.at(a, att) < data_.at(b, att); });
    Distribution d(2, data_.num_classes);
    for (auto r : rows) d.add(1, data_.y[r]);
    const std::size_t first_miss = rows.size();
    double min_split = 0.1 * d.total / static_cast<double>(data_.num_classes);
    if (sm_or_eq(min_split, opt_.min_objects)) {
      min_split = opt_.min_objects;
    } else if (gr(min_split, 25)) {
      min_split = 25;
    }
    if (sm(static_cast<double>(first_miss), 2 * min_split)) return s;
    const double default_ent = old_ent(d);
    std::size_t next = 1, last = 0, index = 0;
    long split_index = -1;
    double info_gain = 0;
    while (next < first_miss) {
      if (value(next - 1) + 1e-5 < value(next)) {
        for (std::size_t k = last; k < next; ++k) d.shift(1, 0, data_.y[rows[k]]);
        if (gr_or_eq(d.per_bag[0], min_split) && gr_or_eq(d.per_bag[1], min_split)) {
          const double g = info_gain_crit(d, sum_of_weights, default_ent);
          if (gr(g, info_gain)) {
            info_gain = g;
            split_index = static_cast<long>(next) - 1;
          }
          ++index;
        }
        last = next;
      }
      ++next;
    }
    if (index == 0) return s;
    info_gain = info_gain - std::log(static_cast<double>(index)) / std::log(2.0) / sum_of_weights;
    if (sm_or_eq(info_gain, 0)) return s;
    const auto si = static_cast<std::size_t>(split_index);
    s.num_subsets = 2;
    s.info_gain = info_gain;
    s.point = (value(si + 1) + value(si)) / 2;
    if (s.point == value(si + 1)) s.point = value(si);
    Distribution bd(2, data_.num_classes);
    for (std::size_t k = 0; k < rows.size(); ++k) bd.add(k <= si ? 0 : 1, data_.y[rows[k]]);
    s.gain_ratio = gain_ratio_crit(bd, sum_of_weights, info_gain);
    best_dist = bd;
    return s;
  }

  /// C45ModelSelection.selectModel. Returns a split with num_subsets == 0 for "no split".
  Split select_model(Rows& rows, Distribution& dist) const {
    const Distribution check = dist_of(rows);
    dist = check;
    if (sm(check.total, 2 * opt_.min_objects) || eq(check.total, check.per_class[check.max_class()])) return {};
    const double sum_of_weights = check.total;
    std::vector<Split> models(data_.num_features);
    std::vector<Distribution> dists(data_.num_features, Distribution(2, data_.num_classes));
    double average_info_gain = 0;
    std::size_t valid = 0;
    for (std::size_t a = 0; a < data_.num_features; ++a) {
      models[a] = numeric_split(rows, a, sum_of_weights, dists[a]);
      if (models[a].num_subsets > 0) {
        average_info_gain += models[a].info_gain;
        ++valid;
      }
    }
    if (valid == 0) return {};
    average_info_gain /= static_cast<double>(valid);
    double min_result = 0;
    long best = -1;
    for (std::size_t a = 0; a < data_.num_features; ++a) {
      if (models[a].num_subsets > 0 && models[a].info_gain >= average_info_gain - 1e-3 &&
          gr(models[a].gain_ratio, min_result)) {
        best = static_cast<long>(a);
        min_result = models[a].gain_ratio;
      }
    }
    if (eq(min_result, 0)) return {};
    Split s = models[static_cast<std::size_t>(best)];
    dist = dists[static_cast<std::size_t>(best)];
    // setSplitPoint: the largest value in the whole training set <= the midpoint.
    double new_point = -1.7976931348623157e308;
    for (std::size_t r = 0; r < data_.rows(); ++r) {
      const double v = data_.at(r, static_cast<std::size_t>(s.att));
      if (gr(v, new_point) && sm_or_eq(v, s.point)) new_point = v;
    }
    s.point = new_point;
    return s;
  }

  std::unique_ptr<Node> build(Rows rows) const {
    auto n = std::make_unique<Node>();
    Distribution dist(1, data_.num_classes);
    Split s = select_model(rows, dist);
    n->train = rows;
    if (s.num_subsets > 1) {
      n->leaf = false;
      n->split = s;
      n->dist = dist;
      Rows parts[2];
      for (auto r : rows) parts[which_subset(s, &data_.x[r * data_.num_features])].push_back(r);
      for (auto& p : parts) n->sons.push_back(build(std::move(p)));
    } else {
      n->leaf = true;
      n->dist = dist;
      n->empty = eq(dist.total, 0);
    }
    return n;
  }

  static double training_errors(const Node& n) {
    if (n.leaf) return n.dist.num_incorrect();
    double e = 0;
    for (const auto& s : n.sons) e += training_errors(*s);
    return e;
  }

  void make_leaf(Node& n) const {
    n.sons.clear();
    n.leaf = true;
    n.dist = n.dist.merged();
    n.split = Split{};
  }

  void collapse(Node& n) const {
    if (n.leaf) return;
    const double subtree = training_errors(n);
    const double tree = n.dist.num_incorrect();
    if (subtree >= tree - 1e-3) {
      make_leaf(n);
    } else {
      for (auto& s : n.sons) collapse(*s);
    }
  }

  double estimated_errors_for_distribution(const Distribution& d) const {
    if (eq(d.total, 0)) return 0;
    return d.num_incorrect() + add_errs(d.total, d.num_incorrect(), opt_.confidence);
  }
  double estimated_errors(const Node& n) const {
    if (n.leaf) return estimated_errors_for_distribution(n.dist);
    double e = 0;
    for (const auto& s : n.sons) e += estimated_errors(*s);
    return e;
  }
  double estimated_errors_for_branch(const Node& n, const Rows& rows) const {
    if (n.leaf) return estimated_errors_for_distribution(dist_of(rows));
    Rows parts[2];
    for (auto r : rows) parts[which_subset(n.split, &data_.x[r * data_.num_features])].push_back(r);
    double e = 0;
    for (std::size_t i = 0; i < n.sons.size(); ++i) e += estimated_errors_for_branch(*n.sons[i], parts[i]);
    return e;
  }
  void new_distribution(Node& n, const Rows& rows) const {
    n.train = rows;
    if (n.leaf) {
      n.dist = dist_of(rows);
      if (!eq(static_cast<double>(rows.size()), 0)) n.empty = false;  // Weka never sets it back to true here
      return;
    }
    n.dist = dist_of(rows, n.split);
    Rows parts[2];
    for (auto r : rows) parts[which_subset(n.split, &data_.x[r * data_.num_features])].push_back(r);
    for (std::size_t i = 0; i < n.sons.size(); ++i) new_distribution(*n.sons[i], parts[i]);
  }

  void prune(Node& n) const {
    if (n.leaf) return;
    for (auto& s : n.sons) prune(*s);
    const std::size_t largest = n.dist.max_bag();
    const double errors_largest = opt_.subtree_raising ? estimated_errors_for_branch(*n.sons[largest], n.train)
                                                       : 1.7976931348623157e308;
    const double errors_leaf = estimated_errors_for_distribution(n.dist);
    const double errors_tree = estimated_errors(n);
    if (sm_or_eq(errors_leaf, errors_tree + 0.1) && sm_or_eq(errors_leaf, errors_largest + 0.1)) {
      make_leaf(n);
      return;
    }
    if (sm_or_eq(errors_largest, errors_tree + 0.1)) {
      std::unique_ptr<Node> big = std::move(n.sons[largest]);
      n.sons = std::move(big->sons);
      n.split = big->split;
      n.leaf = big->leaf;
      n.dist = big->dist;
      const Rows rows = n.train;
      new_distribution(n, rows);
      prune(n);
    }
  }

  static std::size_t count(const Node& n, bool leaves_only) {
    if (n.leaf) return 1;
    std::size_t c = leaves_only ? 0 : 1;
    for (const auto& s : n.sons) c += count(*s, leaves_only);
    return c;
  }
  static std::size_t depth_of(const Node& n) {
    if (n.leaf) return 0;
    std::size_t d = 0;
    for (const auto& s : n.sons) d = std::max(d, depth_of(*s));
    return d + 1;
  }

  /// Weka's Utils.doubleToString(v, 6) for split points, roundDouble(v, 2) for counts.
  static std::string weka_number(double v, int decimals) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", decimals, v);
    std::string s = b;
    if (s.find('.') != std::string::npos) {
      while (s.back() == '0') s.pop_back();
      if (s.back() == '.') s.pop_back();
    }
    return s;
  }
  static std::string weka_count(double v) {
    std::string s = weka_number(v, 2);
    if (s.find('.') == std::string::npos) s += ".0";  // Java's Double.toString of a whole number
    return s;
  }
  std::string class_name(std::size_t c) const {
    return c < data_.class_names.size() ? data_.class_names[c] : std::to_string(c);
  }
  std::string label(const Node&, const Distribution& d, std::size_t bag) const {
    std::string s = class_name(d.max_class(bag)) + " (" + weka_count(d.per_bag[bag]);
    if (gr(d.num_incorrect(bag), 0)) s += "/" + weka_count(d.num_incorrect(bag));
    return s + ")";
  }
  void dump(const Node& n, std::size_t depth, std::string& s) const {
    for (std::size_t i = 0; i < n.sons.size(); ++i) {
      s += "\n";
      for (std::size_t j = 0; j < depth; ++j) s += "|   ";
      s += data_.feature_names[static_cast<std::size_t>(n.split.att)];
      s += (i == 0 ? " <= " : " > ") + weka_number(n.split.point, 6);
      if (n.sons[i]->leaf) {
        s += ": " + label(n, n.dist, i);
      } else {
        dump(*n.sons[i], depth + 1, s);
      }
    }
  }

  Data data_;  ///< owned: callers may pass a temporary
  Options opt_;
  std::unique_ptr<Node> root_;
};

}  // namespace chat_train::j48
