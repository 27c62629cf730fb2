#include "render/chart.hpp"

#include "render/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace magbeads::render {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t a = 0;
  for (;;) {
    const std::size_t b = s.find(sep, a);
    out.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) return out;
    a = b + 1;
  }
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() > tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

void blend(Image& img, int x, int y, const glm::vec4& c, float a) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height || a <= 0.0f) return;
  a = std::min(a, 1.0f) * c.a;
  std::uint8_t* p = img.at(x, y);
  for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(p[k] * (1.0f - a) + 255.0f * c[k] * a));
}

// A tick label: as many decimals as the step needs ("0.25", "300", "1e-07" for tiny steps).
std::string tick_text(double v, double step) {
  char buf[32];
  const double mag = std::max(std::fabs(v), std::fabs(step));
  if (step < 1e-3 || mag >= 1e6) {
    std::snprintf(buf, sizeof buf, "%g", v);
  } else {
    const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  }
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos) s = "0";  // no "-0"
  return s;
}

TextPlacement placed(const std::string& text, int px, int x, int baseline) {
  const TextExtent e = text_extent(text, px);
  return {text, px, x, baseline, false, {x + e.left, baseline - e.ascent, e.width(), e.height()}};
}

}  // namespace

SeriesTable::SeriesTable(std::vector<std::string> wanted) : wanted_(std::move(wanted)) {}

void SeriesTable::add_row(const std::string& header, const std::string& row) {
  if (header != header_) {
    header_ = header;
    slots_.clear();
    time_slot_ = -1;
    const std::vector<std::string> names = split(header, ',');
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == "t_s") time_slot_ = static_cast<int>(i);
      const auto it = std::find(wanted_.begin(), wanted_.end(), names[i]);
      const bool mine = it != wanted_.end() && owner_.emplace(names[i], header).first->second == header;
      slots_.push_back(mine ? static_cast<int>(it - wanted_.begin()) : -1);
    }
  }
  if (time_slot_ < 0 || row.empty()) return;
  const std::vector<std::string> cells = split(row, ',');
  if (cells.size() != slots_.size()) return;  // a torn last line
  const double t = std::strtod(cells[static_cast<std::size_t>(time_slot_)].c_str(), nullptr);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (slots_[i] < 0) continue;
    Series& s = series_[wanted_[static_cast<std::size_t>(slots_[i])]];
    s.t.push_back(t);
    s.v.push_back(std::strtod(cells[i].c_str(), nullptr));  // "nan" reads as NaN
  }
}

void SeriesTable::add_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string header, line;
  if (!std::getline(in, header)) return;
  while (std::getline(in, line)) add_row(header, line);
}

const Series& SeriesTable::series(const std::string& column) const {
  static const Series none;
  const auto it = series_.find(column);
  return it == series_.end() ? none : it->second;
}

ChartUnit chart_unit(const std::string& c) {
  const auto base = [&](std::size_t n) { return c.substr(0, c.size() - n); };
  if (ends_with(c, "_T")) return {base(2) + " [G]", 1e4};
  if (ends_with(c, "_m")) return {base(2) + " [mm]", 1e3};
  if (ends_with(c, "_J")) return {base(2) + " [J]", 1.0};
  if (ends_with(c, "_s")) return {base(2) + " [s]", 1.0};
  return {c, 1.0};
}

std::vector<double> nice_ticks(double lo, double hi, int count) {
  std::vector<double> out;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return out;
  const double raw = (hi - lo) / std::max(1, count);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * p;
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw * 0.999) {
      step = m * p;
      break;
    }
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) out.push_back(k * step);
  return out;
}

