#include "dataprep/render/chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace mg {
namespace {

const uint8_t kSeriesColors[] = {kBlue, kOrange, kGreen, kRed};

std::string tick_label(double v, double step) {
  char buf[32];
  const double a = std::fabs(v);
  if (v == 0) return "0";
  if (a >= 1e5 || a < 1e-3)
    std::snprintf(buf, sizeof buf, "%.*e", std::max(0, int(std::floor(std::log10(a)) - std::floor(std::log10(step)))), v);
  else if (step >= 1) std::snprintf(buf, sizeof buf, "%.0f", v);
  else std::snprintf(buf, sizeof buf, "%.*f", std::min(6, int(std::ceil(-std::log10(step)))), v);
  return buf;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
  void pad() {  // a flat series still gets an axis
    if (hi - lo < 1e-12 * std::max(1.0, std::fabs(hi))) lo -= 0.5 * std::max(1e-3, std::fabs(lo)), hi += 0.5 * std::max(1e-3, std::fabs(hi));
  }
};

void draw_chart(Image& img, int top, int w, int h, const Chart& c) {
  const int left = 64, right = 16, head = 22, bottom = 30;
  const int pw = w - left - right, ph = h - head - bottom;
  draw_text(img, left, top + 6, c.title, kBlack, 1);
  Range xr, yr;
  for (const ChartSeries& s : c.series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) xr.add(s.x[i]), yr.add(s.y[i]);
  const int y0 = top + head;
  draw_line(img, left, y0, left, y0 + ph, kDarkGrey);
  draw_line(img, left, y0 + ph, left + pw, y0 + ph, kDarkGrey);
  if (xr.empty()) {
    draw_text(img, left + 8, y0 + ph / 2, "no values", kGrey);
    return;
  }
  xr.pad(), yr.pad();
  const std::vector<double> yt = chart_ticks(yr.lo, yr.hi), xt = chart_ticks(xr.lo, xr.hi);
  yr.lo = std::min(yr.lo, yt.front()), yr.hi = std::max(yr.hi, yt.back());
  auto px = [&](double x) { return left + (x - xr.lo) / (xr.hi - xr.lo) * pw; };
  auto py = [&](double y) { return y0 + ph - (y - yr.lo) / (yr.hi - yr.lo) * ph; };
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1, xstep = xt.size() > 1 ? xt[1] - xt[0] : 1;
  for (double t : yt) {
    const double y = py(t);
    draw_line(img, left + 1, y, left + pw, y, kLightGrey);
    const std::string l = tick_label(t, ystep);
    draw_text(img, left - 4 - text_width(l), int(y) - 3, l, kDarkGrey);
  }
  for (double t : xt) {
    if (t < xr.lo || t > xr.hi) continue;
    const double x = px(t);
    draw_line(img, x, y0 + ph, x, y0 + ph + 3, kDarkGrey);
    const std::string l = tick_label(t, xstep);
    draw_text(img, int(x) - text_width(l) / 2, y0 + ph + 6, l, kDarkGrey);
  }
  draw_text(img, left + pw - text_width(c.x_label), y0 + ph + 18, c.x_label, kDarkGrey);
  int legend_x = left + 8 + text_width(c.title) + 24;
  for (size_t k = 0; k < c.series.size(); ++k) {
    const ChartSeries& s = c.series[k];
    const uint8_t color = kSeriesColors[k % 4];
    bool have = false;
    double lx = 0, ly = 0;
    size_t points = 0;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double x = px(s.x[i]), y = py(s.y[i]);
      if (have) draw_line(img, lx, ly, x, y, color, 1.5);
      lx = x, ly = y, have = true, ++points;
    }
    if (points == 1) fill_circle(img, lx, ly, 2.5, color);
    fill_rect(img, legend_x, top + 8, 12, 3, color);
    draw_text(img, legend_x + 16, top + 6, s.name, kDarkGrey);
    legend_x += 16 + text_width(s.name) + 16;
  }
}

}  // namespace

std::vector<double> chart_ticks(double lo, double hi) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / 5;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) { step = m * mag; break; }
  std::vector<double> ticks;
  for (double t = std::floor(lo / step) * step; t <= hi + step * 1e-9; t += step)
    ticks.push_back(std::fabs(t) < step * 1e-9 ? 0.0 : t);
  if (ticks.back() < hi) ticks.push_back(ticks.back() + step);
  return ticks;
}

Image render_charts(const std::vector<Chart>& charts, int width, int height) {
  Image img(width, height * int(std::max<size_t>(1, charts.size())), kWhite);
  for (size_t i = 0; i < charts.size(); ++i) draw_chart(img, int(i) * height, width, height, charts[i]);
  return img;
}

}  // namespace mg
