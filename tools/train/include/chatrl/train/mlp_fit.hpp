// SPDX-License-Identifier: MIT
// mlp_fit.hpp: `chat-train fit --model mlp` (NNHAT, CHAT section 3): NF -> 50 ReLU -> 50 ReLU -> NA softmax
// trained in double (inputs standardised; He-uniform initialisation from java.util.Random(seed); Adam, lr
// 0.005, batch 32, L2 1e-4, cross-entropy; the paper gives no training settings), then post-training int8
// quantisation calibrated on the training rows, the TFLite/CMSIS-NN way (chatrl/confidence/mlp.hpp). The
// int8 answers the report states come from the core kernels themselves. Host-only.
#pragma once

#include "chatrl/train/em.hpp"
#include "chatrl/train/fit_common.hpp"

#include <chatrl/confidence/mlp.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace chat_train {

struct MlpFitOptions {
  std::size_t hidden1 = 50, hidden2 = 50;
  int epochs = 300;
  double learning_rate = 0.005, l2 = 1e-4;
  std::size_t batch = 32;
  std::int32_t seed = 1;
};

struct DenseNet {
  std::size_t n0 = 0, n1 = 0, n2 = 0, n3 = 0;
  std::vector<double> mean, sd;                   ///< input standardisation
  std::vector<double> w1, b1, w2, b2, w3, b3;     ///< row-major [out][in]
  /// Forward pass on a raw feature vector; fills the activations and the softmax.
  void forward(const double* x, std::vector<double>& u, std::vector<double>& h1, std::vector<double>& h2,
               std::vector<double>& z, std::vector<double>& p) const {
    u.resize(n0);
    h1.assign(n1, 0.0);
    h2.assign(n2, 0.0);
    z.assign(n3, 0.0);
    p.assign(n3, 0.0);
    for (std::size_t j = 0; j < n0; ++j) u[j] = (x[j] - mean[j]) / sd[j];
    for (std::size_t o = 0; o < n1; ++o) {
      double a = b1[o];
      for (std::size_t i = 0; i < n0; ++i) a += w1[o * n0 + i] * u[i];
      h1[o] = a > 0 ? a : 0;
    }
    for (std::size_t o = 0; o < n2; ++o) {
      double a = b2[o];
      for (std::size_t i = 0; i < n1; ++i) a += w2[o * n1 + i] * h1[i];
      h2[o] = a > 0 ? a : 0;
    }
    double mx = -1e300;
    for (std::size_t o = 0; o < n3; ++o) {
      double a = b3[o];
      for (std::size_t i = 0; i < n2; ++i) a += w3[o * n2 + i] * h2[i];
      z[o] = a;
      mx = std::max(mx, a);
    }
    double s = 0;
    for (std::size_t o = 0; o < n3; ++o) s += (p[o] = std::exp(z[o] - mx));
    for (auto& v : p) v /= s;
  }
};

