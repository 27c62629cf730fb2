// Pixels: one bead lands where it should with the expected colour (top and side views, both
// backends); occlusion between beads; shader errors name file and line; overlays draw, beside
// the beads and inside the image.
#include "render/renderer.hpp"
#include "render/colormap.hpp"
#include "render/frame.hpp"
#include "render/layout.hpp"
#include "render_test_util.hpp"
#include "sim/model/params.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace magbeads::render {
namespace {

using sim::ViewSpec;

// Centroid of the pixels that differ from the (white) background.
glm::vec2 centroid(const Image& img) {
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.at(x, y);
      if (p[0] < 230 || p[1] < 230 || p[2] < 230) {
        sx += x + 0.5;
        sy += y + 0.5;
        n += 1;
      }
    }
  return n > 0 ? glm::vec2(sx / n, sy / n) : glm::vec2(-1);
}

void expect_color(const Image& img, int x, int y, const glm::vec3& want, float tol = 6 / 255.0f) {
  const auto c = test::rgb(img, x, y);
  EXPECT_NEAR(c[0], want.r, tol) << "pixel " << x << "," << y;
  EXPECT_NEAR(c[1], want.g, tol) << "pixel " << x << "," << y;
  EXPECT_NEAR(c[2], want.b, tol) << "pixel " << x << "," << y;
}

// Shaded colour of a bead of base colour base and centre c [m], at the pixel whose centre is
// the world point (wx, wy) in a top view.
glm::vec3 top_shade(const Frame& f, const glm::vec3& base, glm::vec3 c, float wx, float wy) {
  const float r = 0.5e-3f;
  const float dx = (wx - c.x) / r, dy = (wy - c.y) / r;
  return shade(base, glm::vec3(dx, dy, std::sqrt(std::max(0.0f, 1 - dx * dx - dy * dy))), f.lighting);
}

// One renderer per backend for the whole suite, destroyed before exit (GL drivers tear their
// own state down in atexit handlers, so contexts must not outlive main).
class RendererTest : public ::testing::TestWithParam<Backend> {
 protected:
  static std::unique_ptr<Renderer>& slot(Backend b) {
    static std::unique_ptr<Renderer> r[2];
    return r[b == Backend::egl];
  }
  static Renderer& renderer(Backend b) {
    if (!slot(b)) slot(b) = std::make_unique<Renderer>(b, false);
    return *slot(b);
  }
  static void TearDownTestSuite() {
    slot(Backend::osmesa).reset();
    slot(Backend::egl).reset();
  }
};

TEST_P(RendererTest, OneBeadInTheTopViewLandsOnItsPixel) {
  // 200 px over 20 mm: 0.1 mm per pixel; bead at (5.05, 12.05) mm -> pixel centre (50.5, 79.5).
  auto s = test::snapshot({{5.05e-3, 12.05e-3, 1e-4 + 0.9e-3}});
  ViewSpec v;
  v.width = v.height = 200;
  Frame f = build_frame(s, v);
  f.lines.clear();  // the cell outline would pull the centroid
  Renderer& r = renderer(GetParam());
  for (int samples : {1, 4}) {
    const Image img = r.render(f, 200, 200, samples);
    const glm::vec2 c = centroid(img);
    EXPECT_NEAR(c.x, 50.5f, 1.0f) << samples;
    EXPECT_NEAR(c.y, 79.5f, 1.0f) << samples;
    // Centre pixel: the colour map at mid-height, lit head-on.
    expect_color(img, 50, 79, top_shade(f, colormap("viridis", 0.5f), f.spheres[0].centre, 5.05e-3f, 12.05e-3f));
    // Radius 5 px: 6 px away is background, 3 px away is bead.
    expect_color(img, 57, 79, glm::vec3(1.0f));
    EXPECT_LT(test::rgb(img, 53, 79)[0], 0.9f);
  }
}

TEST_P(RendererTest, OneBeadInTheSideViewLandsOnItsPixel) {
  // Side along y, 400 x 120 px: 0.05 mm per pixel, cell mid-height (z_cell + 0.9 mm) at y = 60.
  auto s = test::snapshot({{5e-3, 10e-3, 1e-4 + 0.5e-3}});
  ViewSpec v;
  v.view = ViewSpec::Projection::side;
  v.width = 400;
  v.height = 120;
  v.color_by = ViewSpec::ColorBy::fixed;
  v.color = "#d62728";
  const Frame f = build_frame(s, v);
  const Image img = renderer(GetParam()).render(f, 400, 120, 4);
  // The cell outline is drawn too; look only near the bead.
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 80; x < 120; ++x) {
      const auto c = test::rgb(img, x, y);
      if (c[0] > c[1] + 0.2f) {
        sx += x + 0.5;
        sy += y + 0.5;
        n += 1;
      }
    }
  ASSERT_GT(n, 100);
  EXPECT_NEAR(sx / n, 100.0, 1.0);
  EXPECT_NEAR(sy / n, 68.0, 1.0);
  // Pixel (100, 68) has its centre half a pixel (0.05 r) right of and below the bead centre.
  const glm::vec3 normal = glm::normalize(glm::vec3(0.05f, -0.05f, 1.0f));
  expect_color(img, 100, 68, shade(glm::vec3(parse_color("#d62728")), normal, f.lighting));
}

