// SPDX-License-Identifier: MIT
// svg.hpp: self-contained SVG line plots for chat-bench (host only): axes with ticks and units, a title,
// a legend, one polyline per series and an optional shaded band (e.g. the 95 % CI over trials). The output
// opens in any browser with no other tool; the same inputs give the same bytes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace chatrl::bench {

struct Series {
  std::string name;
  std::vector<double> x, y;
  std::vector<double> lo, hi;  // empty, or one per point: the band
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
};

namespace detail {
inline std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
inline std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}
/// A "nice" tick step (1, 2 or 5 x 10^k) giving about n ticks over span.
inline double nice_step(double span, int n) {
  if (!(span > 0)) return 1;
  const double raw = span / n, p = std::pow(10.0, std::floor(std::log10(raw))), m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}
}  // namespace detail

inline std::string render_svg(const Plot& plot) {
  const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  const double W = 720, H = 440, L = 70, R = 180, T = 40, B = 55;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, i < s.lo.size() && std::isfinite(s.lo[i]) ? s.lo[i] : s.y[i]);
      y1 = std::max(y1, i < s.hi.size() && std::isfinite(s.hi[i]) ? s.hi[i] : s.y[i]);
    }
  }
  if (!(x0 <= x1)) x0 = 0, x1 = 1;
  if (!(y0 <= y1)) y0 = 0, y1 = 1;
  if (x0 == x1) x1 = x0 + 1;
  if (y0 == y1) y1 = y0 + 1;
  const double ys = detail::nice_step(y1 - y0, 6), xs = detail::nice_step(x1 - x0, 8);
  y0 = std::floor(y0 / ys) * ys;
  y1 = std::ceil(y1 / ys) * ys;
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto py = [&](double y) { return H - B - (y - y0) / (y1 - y0) * (H - T - B); };
  std::string o = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + detail::fmt(W) + "\" height=\"" +
                  detail::fmt(H) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o += "<text x=\"" + detail::fmt(W / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" +
       detail::esc(plot.title) + "</text>\n";
  for (double y = y0; y <= y1 + ys / 2; y += ys) {
    o += "<line x1=\"" + detail::fmt(L) + "\" x2=\"" + detail::fmt(W - R) + "\" y1=\"" + detail::fmt(py(y)) +
         "\" y2=\"" + detail::fmt(py(y)) + "\" stroke=\"#ddd\"/>\n";
    o += "<text x=\"" + detail::fmt(L - 6) + "\" y=\"" + detail::fmt(py(y) + 4) + "\" text-anchor=\"end\">" +
         detail::fmt(y) + "</text>\n";
  }
  for (double x = std::ceil(x0 / xs) * xs; x <= x1 + xs / 1e6; x += xs) {
    o += "<line x1=\"" + detail::fmt(px(x)) + "\" x2=\"" + detail::fmt(px(x)) + "\" y1=\"" + detail::fmt(H - B) +
         "\" y2=\"" + detail::fmt(H - B + 5) + "\" stroke=\"black\"/>\n";
    o += "<text x=\"" + detail::fmt(px(x)) + "\" y=\"" + detail::fmt(H - B + 18) + "\" text-anchor=\"middle\">" +
         detail::fmt(x) + "</text>\n";
  }
  o += "<rect x=\"" + detail::fmt(L) + "\" y=\"" + detail::fmt(T) + "\" width=\"" + detail::fmt(W - L - R) +
       "\" height=\"" + detail::fmt(H - T - B) + "\" fill=\"none\" stroke=\"black\"/>\n";
  o += "<text x=\"" + detail::fmt(L + (W - L - R) / 2) + "\" y=\"" + detail::fmt(H - 12) +
       "\" text-anchor=\"middle\">" + detail::esc(plot.x_label) + "</text>\n";
  o += "<text transform=\"translate(18," + detail::fmt(T + (H - T - B) / 2) +
       ") rotate(-90)\" text-anchor=\"middle\">" + detail::esc(plot.y_label) + "</text>\n";
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const auto& s = plot.series[k];
    const std::string c = colors[k % 8];
    const std::size_t n = std::min(s.x.size(), s.y.size());
    if (s.lo.size() == n && s.hi.size() == n && n > 0) {
      std::string pts;
      for (std::size_t i = 0; i < n; ++i) pts += detail::fmt(px(s.x[i])) + "," + detail::fmt(py(s.hi[i])) + " ";
      for (std::size_t i = n; i-- > 0;) pts += detail::fmt(px(s.x[i])) + "," + detail::fmt(py(s.lo[i])) + " ";
      o += "<polygon points=\"" + pts + "\" fill=\"" + c + "\" fill-opacity=\"0.15\" stroke=\"none\"/>\n";
    }
    std::string pts;
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(s.y[i])) pts += detail::fmt(px(s.x[i])) + "," + detail::fmt(py(s.y[i])) + " ";
    o += "<polyline points=\"" + pts + "\" fill=\"none\" stroke=\"" + c + "\" stroke-width=\"2\"/>\n";
    const double ly = T + 10 + 20 * static_cast<double>(k);
    o += "<line x1=\"" + detail::fmt(W - R + 12) + "\" x2=\"" + detail::fmt(W - R + 36) + "\" y1=\"" +
         detail::fmt(ly) + "\" y2=\"" + detail::fmt(ly) + "\" stroke=\"" + c + "\" stroke-width=\"2\"/>\n";
    o += "<text x=\"" + detail::fmt(W - R + 42) + "\" y=\"" + detail::fmt(ly + 4) + "\">" + detail::esc(s.name) +
         "</text>\n";
  }
  return o + "</svg>\n";
}

}  // namespace chatrl::bench
