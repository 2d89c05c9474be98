#include "core/viz/charts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace restock {
namespace {

constexpr Rgb kInk{30, 30, 30}, kGrid{225, 225, 225}, kWhite{255, 255, 255};

// A plot area inside the picture and the data range it shows.
struct Axes {
  int left, top, right, bottom;
  double x0, x1, y0, y1;
  Eigen::Vector2d At(double x, double y) const {
    return {left + (x - x0) / (x1 - x0) * (right - left), bottom - (y - y0) / (y1 - y0) * (bottom - top)};
  }
};

std::string Number(double v) {
  char s[32];
  std::snprintf(s, sizeof(s), std::fabs(v) >= 100 || v == std::floor(v) ? "%.0f" : "%.2f", v);
  return s;
}

// A round tick step giving about `count` ticks over span.
double TickStep(double span, int count) {
  const double raw = span / count, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

// Frame, grid lines with tick labels on both axes, and the axis titles.
void DrawAxes(Image& img, const Axes& a, const std::string& x_label, const std::string& y_label, bool x_ticks) {
  const double ys = TickStep(a.y1 - a.y0, 6);
  for (double y = std::ceil(a.y0 / ys) * ys; y <= a.y1 + 1e-9; y += ys) {
    const auto p = a.At(a.x0, y);
    DrawLine(img, p, a.At(a.x1, y), kGrid);
    DrawText(img, a.left - 8 - 6 * static_cast<int>(Number(y).size()), static_cast<int>(p.y()) - 4, Number(y), kInk, 1);
  }
  if (x_ticks) {
    const double xs = TickStep(a.x1 - a.x0, 10);
    for (double x = std::ceil(a.x0 / xs) * xs; x <= a.x1 + 1e-9; x += xs) {
      const auto p = a.At(x, a.y0);
      DrawLine(img, a.At(x, a.y1), p, kGrid);
      DrawText(img, static_cast<int>(p.x()) - 6, a.bottom + 6, Number(x), kInk, 1);
    }
  }
  DrawLine(img, {a.left, a.top}, {a.left, a.bottom}, kInk);
  DrawLine(img, {a.left, a.bottom}, {a.right, a.bottom}, kInk);
  DrawText(img, (a.left + a.right) / 2 - 3 * static_cast<int>(x_label.size()), a.bottom + 24, x_label, kInk, 1);
  DrawText(img, 8, a.top - 16, y_label, kInk, 1);
}

}  // namespace

Image LineChart(const std::vector<Series>& series, const std::string& title, const std::string& x_label,
                const std::string& y_label, const std::vector<VerticalMark>& marks, int width, int height) {
  Image img(width, height, kWhite);
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
  if (!(x1 > x0)) x0 = 0, x1 = std::max(1.0, x1 + 1);
  if (!(y1 > y0)) y0 -= 1, y1 += 1;
  const double pad = 0.05 * (y1 - y0);
  // The legend's column as wide as its longest name (6 px a character), the plot keeping half.
  size_t longest = 0;
  for (const auto& s : series) longest = std::max(longest, s.name.size());
  const int legend = std::min(width / 2, 50 + 6 * static_cast<int>(longest));
  const Axes a{70, 50, width - std::max(150, legend), height - 50, x0, x1, y0 - pad, y1 + pad};
  DrawText(img, a.left, 12, title, kInk, 2);
  DrawAxes(img, a, x_label, y_label, true);
  for (const auto& m : marks) {
    DrawLine(img, a.At(m.x, a.y0), a.At(m.x, a.y1), {150, 150, 150});
    DrawText(img, static_cast<int>(a.At(m.x, a.y1).x()) + 3, a.top + 2, m.label, {90, 90, 90}, 1);
  }
  for (size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    for (size_t i = 1; i < s.x.size() && i < s.y.size(); ++i)
      DrawLine(img, a.At(s.x[i - 1], s.y[i - 1]), a.At(s.x[i], s.y[i]), s.colour, 2);
    const int ly = a.top + 16 * static_cast<int>(k);
    DrawLine(img, {a.right + 12.0, ly + 4.0}, {a.right + 32.0, ly + 4.0}, s.colour, 3);
    DrawText(img, a.right + 38, ly, s.name, kInk, 1);
  }
  return img;
}

Image BarChart(const std::vector<std::string>& labels, const std::vector<double>& values, const std::string& title,
               const std::string& y_label, double y_max, int width, int height) {
  Image img(width, height, kWhite);
  const Axes a{70, 50, width - 20, height - 60, 0, 1, 0, y_max > 0 ? y_max : 1};
  DrawText(img, a.left, 12, title, kInk, 2);
  DrawAxes(img, a, "", y_label, false);
  const int n = static_cast<int>(std::min(labels.size(), values.size()));
  const double slot = double(a.right - a.left) / std::max(1, n);
  for (int i = 0; i < n; ++i) {
    const double v = std::clamp(values[i], a.y0, a.y1);
    const int u0 = static_cast<int>(a.left + slot * (i + 0.15)), u1 = static_cast<int>(a.left + slot * (i + 0.85));
    const int top = static_cast<int>(a.At(0, v).y());
    for (int v2 = top; v2 < a.bottom; ++v2)
      for (int u = u0; u < u1; ++u) img.Set(u, v2, Turbo(0.15 + 0.7 * v / a.y1));
    char value[32];
    std::snprintf(value, sizeof(value), "%.1f", values[i]);
    DrawText(img, u0, top - 12, value, kInk, 1);
    DrawText(img, u0, a.bottom + 8, labels[i], kInk, 1);
  }
  return img;
}

}  // namespace restock
