// Design note: a page of labelled images in a grid, the layout of `magbeads panel` (one PNG of
// several snapshots) and of films (views and strip charts in one movie frame).
//
// Cells fill the grid's rows left to right; a cell may span several rows and columns (a tall top
// view beside a stack of charts).  Each column is as wide as its widest cell, each row as tall as
// its tallest (a cell that spans several widens or heightens the last of them when it needs
// more), so a short side band under a square top view leaves no empty band below it.  A cell is
// its label (one line of font_px, centred above it, the strip font_px * 3 / 2 high) over its
// image, and the column is widened to hold the label whole.  The image sits right under its
// label, centred across the cell's rectangle.  A page of a given size centres the grid in it.
#pragma once

#include "render/layout.hpp"

#include <optional>
#include <string>
#include <vector>

namespace magbeads::render {

/// One cell of a page: an image of the given size under an optional label.
struct PageCell {
  int width = 0;        ///< image width [px]
  int height = 0;       ///< image height [px]
  std::string label;    ///< empty = no label strip
  int row_span = 1;     ///< grid rows taken
  int column_span = 1;  ///< grid columns taken (at most the grid's columns)
};

/// Where a page's images and labels go.
struct PageLayout {
  int width = 0;                                     ///< page width [px]
  int height = 0;                                    ///< page height [px]
  int columns = 0;                                   ///< grid columns used
  std::vector<Rect> areas;                           ///< per cell: its rectangle in the grid, label strip included
  std::vector<Rect> images;                          ///< per cell: where its image goes
  std::vector<std::optional<TextPlacement>> labels;  ///< per cell: its label, when it has one
};

/// Lays cells out in a grid of `columns` columns (fewer when there are fewer cells) with
/// `padding` pixels around and between them, labels at font_px.  width / height: the page's
/// size, 0 = the grid's own; even: the grid's own size is rounded up to even (H.264).  Throws
/// std::invalid_argument when a given size is smaller than the grid, std::runtime_error when a
/// label's font cannot be loaded.
PageLayout layout_page(const std::vector<PageCell>& cells, int columns, int padding, int font_px, int width = 0,
                       int height = 0, bool even = false);

}  // namespace magbeads::render
