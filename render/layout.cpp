#include "render/layout.hpp"

#include "render/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace magbeads::render {

Rect Rect::united(const Rect& o) const {
  if (o.empty()) return *this;
  if (empty()) return o;
  const int x0 = std::min(x, o.x), y0 = std::min(y, o.y);
  return {x0, y0, std::max(right(), o.right()) - x0, std::max(bottom(), o.bottom()) - y0};
}

int default_font_px(int width, int height) { return std::clamp(std::min(width, height) / 28, 10, 40); }

std::string colorbar_tick(float value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", value);
  return buf;
}

namespace {

constexpr int kMinFontPx = 6;            // smallest size the layout shrinks text to
constexpr double kMaxMarginShare = 0.4;  // margins take at most this share of the width and of the height

// A horizontal line of text with its pen at (x, baseline).
TextPlacement horizontal(const std::string& text, int px, int x, int baseline) {
  const TextExtent e = text_extent(text, px);
  return {text, px, x, baseline, false, {x + e.left, baseline - e.ascent, e.width(), e.height()}};
}

// The sizes that follow from one font size.
struct Metrics {
  int px = 10;
  int pad = 4;                                   // outer padding [px]
  int gap = 3;                                   // between the scene (cell + bleed) and an overlay [px]
  int tgap = 2;                                  // between the parts of the colour bar [px]
  int line = 12;                                 // height of a text line [px]
  int ascent = 10;                               // of a text line [px]
  int descent = 2;                               // of a text line [px]
  int bar_w = 8;                                 // width of the colour gradient [px]
  int thick = 2;                                 // thickness of the scale bar [px]
  int tick_w = 0;                                // widest colour-bar tick label [px]
  int left = 0, right = 0, top = 0, bottom = 0;  // margins around the cell [px]
};

Metrics metrics(const Frame& f, int px, int bleed, bool text, bool colorbar, bool scalebar) {
  Metrics m;
  m.px = px;
  m.pad = std::max(4, px / 2);
  m.gap = std::max(3, px / 3) + bleed;
  m.tgap = std::max(2, px / 4);
  const TextExtent e = text_extent("", px);
  m.ascent = e.ascent;
  m.descent = e.descent;
  m.line = e.height();
  m.bar_w = std::max(8, px);
  m.thick = std::max(2, px / 4);
  m.left = m.right = m.top = m.bottom = m.pad;
  if (text) m.top = m.pad + m.line + m.gap;
  if (scalebar) m.bottom = m.gap + std::max(m.line, m.thick) + m.pad;
  if (colorbar) {
    const ColorBar& cb = *f.overlays.colorbar;
    m.tick_w = std::max(text_extent(colorbar_tick(cb.lo), px).width(), text_extent(colorbar_tick(cb.hi), px).width());
    m.right = m.gap + m.bar_w + 2 + m.tgap + m.tick_w + (cb.label.empty() ? 0 : 2 * m.tgap + m.line) + m.pad;
  }
  return m;
}

}  // namespace