TEST_P(RendererTest, TheHigherBeadIsInFrontInTheTopView) {
  const glm::vec3 low(10.0e-3f, 10e-3f, 1e-4f + 0.6e-3f), high(10.5e-3f, 10e-3f, 1e-4f + 1.2e-3f);
  for (bool high_first : {false, true}) {
    auto s = high_first ? test::snapshot({{high.x, high.y, high.z}, {low.x, low.y, low.z}})
                        : test::snapshot({{low.x, low.y, low.z}, {high.x, high.y, high.z}});
    ViewSpec v;
    v.width = v.height = 200;
    const Frame f = build_frame(s, v);
    const Image img = renderer(GetParam()).render(f, 200, 200, 1);
    const glm::vec3 c_low = colormap("viridis", 0.1f / 0.8f), c_high = colormap("viridis", 0.7f / 0.8f);
    // Pixel (96, 99) (x = 9.65 mm) sees only the low bead; pixel (103, 99) (x = 10.35 mm) both,
    // and the high one is in front there.
    expect_color(img, 96, 99, top_shade(f, c_low, low, 9.65e-3f, 10.05e-3f));
    expect_color(img, 103, 99, top_shade(f, c_high, high, 10.35e-3f, 10.05e-3f));
  }
}

TEST_P(RendererTest, TheNearerBeadIsInFrontInTheSideView) {
  // Same x and z, different y: looking along +y the smaller y is nearer.
  auto s = test::snapshot({{5e-3, 15e-3, 1e-3}, {5e-3, 5e-3, 1e-3}});
  s.fields["domain"] = {0, 2};  // far one red, near one blue
  ViewSpec v;
  v.view = ViewSpec::Projection::side;
  v.width = 400;
  v.height = 120;
  v.color_by = ViewSpec::ColorBy::domain;
  const Image img = renderer(GetParam()).render(build_frame(s, v), 400, 120, 4);
  const auto c = test::rgb(img, 100, 60);
  EXPECT_GT(c[2], c[0] + 0.3f);  // blue wins
}

TEST_P(RendererTest, OverlaysAreDrawn) {
  auto s = test::snapshot({});
  ViewSpec v;
  v.width = 320;
  v.height = 240;
  v.overlay = "t = {t} s  B = {B} G";
  v.colorbar = true;
  v.scalebar = true;
  const Frame f = build_frame(s, v);
  Frame bare = f;
  bare.overlays = Overlays{};
  const Image with = renderer(GetParam()).render(f, 320, 240, 1);
  const Image without = renderer(GetParam()).render(bare, 320, 240, 1);
  auto dark_pixels = [](const Image& img, const Rect& r) {
    int n = 0;
    for (int y = r.y; y < r.bottom(); ++y)
      for (int x = r.x; x < r.right(); ++x) n += img.at(x, y)[0] < 128;
    return n;
  };
  const Layout L = layout_frame(f, 320, 240);
  ASSERT_TRUE(L.text && L.scalebar && L.colorbar);
  // Text, scale bar and the colour bar's title, each where the layout puts it.
  EXPECT_GT(dark_pixels(with, L.text->box), dark_pixels(without, L.text->box) + 20);
  EXPECT_GT(dark_pixels(with, L.scalebar->box), dark_pixels(without, L.scalebar->box) + 20);
  EXPECT_GT(dark_pixels(with, L.colorbar->title.box), dark_pixels(without, L.colorbar->title.box) + 20);
  // Colour bar: viridis purple near its bottom, right of the cell.
  bool found = false;
  const Rect& bar = L.colorbar->bar;
  EXPECT_GE(bar.x, L.scene().right());
  for (int y = bar.y + bar.h * 3 / 4; y < bar.bottom() && !found; ++y)
    for (int x = bar.x; x < bar.right() && !found; ++x) {
      const auto c = test::rgb(with, x, y);
      found = c[2] > 0.45f && c[1] < 0.2f && c[0] > 0.2f;
    }
  EXPECT_TRUE(found);
}

