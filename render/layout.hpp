// Design note: where the cell image and its overlays go in the output image.
//
// A frame with overlays (text, colour bar, scale bar) is laid out as a figure: the cell image is
// shrunk inside the requested width x height and the overlays sit in margins beside it, never
// on the beads and never past the image edge:
//
//   +--------------------------------------------+
//   |   t = 1.97 s   B = 300 G                    |  text: above the cell, from its left edge
//   |   +----------------------+  +-+ 1.3   z     |
//   |   |                      |  | |       -     |  colour bar: right of the cell, as tall as
//   |   |     cell (beads)     |  | |       z ... |  it, tick labels beside it, title turned
//   |   |                      |  | |             |  90 degrees (reading upwards)
//   |   +----------------------+  +-+ 0.5         |
//   |   ===== 5 mm                                |  scale bar: below the cell, at its left edge
//   +--------------------------------------------+
//
// Orthographic views keep the camera window's aspect (the cell is never stretched) and the
// whole group (cell and margins) is centred in the image; perspective views fill what the
// margins leave.  The font is 1/28 of the smaller image side, 10 to 40 px (Overlays::font_px
// overrides it); the margins take at most 40 % of the width and of the height, and the font
// shrinks (down to 6 px) until they do, so a 960 x 160 side view keeps a cell of most of its
// height.  A text line wider than the image is set smaller, down to 6 px; a colour-bar title
// longer than the bar (a wide side view's bar is short) reaches beyond the bar's ends, and is set
// smaller only when it is longer than the image is high; tick labels that do not fit beside a
// short bar part about its middle, reaching beyond its ends too.  The cell's place depends on the
// overlay's text only through the font size, never on the text's width, so the cell stays put
// through a movie while {t} changes.  Frames without overlays fill the image.
//
// The layout is computed from the Frame for an image size (layout_frame), by the renderer (the
// viewport of the scene) and by draw_overlays (where to draw); it needs the font's metrics but no GL.
#pragma once

#include "render/frame.hpp"

#include <optional>
#include <string>

namespace magbeads::render {

/// A pixel rectangle: x right, y down, [x, x + w) x [y, y + h).
struct Rect {
  int x = 0;  ///< left column [px]
  int y = 0;  ///< top row [px]
  int w = 0;  ///< width [px]
  int h = 0;  ///< height [px]
  int right() const { return x + w; }
  int bottom() const { return y + h; }
  bool empty() const { return w <= 0 || h <= 0; }
  /// True when the two rectangles share a pixel.
  bool intersects(const Rect& o) const {
    return !empty() && !o.empty() && x < o.right() && o.x < right() && y < o.bottom() && o.y < bottom();
  }
  /// True when o lies wholly inside this rectangle.
  bool contains(const Rect& o) const { return o.x >= x && o.y >= y && o.right() <= right() && o.bottom() <= bottom(); }
  /// The rectangle grown by d pixels on every side.
  Rect grown(int d) const { return {x - d, y - d, w + 2 * d, h + 2 * d}; }
  /// The smallest rectangle holding both (an empty one counts as nothing).
  Rect united(const Rect& o) const;
};

/// One line of text and where it goes.
struct TextPlacement {
  std::string text;       ///< UTF-8
  int px = 10;            ///< font size [px]
  int x = 0;              ///< horizontal: pen start; vertical: the baseline's column
  int y = 0;              ///< horizontal: the baseline's row; vertical: pen start (the text runs upwards from it)
  bool vertical = false;  ///< turned 90 degrees anticlockwise (reading from bottom to top)
  Rect box;               ///< every pixel the glyphs can touch
};

/// Where a frame's cell image and overlays go in a width x height image.
struct Layout {
  int width = 0;    ///< image width [px]
  int height = 0;   ///< image height [px]
  Rect cell;        ///< where the camera's window is drawn (the whole image without overlays)
  int bleed = 0;    ///< the scene may draw this many pixels beyond cell on every side (the outline's width)
  int font_px = 0;  ///< base font size [px]

  /// The colour bar: the gradient, its two tick labels and its title.
  struct ColorBar {
    Rect bar;             ///< the gradient (hi at the top); a 1 px frame in ink is drawn around it
    TextPlacement hi;     ///< value at the top
    TextPlacement lo;     ///< value at the bottom
    TextPlacement title;  ///< label, vertical
    Rect box;             ///< all of it, frame included
  };
  /// The scale bar: a filled bar of the scale's length and its label to its right.
  struct ScaleBar {
    Rect bar;             ///< the bar
    TextPlacement label;  ///< e.g. "5 mm"
    Rect box;             ///< both
  };

  std::optional<TextPlacement> text;  ///< the overlay text, when there is one
  std::optional<ColorBar> colorbar;   ///< when the frame has one
  std::optional<ScaleBar> scalebar;   ///< when the frame has one (orthographic views)

  /// The part of the image the scene (beads, outline) may draw on: cell grown by bleed.
  Rect scene() const { return cell.grown(bleed); }
};

/// Lays frame out in a width x height image (see the design note).  Throws std::runtime_error
/// when the frame has overlays and the font cannot be loaded.
Layout layout_frame(const Frame& frame, int width, int height);

/// The overlay font size of a width x height image when Overlays::font_px is 0: 1/28 of the
/// smaller side, 10 to 40 px.  Panels and films give every view of a page the largest of their
/// views' sizes, so that the same overlay reads the same in each.
int default_font_px(int width, int height);

/// The tick label of a colour-bar value ("%g").
std::string colorbar_tick(float value);

}  // namespace magbeads::render