ChartLayout layout_chart(const ChartStyle& st, int width, int height) {
  const ChartUnit unit = chart_unit(st.column);
  const std::string x_title = "t [s]";
  for (int px = std::max(6, st.font_px);; --px) {
    ChartLayout L;
    L.width = width;
    L.height = height;
    const TextExtent fe = text_extent("", px);
    const int line = fe.height(), pad = std::max(3, px / 3), tick = std::max(3, px / 3), gap = std::max(2, px / 4);
    const int top = pad + line / 2 + 1;
    const int below = std::max(tick + gap, line / 2 + 1);  // x labels clear of the lowest value label
    const int bottom = below + line + gap + line + pad;
    const int plot_h = height - top - bottom;
    // About one value tick per two lines of the plot's height, fewer until their labels part.
    std::vector<double> yv;
    for (int count = std::clamp(plot_h / (2 * line), 2, 6); count >= 1; --count) {
      yv = nice_ticks(st.lo * unit.scale, st.hi * unit.scale, count);
      const double gap_px = yv.size() > 1 ? (yv[1] - yv[0]) / ((st.hi - st.lo) * unit.scale) * plot_h : 1e9;
      if (gap_px >= line + 2) break;
    }
    if (yv.size() > 1 && (yv[1] - yv[0]) / ((st.hi - st.lo) * unit.scale) * plot_h < line + 2) yv.resize(1);
    const double ystep = yv.size() > 1 ? yv[1] - yv[0] : std::max(1e-300, (st.hi - st.lo) * unit.scale);
    std::vector<std::string> ylab;
    int ylab_w = 0;
    for (double v : yv) {
      ylab.push_back(tick_text(v, ystep));
      ylab_w = std::max(ylab_w, text_extent(ylab.back(), px).width());
    }
    const int left = pad + line + gap + ylab_w + gap + tick;
    // Time ticks: labels at least three of their widths apart.
    const int xlab_w = std::max(text_extent(tick_text(st.t1, 0.1), px).width(), 1);
    const int right = pad + xlab_w / 2 + 1;
    const int plot_w = width - left - right;
    const std::vector<double> xv = nice_ticks(st.t0, st.t1, std::clamp(plot_w / (3 * xlab_w), 2, 10));
    const int ytitle_w = text_extent(unit.title, px).width(), xtitle_w = text_extent(x_title, px).width();
    const bool fits = plot_w >= 16 && plot_h >= 8 && ytitle_w <= height - 2 * pad && xtitle_w <= plot_w;
    if (!fits && px > 6) continue;
    L.plot = {left, top, std::max(1, plot_w), std::max(1, plot_h)};
    const Rect& P = L.plot;
    const double xstep = xv.size() > 1 ? xv[1] - xv[0] : st.t1 - st.t0;
    for (std::size_t k = 0; k < yv.size(); ++k) {
      const double f = (yv[k] - st.lo * unit.scale) / ((st.hi - st.lo) * unit.scale);
      const int row = P.bottom() - 1 - static_cast<int>(std::lround(f * (P.h - 1)));
      L.y_ticks.push_back(row);
      const TextExtent e = text_extent(ylab[k], px);
      L.texts.push_back(placed(ylab[k], px, P.x - tick - gap - e.right, row + (e.ascent - e.descent) / 2));
    }
    const int xrow = P.bottom() + below + fe.ascent;  // baseline of the time labels
    for (double t : xv) {
      const int col = P.x + static_cast<int>(std::lround((t - st.t0) / (st.t1 - st.t0) * (P.w - 1)));
      L.x_ticks.push_back(col);
      const std::string s = tick_text(t, xstep);
      const TextExtent e = text_extent(s, px);
      const int x = std::clamp(col - (e.left + e.right) / 2, -e.left, width - e.right);
      L.texts.push_back(placed(s, px, x, xrow));
    }
    {  // the time title, centred under the plot
      const TextExtent e = text_extent(x_title, px);
      L.texts.push_back(placed(x_title, px, P.x + (P.w - e.width()) / 2 - e.left, xrow + line + gap));
    }
    {  // the value title, upright, centred on the plot's height
      const TextExtent e = text_extent(unit.title, px);
      const int x = pad + e.ascent;
      const int y = std::clamp(P.y + P.h / 2 + e.width() / 2, pad + e.width(), height - pad);
      L.texts.push_back({unit.title, px, x, y, true, {x - e.ascent, y - e.right, e.height(), e.width()}});
    }
    return L;
  }
}

StripChart::StripChart(ChartStyle style, int width, int height)
    : style_(std::move(style)), layout_(layout_chart(style_, width, height)), unit_(chart_unit(style_.column)) {}

double StripChart::px_x(double t) const {
  const Rect& P = layout_.plot;
  const double f = std::clamp((t - style_.t0) / (style_.t1 - style_.t0), 0.0, 1.0);
  return P.x + 0.5 + f * (P.w - 1);
}