inline DenseNet train_mlp(const Demo& d, const MlpFitOptions& o) {
  DenseNet net;
  net.n0 = d.num_features();
  net.n1 = o.hidden1;
  net.n2 = o.hidden2;
  net.n3 = d.num_actions;
  const std::size_t n = d.rows();
  net.mean.assign(net.n0, 0.0);
  net.sd.assign(net.n0, 0.0);
  for (std::size_t j = 0; j < net.n0; ++j) {
    for (std::size_t r = 0; r < n; ++r) net.mean[j] += d.at(r, j);
    net.mean[j] /= static_cast<double>(n);
    for (std::size_t r = 0; r < n; ++r) net.sd[j] += (d.at(r, j) - net.mean[j]) * (d.at(r, j) - net.mean[j]);
    net.sd[j] = std::sqrt(net.sd[j] / static_cast<double>(n));
    if (!(net.sd[j] > 1e-9)) net.sd[j] = 1;  // a constant feature carries nothing; keep the scale finite
  }
  em::JavaRandom rng(o.seed);
  auto init = [&](std::vector<double>& w, std::size_t fan_in, std::size_t count) {
    const double lim = std::sqrt(6.0 / static_cast<double>(fan_in));
    w.resize(count);
    for (auto& v : w) v = (2 * rng.next_double() - 1) * lim;
  };
  init(net.w1, net.n0, net.n1 * net.n0);
  init(net.w2, net.n1, net.n2 * net.n1);
  init(net.w3, net.n2, net.n3 * net.n2);
  net.b1.assign(net.n1, 0.0);
  net.b2.assign(net.n2, 0.0);
  net.b3.assign(net.n3, 0.0);
  std::vector<std::vector<double>*> params = {&net.w1, &net.b1, &net.w2, &net.b2, &net.w3, &net.b3};
  std::vector<std::vector<double>> grad(params.size()), m1(params.size()), m2(params.size());
  for (std::size_t k = 0; k < params.size(); ++k) {
    grad[k].assign(params[k]->size(), 0.0);
    m1[k].assign(params[k]->size(), 0.0);
    m2[k].assign(params[k]->size(), 0.0);
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::vector<double> u, h1, h2, z, p, d3, d2, d1;
  long step = 0;
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    em::randomize(order, rng);
    for (std::size_t start = 0; start < n; start += o.batch) {
      const std::size_t end = std::min(n, start + o.batch);
      for (auto& g : grad) std::fill(g.begin(), g.end(), 0.0);
      for (std::size_t bi = start; bi < end; ++bi) {
        const std::size_t r = order[bi];
        net.forward(d.row(r), u, h1, h2, z, p);
        d3 = p;
        d3[static_cast<std::size_t>(d.action[r])] -= 1;
        d2.assign(net.n2, 0.0);
        for (std::size_t oo = 0; oo < net.n3; ++oo) {
          grad[5][oo] += d3[oo];
          for (std::size_t i = 0; i < net.n2; ++i) {
            grad[4][oo * net.n2 + i] += d3[oo] * h2[i];
            d2[i] += d3[oo] * net.w3[oo * net.n2 + i];
          }
        }
        d1.assign(net.n1, 0.0);
        for (std::size_t oo = 0; oo < net.n2; ++oo) {
          if (h2[oo] <= 0) continue;
          grad[3][oo] += d2[oo];
          for (std::size_t i = 0; i < net.n1; ++i) {
            grad[2][oo * net.n1 + i] += d2[oo] * h1[i];
            d1[i] += d2[oo] * net.w2[oo * net.n1 + i];
          }
        }
        for (std::size_t oo = 0; oo < net.n1; ++oo) {
          if (h1[oo] <= 0) continue;
          grad[1][oo] += d1[oo];
          for (std::size_t i = 0; i < net.n0; ++i) grad[0][oo * net.n0 + i] += d1[oo] * u[i];
        }
      }
      ++step;
      const double bsz = static_cast<double>(end - start);
      const double c1 = 1 - std::pow(0.9, static_cast<double>(step)), c2 = 1 - std::pow(0.999, static_cast<double>(step));
      for (std::size_t k = 0; k < params.size(); ++k) {
        auto& w = *params[k];
        const bool weights = k % 2 == 0;
        for (std::size_t i = 0; i < w.size(); ++i) {
          const double g = grad[k][i] / bsz + (weights ? o.l2 * w[i] : 0);
          m1[k][i] = 0.9 * m1[k][i] + 0.1 * g;
          m2[k][i] = 0.999 * m2[k][i] + 0.001 * g * g;
          w[i] -= o.learning_rate * (m1[k][i] / c1) / (std::sqrt(m2[k][i] / c2) + 1e-8);
        }
      }
    }
  }
  return net;
}

/// A real multiplier as TFLite's Q31 multiplier and shift.
inline chatrl::confidence::Requant encode_multiplier(double m) {
  int e = 0;
  const double f = std::frexp(m, &e);  // m = f 2^e, f in [0.5, 1)
  auto q = static_cast<std::int64_t>(std::llround(f * 2147483648.0));
  if (q == (std::int64_t{1} << 31)) {
    q >>= 1;
    ++e;
  }
  std::int32_t shift = -e;
  if (31 + shift < 1 || 31 + shift > 62) throw Error("an MLP rescale factor " + comment_number(m) + " is out of range");
  return {static_cast<std::int32_t>(q), shift};
}

struct MlpQuantised {
  std::vector<std::int32_t> offset;
  std::vector<chatrl::confidence::Requant> in_scale;
  std::vector<std::int8_t> w1, w2, w3;
  std::vector<std::int32_t> b1, b2, b3;
  chatrl::confidence::Requant r1{}, r2{}, logit_scale{};
  std::int32_t zp1 = -128, zp2 = -128;
  double s_in = 0, s1 = 0, s2 = 0, s3 = 0;  ///< s3: the output accumulators' scale s2 * s_w3

  std::vector<std::int32_t> b1f, b2f, b3f;  ///< biases with the input zero point folded in (as the device's Mlp)

  /// The device's answer (core kernels) for raw Q16.16 inputs.
  void predict(const DenseNet& net, const std::int32_t* xr, std::size_t& action, std::int32_t& conf) const {
    using namespace chatrl::confidence::detail;
    std::vector<std::int8_t> in(net.n0), h1(net.n1), h2(net.n2);
    std::vector<std::int32_t> out(net.n3);
    for (std::size_t j = 0; j < net.n0; ++j) in[j] = clamp_i8(requantize(std::int64_t{xr[j]} - offset[j], in_scale[j]), -128);
    fully_connected_s8(in.data(), net.n0, w1.data(), b1f.data(), net.n1, int8_output(r1, zp1, zp1), h1.data());
    fully_connected_s8(h1.data(), net.n1, w2.data(), b2f.data(), net.n2, int8_output(r2, zp2, zp2), h2.data());
    fully_connected_s32(h2.data(), net.n2, w3.data(), b3f.data(), net.n3, out.data());
    softmax_max_s32(out.data(), net.n3, logit_scale, action, conf);
  }
};

