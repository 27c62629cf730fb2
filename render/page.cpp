#include "render/page.hpp"

#include "render/overlay.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace magbeads::render {

namespace {

// Grows sizes[first .. first + span) so that they and the gaps between them hold `need`: the
// last of them takes what is missing.
void hold(std::vector<int>& sizes, int first, int span, int gap, int need) {
  const int have = std::accumulate(sizes.begin() + first, sizes.begin() + first + span, 0) + (span - 1) * gap;
  if (need > have) sizes[static_cast<std::size_t>(first + span - 1)] += need - have;
}

}  // namespace

PageLayout layout_page(const std::vector<PageCell>& cells, int columns, int padding, int font_px, int width, int height,
                       bool even) {
  PageLayout L;
  const int n = static_cast<int>(cells.size());
  int widest_span = 1, spans = 0;
  for (const PageCell& c : cells) {
    widest_span = std::max(widest_span, c.column_span);
    spans += std::max(1, c.column_span);
  }
  const int cols = std::max({1, widest_span, std::min(columns, spans)});
  L.columns = cols;

  // Place the cells: each at the first free block at or after the one before it, row by row.
  std::vector<std::vector<bool>> used;  // [row][column]
  auto free_at = [&](int r, int c, int rs, int cs) {
    if (c + cs > cols) return false;
    for (int y = r; y < r + rs; ++y)
      for (int x = c; x < c + cs; ++x)
        if (y < static_cast<int>(used.size()) && used[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)])
          return false;
    return true;
  };
  struct Placed {
    int r, c, rs, cs, strip, w, h;
  };
  std::vector<Placed> placed;
  int r = 0, c = 0;
  for (const PageCell& cell : cells) {
    const int cs = std::clamp(cell.column_span, 1, cols), rs = std::max(1, cell.row_span);
    while (!free_at(r, c, rs, cs)) {
      if (++c >= cols) {
        c = 0;
        ++r;
      }
    }
    if (static_cast<int>(used.size()) < r + rs) used.resize(static_cast<std::size_t>(r + rs), std::vector<bool>(cols));
    for (int y = r; y < r + rs; ++y)
      for (int x = c; x < c + cs; ++x) used[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = true;
    const int strip = cell.label.empty() ? 0 : font_px * 3 / 2;
    const int label_w = cell.label.empty() ? 0 : text_extent(cell.label, font_px).width();
    placed.push_back({r, c, rs, cs, strip, std::max(cell.width, label_w), strip + cell.height});
    c += cs;
  }
  const int rows = static_cast<int>(used.size());

  // Column widths and row heights: single cells first, then those that span, fewest first.
  std::vector<int> col_w(static_cast<std::size_t>(cols), 0), row_h(static_cast<std::size_t>(rows), 0);
  std::vector<std::size_t> order(placed.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return placed[a].cs < placed[b].cs; });
  for (std::size_t i : order) hold(col_w, placed[i].c, placed[i].cs, padding, placed[i].w);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return placed[a].rs < placed[b].rs; });
  for (std::size_t i : order) hold(row_h, placed[i].r, placed[i].rs, padding, placed[i].h);

  // The page: the grid's own size (even if asked), or the given one with the grid centred.
  const int grid_w = padding + std::accumulate(col_w.begin(), col_w.end(), 0) + cols * padding;
  const int grid_h = padding + std::accumulate(row_h.begin(), row_h.end(), 0) + rows * padding;
  if ((width > 0 && width < grid_w) || (height > 0 && height < grid_h))
    throw std::invalid_argument("the panels need " + std::to_string(grid_w) + " x " + std::to_string(grid_h) +
                                " px, more than the " + std::to_string(width) + " x " + std::to_string(height) +
                                " given");
  L.width = width > 0 ? width : grid_w + (even ? grid_w % 2 : 0);
  L.height = height > 0 ? height : grid_h + (even ? grid_h % 2 : 0);
  const int ox = (width > 0 ? (width - grid_w) / 2 : 0), oy = (height > 0 ? (height - grid_h) / 2 : 0);
  std::vector<int> col_x(static_cast<std::size_t>(cols)), row_y(static_cast<std::size_t>(rows));
  for (int k = 0, x = ox + padding; k < cols; x += col_w[static_cast<std::size_t>(k)] + padding, ++k)
    col_x[static_cast<std::size_t>(k)] = x;
  for (int k = 0, y = oy + padding; k < rows; y += row_h[static_cast<std::size_t>(k)] + padding, ++k)
    row_y[static_cast<std::size_t>(k)] = y;

  for (int i = 0; i < n; ++i) {
    const Placed& p = placed[static_cast<std::size_t>(i)];
    const PageCell& cell = cells[static_cast<std::size_t>(i)];
    const int x = col_x[static_cast<std::size_t>(p.c)], y = row_y[static_cast<std::size_t>(p.r)];
    const int w = col_x[static_cast<std::size_t>(p.c + p.cs - 1)] + col_w[static_cast<std::size_t>(p.c + p.cs - 1)] - x;
    const int h = row_y[static_cast<std::size_t>(p.r + p.rs - 1)] + row_h[static_cast<std::size_t>(p.r + p.rs - 1)] - y;
    L.areas.push_back({x, y, w, h});
    L.images.push_back({x + (w - cell.width) / 2, y + p.strip, cell.width, cell.height});
    if (cell.label.empty()) {
      L.labels.emplace_back();
      continue;
    }
    const TextExtent e = text_extent(cell.label, font_px);
    const int tx = x + (w - e.width()) / 2 - e.left, baseline = y + font_px;
    L.labels.push_back(TextPlacement{
        cell.label, font_px, tx, baseline, false, {tx + e.left, baseline - e.ascent, e.width(), e.height()}});
  }
  return L;
}

}  // namespace magbeads::render
