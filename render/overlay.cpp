#include "render/overlay.hpp"

#include "render/colormap.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace magbeads::render {

std::string overlay_font_path() {
  const char* env = std::getenv("MAGBEADS_FONT");
  return env && *env ? env : "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

namespace {

// One FreeType library and face for the process, guarded by a mutex.
struct Font {
  FT_Library lib = nullptr;
  FT_Face face = nullptr;
  std::mutex mutex;
  Font() {
    const std::string path = overlay_font_path();
    if (FT_Init_FreeType(&lib)) throw std::runtime_error("FreeType initialisation failed");
    if (FT_New_Face(lib, path.c_str(), 0, &face)) {
      FT_Done_FreeType(lib);
      throw std::runtime_error("cannot load overlay font " + path +
                               " (install fonts-dejavu-core or set MAGBEADS_FONT)");
    }
  }
  ~Font() {
    FT_Done_Face(face);
    FT_Done_FreeType(lib);
  }
};

Font& font() {
  static Font f;
  return f;
}

// Decodes one UTF-8 code point at s[i], advancing i (invalid bytes become U+FFFD).
char32_t next_code_point(const std::string& s, std::size_t& i) {
  const auto b = static_cast<unsigned char>(s[i++]);
  if (b < 0x80) return b;
  int extra = b >= 0xf0 ? 3 : b >= 0xe0 ? 2 : b >= 0xc0 ? 1 : -1;
  if (extra < 0) return 0xfffd;
  char32_t c = b & (0x3f >> extra);
  for (int k = 0; k < extra; ++k) {
    if (i >= s.size() || (static_cast<unsigned char>(s[i]) & 0xc0) != 0x80) return 0xfffd;
    c = (c << 6) | (static_cast<unsigned char>(s[i++]) & 0x3f);
  }
  return c;
}

void blend(std::uint8_t* p, const glm::vec4& c, float a) {
  a *= c.a;
  for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(p[k] * (1.0f - a) + 255.0f * c[k] * a));
}

// Lays out text; for each glyph calls draw(bitmap, left, top) when draw is set.  Returns the advance.
template <class F>
int layout(const std::string& text, int px, F&& draw) {
  Font& f = font();
  std::lock_guard<std::mutex> lock(f.mutex);
  FT_Set_Pixel_Sizes(f.face, 0, static_cast<FT_UInt>(std::max(px, 1)));
  long pen = 0;  // 26.6
  FT_UInt prev = 0;
  for (std::size_t i = 0; i < text.size();) {
    const char32_t cp = next_code_point(text, i);
    const FT_UInt g = FT_Get_Char_Index(f.face, cp);
    if (prev && g && FT_HAS_KERNING(f.face)) {
      FT_Vector k;
      FT_Get_Kerning(f.face, prev, g, FT_KERNING_DEFAULT, &k);
      pen += k.x;
    }
    if (FT_Load_Glyph(f.face, g, FT_LOAD_RENDER)) continue;
    const FT_GlyphSlot slot = f.face->glyph;
    draw(slot->bitmap, static_cast<int>(pen >> 6) + slot->bitmap_left, slot->bitmap_top);
    pen += slot->advance.x;
    prev = g;
  }
  return static_cast<int>(pen >> 6);
}

}  // namespace

int text_width(const std::string& text, int px) {
  return layout(text, px, [](const FT_Bitmap&, int, int) {});
}

TextExtent text_extent(const std::string& text, int px) {
  TextExtent e;
  const int advance = layout(text, px, [&](const FT_Bitmap& bm, int left, int top) {
    if (bm.width == 0 || bm.rows == 0) return;
    e.left = std::min(e.left, left);
    e.right = std::max(e.right, left + static_cast<int>(bm.width));
    e.ascent = std::max(e.ascent, top);
    e.descent = std::max(e.descent, static_cast<int>(bm.rows) - top);
  });
  e.right = std::max(e.right, advance);
  Font& f = font();
  std::lock_guard<std::mutex> lock(f.mutex);
  FT_Set_Pixel_Sizes(f.face, 0, static_cast<FT_UInt>(std::max(px, 1)));
  const FT_Size_Metrics& m = f.face->size->metrics;  // 26.6, rounded outwards by FreeType
  e.ascent = std::max(e.ascent, static_cast<int>((m.ascender + 63) >> 6));
  e.descent = std::max(e.descent, static_cast<int>((-m.descender + 63) >> 6));
  return e;
}