inline MlpQuantised quantise_mlp(const DenseNet& net, const FitData& f) {
  const Demo& d = f.demo;
  MlpQuantised q;
  std::vector<double> u, h1, h2, z, p;
  double umax = 0, h1max = 0, h2max = 0;
  for (std::size_t r = 0; r < d.rows(); ++r) {
    net.forward(d.row(r), u, h1, h2, z, p);
    for (double v : u) umax = std::max(umax, std::fabs(v));
    for (double v : h1) h1max = std::max(h1max, v);
    for (double v : h2) h2max = std::max(h2max, v);
  }
  q.s_in = std::max(umax, 1e-6) / 127;
  q.s1 = std::max(h1max, 1e-6) / 255;
  q.s2 = std::max(h2max, 1e-6) / 255;
  for (std::size_t j = 0; j < net.n0; ++j) {
    std::int32_t raw = 0;
    to_q16(net.mean[j], raw);
    q.offset.push_back(raw);
    q.in_scale.push_back(encode_multiplier(1 / (net.sd[j] * q.s_in * 65536)));
  }
  auto weights = [](const std::vector<double>& w, std::vector<std::int8_t>& out) {
    double mx = 1e-12;
    for (double v : w) mx = std::max(mx, std::fabs(v));
    const double s = mx / 127;
    for (double v : w) out.push_back(static_cast<std::int8_t>(std::max(-127.0, std::min(127.0, std::nearbyint(v / s)))));
    return s;
  };
  auto biases = [](const std::vector<double>& b, double scale, std::size_t n_in, std::vector<std::int32_t>& out) {
    const double lim =
        static_cast<double>(std::min<std::int64_t>(1000000000, chatrl::confidence::detail::mlp_bias_limit(n_in)));
    for (double v : b) {
      const double r = std::nearbyint(v / scale);
      if (std::fabs(r) > lim) throw Error("an MLP bias does not fit int32 at its scale");
      out.push_back(static_cast<std::int32_t>(r));
    }
  };
  const double sw1 = weights(net.w1, q.w1), sw2 = weights(net.w2, q.w2), sw3 = weights(net.w3, q.w3);
  biases(net.b1, q.s_in * sw1, net.n0, q.b1);
  biases(net.b2, q.s1 * sw2, net.n1, q.b2);
  biases(net.b3, q.s2 * sw3, net.n2, q.b3);
  auto fold = [](const std::vector<std::int8_t>& w, const std::vector<std::int32_t>& b, std::size_t n_in,
                 std::int32_t zp_in, std::vector<std::int32_t>& out) {
    out.assign(b.size(), 0);
    chatrl::confidence::detail::fold_bias(w.data(), b.data(), n_in, b.size(), zp_in, out.data());
  };
  fold(q.w1, q.b1, net.n0, 0, q.b1f);
  fold(q.w2, q.b2, net.n1, q.zp1, q.b2f);
  fold(q.w3, q.b3, net.n2, q.zp2, q.b3f);
  q.r1 = encode_multiplier(q.s_in * sw1 / q.s1);
  q.r2 = encode_multiplier(q.s1 * sw2 / q.s2);
  q.s3 = q.s2 * sw3;
  q.logit_scale = encode_multiplier(q.s3 * 65536);
  return q;
}

struct MlpFitResult {
  std::string header;
  double agreement = 0, max_probability_error = 0, mean_probability_error = 0, training_accuracy = 0;
  std::size_t rows = 0;
};