double StripChart::px_y(double v) const {
  const Rect& P = layout_.plot;
  const double f = std::clamp((v - style_.lo) / (style_.hi - style_.lo), 0.0, 1.0);
  return P.bottom() - 0.5 - f * (P.h - 1);
}

void StripChart::draw(const Series& s, double t, Image& out) {
  const ChartStyle& st = style_;
  const ChartLayout& L = layout_;
  const Rect& P = L.plot;
  if (curve_.width == 0) {
    // The fixed part: grid lines, axes, ticks, labels.
    const auto c8 = [](float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
    curve_ = Image(L.width, L.height, {c8(st.background.r), c8(st.background.g), c8(st.background.b), 255});
    const glm::vec4 grid = glm::mix(st.background, st.ink, 0.12f);
    const int tick = std::max(3, st.font_px / 3);
    for (int row : L.y_ticks) {
      fill_rect(curve_, P.x, row, P.w, 1, grid);
      fill_rect(curve_, P.x - tick, row, tick, 1, st.ink);
    }
    for (int col : L.x_ticks) {
      fill_rect(curve_, col, P.y, 1, P.h, grid);
      fill_rect(curve_, col, P.bottom(), 1, tick, st.ink);
    }
    fill_rect(curve_, P.x - 1, P.y, 1, P.h + 1, st.ink);
    fill_rect(curve_, P.x - 1, P.bottom(), P.w + 1, 1, st.ink);
    for (const TextPlacement& tp : L.texts) {
      if (tp.vertical)
        draw_text_vertical(curve_, tp.text, tp.x, tp.y, tp.px, st.ink);
      else
        draw_text(curve_, tp.text, tp.x, tp.y, tp.px, st.ink);
    }
  }
  // The rows up to t, each segment once, in order.
  const double due = t + 1e-9;
  const double lw = std::max(1.5, st.font_px / 8.0);
  for (; drawn_ < s.t.size() && s.t[drawn_] <= due; ++drawn_) {
    if (drawn_ == 0) continue;
    const double va = s.v[drawn_ - 1], vb = s.v[drawn_];
    if (!std::isfinite(va) || !std::isfinite(vb)) continue;
    draw_line(curve_, px_x(s.t[drawn_ - 1]), px_y(va), px_x(s.t[drawn_]), px_y(vb), lw, st.curve);
  }
  out.width = curve_.width;
  out.height = curve_.height;
  out.rgba = curve_.rgba;
  // The cursor, and a dot on the newest value.
  const double cx = std::floor(px_x(t)) + 0.5;  // on a pixel's centre: a crisp line
  draw_line(out, cx, P.y + 0.5, cx, P.bottom() - 0.5, 1.0, glm::vec4(glm::vec3(st.cursor), 0.6f));
  if (drawn_ > 0 && std::isfinite(s.v[drawn_ - 1])) {
    const double x = px_x(s.t[drawn_ - 1]), y = px_y(s.v[drawn_ - 1]);
    draw_line(out, x, y, x, y, 3.0 * lw, st.cursor);
  }
}

void draw_line(Image& img, double x0, double y0, double x1, double y1, double width, const glm::vec4& color) {
  // Coverage of each pixel from its centre's distance to the segment (a capsule of that width).
  const double r = 0.5 * width;
  const int xa = static_cast<int>(std::floor(std::min(x0, x1) - r - 1)),
            xb = static_cast<int>(std::ceil(std::max(x0, x1) + r + 1));
  const int ya = static_cast<int>(std::floor(std::min(y0, y1) - r - 1)),
            yb = static_cast<int>(std::ceil(std::max(y0, y1) + r + 1));
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  for (int y = std::max(ya, 0); y <= std::min(yb, img.height - 1); ++y)
    for (int x = std::max(xa, 0); x <= std::min(xb, img.width - 1); ++x) {
      const double px = x + 0.5 - x0, py = y + 0.5 - y0;
      const double u = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      const double ex = px - u * dx, ey = py - u * dy;
      const double cover = std::clamp(r + 0.5 - std::sqrt(ex * ex + ey * ey), 0.0, 1.0);
      blend(img, x, y, color, static_cast<float>(cover));
    }
}

}  // namespace magbeads::render