// Beads packed over the whole cell, red and without highlights, and every overlay in a pure
// blue ink: a pixel whose green and blue differ is overlay (ink over the white background, or
// the viridis gradient); bead, outline and background pixels have green = blue.
TEST_P(RendererTest, OverlaysStayBesideTheBeadsAndInsideTheImage) {
  struct Case {
    int w, h;
    ViewSpec::Projection view;
  };
  for (const Case& k : {Case{320, 320, ViewSpec::Projection::top}, Case{1280, 720, ViewSpec::Projection::top},
                        Case{960, 160, ViewSpec::Projection::side}}) {
    SCOPED_TRACE(std::to_string(k.w) + " x " + std::to_string(k.h));
    const bool side = k.view == ViewSpec::Projection::side;
    std::vector<std::array<double, 3>> pos;
    for (int i = 0; i < 20; ++i)
      if (side)
        for (double z : {0.5e-3, 1.3e-3}) pos.push_back({(i + 0.5) * 1e-3, 15e-3, 1e-4 + z});
      else
        for (int j = 0; j < 20; ++j) pos.push_back({(i + 0.5) * 1e-3, (j + 0.5) * 1e-3, 1e-4 + 0.9e-3});
    Frame f = build_frame(test::snapshot(pos), test::overlay_view(k.view, k.w, k.h));
    ASSERT_EQ(f.spheres.size(), pos.size());
    for (Sphere& sp : f.spheres) sp.color = glm::vec4(1.0f, 0.0f, 0.0f, 1.0f);
    f.lighting.specular = 0.0f;
    f.overlays.ink = glm::vec4(0.0f, 0.0f, 1.0f, 1.0f);
    const Layout L = layout_frame(f, k.w, k.h);
    ASSERT_TRUE(L.text && L.colorbar && L.scalebar);
    const Rect scene = L.scene();
    const Image img = renderer(GetParam()).render(f, k.w, k.h, 4);
    auto overlay = [&](int x, int y) {
      const auto c = test::rgb(img, x, y);
      return std::abs(c[1] - c[2]) > 0.08f;
    };
    auto bead = [&](int x, int y) {
      const auto c = test::rgb(img, x, y);
      return c[0] > c[1] + 0.3f;
    };
    int on_cell = 0, beside = 0, bead_in = 0, bead_out = 0, edge = 0;
    for (int y = 0; y < k.h; ++y)
      for (int x = 0; x < k.w; ++x) {
        const bool in = x >= scene.x && x < scene.right() && y >= scene.y && y < scene.bottom();
        if (overlay(x, y)) ++(in ? on_cell : beside);
        if (bead(x, y)) ++(in ? bead_in : bead_out);
        if (overlay(x, y) && (x == 0 || y == 0 || x == k.w - 1 || y == k.h - 1)) ++edge;
      }
    EXPECT_EQ(on_cell, 0) << "overlay pixels on the cell " << scene.x << "," << scene.y << " " << scene.w << "x"
                          << scene.h;
    EXPECT_GT(beside, 200) << "overlays drawn";
    EXPECT_EQ(edge, 0) << "overlay pixels on the image's border: cut off";
    EXPECT_EQ(bead_out, 0) << "bead pixels in the margins";
    // The beads fill the cell: all but the gaps between touching beads (a side view: two rows
    // in a window padded above and below).
    EXPECT_GT(bead_in, (side ? 0.5 : 0.7) * L.cell.w * L.cell.h);
    // Each part is drawn where the layout puts it: ink in the text's box, the gradient's
    // yellow end at the top of the bar, ink in the title's and the scale bar's boxes.
    auto ink_in = [&](const Rect& r) {
      int n = 0;
      for (int y = r.y; y < r.bottom(); ++y)
        for (int x = r.x; x < r.right(); ++x) n += overlay(x, y);
      return n;
    };
    EXPECT_GT(ink_in(L.text->box), 50);
    EXPECT_GT(ink_in(L.colorbar->title.box), 30);
    EXPECT_GT(ink_in(L.scalebar->box), 30);
    const auto top = test::rgb(img, L.colorbar->bar.x + L.colorbar->bar.w / 2, L.colorbar->bar.y);
    EXPECT_GT(top[1], 0.8f) << "viridis yellow at the top of the bar";
  }
}

TEST_P(RendererTest, PerspectiveViewDrawsSomething) {
  auto s = test::random_snapshot(30, 3);
  ViewSpec v;
  v.view = ViewSpec::Projection::perspective;
  v.width = 160;
  v.height = 120;
  const Image img = renderer(GetParam()).render(build_frame(s, v), 160, 120, 4);
  const glm::vec2 c = centroid(img);
  EXPECT_GT(c.x, 40);
  EXPECT_LT(c.x, 120);
}

TEST_P(RendererTest, ShaderCompileErrorsNameFileAndLine) {
  const GlApi& gl = renderer(GetParam()).context().gl();
  try {
    compile_shader(gl, GL_FRAGMENT_SHADER, "broken.frag",
                   "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1) +; }\n");
    FAIL() << "no error";
  } catch (const GlError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.frag:3"), std::string::npos) << e.what();
  }
}

TEST_P(RendererTest, ReportsItsBackend) {
  const GlContext& c = renderer(GetParam()).context();
  EXPECT_EQ(c.backend(), GetParam());
  EXPECT_NE(c.description().find(backend_name(GetParam())), std::string::npos);
  std::cout << c.description() << "\n";
}

INSTANTIATE_TEST_SUITE_P(Backends, RendererTest, ::testing::Values(Backend::osmesa, Backend::egl),
                         [](const ::testing::TestParamInfo<Backend>& p) { return std::string(backend_name(p.param)); });

}  // namespace
}  // namespace magbeads::render