inline MlpFitResult fit_mlp(const FitData& f, const MlpFitOptions& o, const HeaderContext& h, std::size_t max_checks) {
  const Demo& d = f.demo;
  require_two_classes(d, d.action, "action");
  const DenseNet net = train_mlp(d, o);
  const MlpQuantised q = quantise_mlp(net, f);
  MlpFitResult res;
  const std::size_t n = d.rows(), nf = d.num_features();
  res.rows = n;
  std::vector<std::size_t> act(n);
  std::vector<double> conf(n);
  std::vector<double> u, h1, h2, z, p;
  std::size_t agree = 0, correct = 0;
  double err_sum = 0;
  for (std::size_t r = 0; r < n; ++r) {
    net.forward(d.row(r), u, h1, h2, z, p);
    std::size_t best = 0;
    for (std::size_t c = 1; c < p.size(); ++c)
      if (p[c] > p[best]) best = c;
    act[r] = best;
    conf[r] = p[best];
    if (static_cast<int>(best) == d.action[r]) ++correct;
    std::size_t qa = 0;
    std::int32_t qc = 0;
    q.predict(net, &f.raw[r * nf], qa, qc);
    if (qa == best) ++agree;
    const double e = std::fabs(qc / 1073741824.0 - p[qa]);
    res.max_probability_error = std::max(res.max_probability_error, e);
    err_sum += e;
  }
  res.agreement = static_cast<double>(agree) / static_cast<double>(n);
  res.training_accuracy = static_cast<double>(correct) / static_cast<double>(n);
  res.mean_probability_error = err_sum / static_cast<double>(n);

  auto req = [](const chatrl::confidence::Requant& r) {
    return "{" + std::to_string(r.multiplier) + ", " + std::to_string(r.shift) + "}";
  };
  auto ints = [](const auto& v, std::size_t per_line) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i)
      s += (i % per_line == 0 ? "\n        " : " ") + std::to_string(static_cast<long long>(v[i])) + ",";
    return s;
  };
  std::string summary = "// MLP (NNHAT): " + std::to_string(nf) + "-" + std::to_string(o.hidden1) + "-" +
                        std::to_string(o.hidden2) + "-" + std::to_string(d.num_actions) +
                        " ReLU/softmax, Adam lr " + comment_number(o.learning_rate) + ", " + std::to_string(o.epochs) +
                        " epochs, batch " + std::to_string(o.batch) + ", seed " + std::to_string(o.seed) +
                        "; training accuracy " + comment_number(100 * res.training_accuracy) + " %.\n" +
                        "// int8 vs double on all " + std::to_string(n) + " rows: argmax agreement " +
                        comment_number(100 * res.agreement) + " %, max |probability error| " +
                        comment_number(res.max_probability_error) + " (mean " +
                        comment_number(res.mean_probability_error) + ").\n// Scales: input " +
                        comment_number(q.s_in) + ", hidden1 " + comment_number(q.s1) + ", hidden2 " +
                        comment_number(q.s2) + ", logits " + comment_number(q.s3) + ".\n";
  std::string s = header_preamble(h, d, "confidence/mlp.hpp", summary);
  s += "inline constexpr std::size_t HIDDEN1 = " + std::to_string(o.hidden1) + ", HIDDEN2 = " +
       std::to_string(o.hidden2) + ";\n";
  s += "inline constexpr confidence::MlpParams<NUM_FEATURES, HIDDEN1, HIDDEN2, NUM_ACTIONS> params = {\n";
  s += "    {{" + ints(q.offset, 16) + "\n    }},  // input offset (feature mean), raw Q16.16\n    {{";
  for (std::size_t j = 0; j < q.in_scale.size(); ++j) s += (j ? ", " : "") + req(q.in_scale[j]);
  s += "}},  // input scale per feature\n";
  s += "    {{" + ints(q.w1, 25) + "\n    }},  // w1 int8 [HIDDEN1][NUM_FEATURES]\n";
  s += "    {{" + ints(q.b1, 10) + "\n    }},  // b1 int32\n";
  s += "    " + req(q.r1) + ", " + std::to_string(q.zp1) + ",\n";
  s += "    {{" + ints(q.w2, 25) + "\n    }},  // w2 int8 [HIDDEN2][HIDDEN1]\n";
  s += "    {{" + ints(q.b2, 10) + "\n    }},  // b2\n";
  s += "    " + req(q.r2) + ", " + std::to_string(q.zp2) + ",\n";
  s += "    {{" + ints(q.w3, 25) + "\n    }},  // w3 int8 [NUM_ACTIONS][HIDDEN2]\n";
  s += "    {{" + ints(q.b3, 10) + "\n    }},  // b3\n";
  s += "    " + req(q.logit_scale) + ",  // output accumulator difference -> logit difference, raw Q16.16\n};\n";
  s += "static_assert(params.zp1 == -128 && params.zp2 == -128, \"ReLU outputs use zero point -128 (TFLite)\");\n";
  s += "static_assert(confidence::validate_mlp(params) == ModelStatus::ok,\n"
       "              \"Q31 multipliers in [2^30, 2^31), shifts in range (confidence::validate_mlp)\");\n";
  s += "inline constexpr confidence::Mlp<ModelConfidence, NUM_FEATURES, HIDDEN1, HIDDEN2, NUM_ACTIONS> model{params};\n\n";
  const auto rows = check_rows(n, max_checks);
  std::vector<std::size_t> actions;
  std::vector<double> confs;
  for (auto r : rows) {
    actions.push_back(act[r]);
    confs.push_back(conf[r]);
  }
  s += header_checks(f, rows, actions, confs);
  s += header_close(h.name);
  res.header = s;
  return res;
}

}  // namespace chat_train
