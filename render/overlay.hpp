// CPU-side 2-D overlays composited on a rendered image: text (FreeType, DejaVu Sans), a colour
// bar and a scale bar, drawn where layout_frame() (render/layout.hpp) puts them.
#pragma once

#include "render/frame.hpp"
#include "render/image.hpp"
#include "render/layout.hpp"

#include <glm/glm.hpp>

#include <string>

namespace magbeads::render {

/// Path of the overlay font: $MAGBEADS_FONT, else /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf.
std::string overlay_font_path();
/// Draws UTF-8 text with its baseline starting at (x, baseline), size px pixels, alpha-blended.
/// Throws std::runtime_error when the font cannot be loaded.
void draw_text(Image& img, const std::string& text, int x, int baseline, int px, const glm::vec4& color);
/// Draws UTF-8 text turned 90 degrees anticlockwise (reading upwards): the baseline is column
/// x, the pen starts at row y and moves up; glyph tops point left.
void draw_text_vertical(Image& img, const std::string& text, int x, int y, int px, const glm::vec4& color);
/// Advance width [px] of text at size px.
int text_width(const std::string& text, int px);

/// The pixels a line of text can touch, relative to its pen start and baseline: columns
/// [left, right), rows [-ascent, descent).  Covers the advance, every glyph's bitmap and the
/// font's ascender and descender (so the height does not depend on the characters).
struct TextExtent {
  int left = 0;     ///< [px], <= 0
  int right = 0;    ///< [px], >= the advance width
  int ascent = 0;   ///< [px] above the baseline
  int descent = 0;  ///< [px] below the baseline
  int width() const { return right - left; }
  int height() const { return ascent + descent; }
};
/// The extent of text at size px (an empty text has the font's height and no width).
TextExtent text_extent(const std::string& text, int px);

/// Fills a rectangle, alpha-blended and clipped.
void fill_rect(Image& img, int x, int y, int w, int h, const glm::vec4& color);
/// Composites frame.overlays on img where layout puts them (layout_frame(frame, img.width, img.height)).
void draw_overlays(Image& img, const Frame& frame, const Layout& layout);

}  // namespace magbeads::render