namespace {
// Blends one glyph's coverage into img; to_pixel(row, col) gives the image pixel of the
// bitmap's pixel (row, col), pixels outside the image are skipped.
template <class ToPixel>
void blit_glyph(Image& img, const FT_Bitmap& bm, const glm::vec4& color, ToPixel to_pixel) {
  for (unsigned row = 0; row < bm.rows; ++row)
    for (unsigned col = 0; col < bm.width; ++col) {
      const auto [xx, yy] = to_pixel(static_cast<int>(row), static_cast<int>(col));
      if (xx < 0 || xx >= img.width || yy < 0 || yy >= img.height) continue;
      const float a = bm.buffer[row * static_cast<unsigned>(bm.pitch) + col] / 255.0f;
      if (a > 0.0f) blend(img.at(xx, yy), color, a);
    }
}
}  // namespace

void draw_text(Image& img, const std::string& text, int x, int baseline, int px, const glm::vec4& color) {
  layout(text, px, [&](const FT_Bitmap& bm, int left, int top) {
    blit_glyph(img, bm, color, [&](int row, int col) { return std::pair{x + left + col, baseline - top + row}; });
  });
}

void draw_text_vertical(Image& img, const std::string& text, int x, int y, int px, const glm::vec4& color) {
  // Text-space pixel (u, v) (u along the advance, v down from the baseline) lands on image
  // pixel (x + v, y - 1 - u).
  layout(text, px, [&](const FT_Bitmap& bm, int left, int top) {
    blit_glyph(img, bm, color, [&](int row, int col) { return std::pair{x - top + row, y - 1 - (left + col)}; });
  });
}

void fill_rect(Image& img, int x, int y, int w, int h, const glm::vec4& color) {
  for (int yy = std::max(0, y); yy < std::min(img.height, y + h); ++yy)
    for (int xx = std::max(0, x); xx < std::min(img.width, x + w); ++xx) blend(img.at(xx, yy), color, 1.0f);
}

namespace {

void draw_placed(Image& img, const TextPlacement& t, const glm::vec4& ink) {
  if (t.text.empty()) return;
  if (t.vertical)
    draw_text_vertical(img, t.text, t.x, t.y, t.px, ink);
  else
    draw_text(img, t.text, t.x, t.y, t.px, ink);
}

}  // namespace

void draw_overlays(Image& img, const Frame& frame, const Layout& layout) {
  const Overlays& o = frame.overlays;
  if (layout.text) draw_placed(img, *layout.text, o.ink);

  if (layout.scalebar && o.scalebar) {
    const Rect& b = layout.scalebar->bar;
    fill_rect(img, b.x, b.y, b.w, b.h, o.ink);
    draw_placed(img, layout.scalebar->label, o.ink);
  }

  if (layout.colorbar && o.colorbar) {
    const Layout::ColorBar& c = *layout.colorbar;
    const Rect& b = c.bar;
    for (int y = b.y; y < b.bottom(); ++y) {
      const float t = b.h > 1 ? 1.0f - static_cast<float>(y - b.y) / static_cast<float>(b.h - 1) : 0.5f;
      fill_rect(img, b.x, y, b.w, 1, glm::vec4(colormap(o.colorbar->colormap, t), 1.0f));
    }
    fill_rect(img, b.x - 1, b.y - 1, b.w + 2, 1, o.ink);
    fill_rect(img, b.x - 1, b.bottom(), b.w + 2, 1, o.ink);
    fill_rect(img, b.x - 1, b.y, 1, b.h, o.ink);
    fill_rect(img, b.right(), b.y, 1, b.h, o.ink);
    draw_placed(img, c.hi, o.ink);
    draw_placed(img, c.lo, o.ink);
    draw_placed(img, c.title, o.ink);
  }
}

}  // namespace magbeads::render