Layout layout_frame(const Frame& f, int width, int height) {
  Layout L;
  L.width = width;
  L.height = height;
  L.cell = {0, 0, width, height};
  const Overlays& o = f.overlays;
  const Camera& cam = f.camera;
  const bool ortho = cam.projection == Camera::Projection::orthographic;
  const bool text = !o.text.empty(), colorbar = o.colorbar.has_value(), scalebar = o.scalebar && ortho;
  if (!text && !colorbar && !scalebar) return L;  // nothing beside the cell: it fills the image

  // Orthographic views keep the whole outline in sight: the scene reaches half a line width
  // beyond the camera's window, into the margin.  (A perspective view's outline lies inside.)
  float line_w = 0.0f;
  for (const Line& ln : f.lines) line_w = std::max(line_w, ln.width);
  L.bleed = ortho ? static_cast<int>(std::ceil(0.5f * line_w)) : 0;

  // Font size: from the smaller image side, shrunk until the margins fit their share.
  int px = o.font_px > 0 ? static_cast<int>(o.font_px) : default_font_px(width, height);
  Metrics m = metrics(f, px, L.bleed, text, colorbar, scalebar);
  while (px > kMinFontPx && (m.left + m.right > kMaxMarginShare * width || m.top + m.bottom > kMaxMarginShare * height))
    m = metrics(f, --px, L.bleed, text, colorbar, scalebar);
  L.font_px = px;

  // The cell: what the margins leave, at the camera window's aspect for orthographic views; the
  // group of cell and margins is centred in the image.
  const int aw = std::max(1, width - m.left - m.right), ah = std::max(1, height - m.top - m.bottom);
  int cw = aw, ch = ah;
  if (ortho) {
    const double aspect = static_cast<double>(cam.half_width) / cam.half_height;
    if (static_cast<double>(aw) / ah > aspect)
      cw = std::clamp(static_cast<int>(std::lround(ah * aspect)), 1, aw);
    else
      ch = std::clamp(static_cast<int>(std::lround(aw / aspect)), 1, ah);
  }
  const int gx = (width - (m.left + cw + m.right)) / 2, gy = (height - (m.top + ch + m.bottom)) / 2;
  L.cell = {gx + m.left, gy + m.top, cw, ch};
  const Rect& c = L.cell;

  if (text) {
    // Above the cell from its left edge; moved left, then set smaller, when it is too wide.
    int tpx = px;
    while (tpx > kMinFontPx && text_extent(o.text, tpx).width() > width - 2 * m.pad) --tpx;
    const TextExtent e = text_extent(o.text, tpx);
    int x = c.x - e.left;
    if (x + e.right > width - m.pad) x = std::max(m.pad - e.left, width - m.pad - e.right);
    L.text = horizontal(o.text, tpx, x, c.y - m.gap - m.descent);
  }

  if (scalebar) {
    // Below the cell at its left edge, its label to its right, both centred on one line.
    Layout::ScaleBar sb;
    const int len = std::clamp(static_cast<int>(std::lround(o.scalebar->length / cam.pixel_size(c.w, c.h))), 1, c.w);
    const int mid = c.bottom() + m.gap + std::max(m.line, m.thick) / 2;
    sb.bar = {c.x, mid - m.thick / 2, len, m.thick};
    const TextExtent e = text_extent(o.scalebar->label, px);
    int x = sb.bar.right() + m.tgap - e.left;
    if (x + e.right > width - m.pad) x = std::max(m.pad - e.left, width - m.pad - e.right);
    sb.label = horizontal(o.scalebar->label, px, x, mid - m.line / 2 + m.ascent);
    sb.box = sb.bar.united(sb.label.box);
    L.scalebar = sb;
  }

  if (colorbar) {
    // Right of the cell and as tall as it: the gradient in a 1 px frame, the tick labels level
    // with its ends, the title turned upright beside them, centred on the bar.
    const ColorBar& in = *o.colorbar;
    Layout::ColorBar cb;
    const Rect frame{c.right() + m.gap, c.y, m.bar_w + 2, c.h};
    cb.bar = {frame.x + 1, frame.y + 1, m.bar_w, std::max(1, frame.h - 2)};
    const int tx = frame.right() + m.tgap;
    // A bar shorter than its two labels (a thin side view): they part about its middle and
    // reach beyond its ends, within the image.
    const int ticks_h = 2 * m.line + m.tgap;
    const int ticks_y = c.h >= ticks_h ? c.y : std::clamp(c.y + (c.h - ticks_h) / 2, m.pad, height - m.pad - ticks_h);
    const int ticks_bottom = c.h >= ticks_h ? c.bottom() : ticks_y + ticks_h;
    cb.hi = horizontal(colorbar_tick(in.hi), px, tx, ticks_y + m.ascent);
    cb.lo = horizontal(colorbar_tick(in.lo), px, tx, ticks_bottom - m.descent);
    cb.box = frame.united(cb.hi.box).united(cb.lo.box);
    if (!in.label.empty()) {
      const int col = tx + m.tick_w + 2 * m.tgap;  // left edge of the title's column
      // Centred on the bar; a title longer than the bar (a wide side view) reaches up and down
      // the image, clear of the text and scale bar where they extend over its column, and is
      // set smaller only when it is longer than that.
      int lo = m.pad, hi = height - m.pad;
      if (L.text && L.text->box.right() > col) lo = std::max(lo, L.text->box.bottom() + m.tgap);
      if (L.scalebar && L.scalebar->box.right() > col) hi = std::min(hi, L.scalebar->box.y - m.tgap);
      int tpx = px;
      while (tpx > kMinFontPx && text_extent(in.label, tpx).width() > hi - lo) --tpx;
      const TextExtent e = text_extent(in.label, tpx);
      const int x = col + e.ascent;  // the baseline
      // The pen starts at the bottom: centred on the bar, kept within [lo, hi].
      const int y = std::max(lo + e.right, std::min(c.y + c.h / 2 + (e.left + e.right) / 2, hi + e.left));
      cb.title = {in.label, tpx, x, y, true, {x - e.ascent, y - e.right, e.height(), e.width()}};
      cb.box = cb.box.united(cb.title.box);
    }
    L.colorbar = cb;
  }
  return L;
}

}  // namespace magbeads::render
