// Where the cell image and its overlays go (no GL): every overlay inside the image and beside
// the cell, never on it; the cell keeps the camera window's aspect and does not move with the
// text's width; frames without overlays fill the image.
#include "render/layout.hpp"
#include "render/frame.hpp"
#include "render_test_util.hpp"
#include "sim/model/params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <vector>

namespace magbeads::render {

std::ostream& operator<<(std::ostream& os, const Rect& r) {
  return os << "[" << r.x << ", " << r.y << " " << r.w << " x " << r.h << "]";
}

namespace {

using sim::ViewSpec;

struct Size {
  int w, h;
  ViewSpec::Projection view;
};

// The three sizes the layout must serve: a small and a wide-screen top view, a wide side view.
const std::vector<Size> sizes = {
    {320, 320, ViewSpec::Projection::top},
    {1280, 720, ViewSpec::Projection::top},
    {960, 160, ViewSpec::Projection::side},
};

ViewSpec with_overlays(const Size& s) { return test::overlay_view(s.view, s.w, s.h); }

// Every box that overlays draw into, named.
std::vector<std::pair<std::string, Rect>> overlay_boxes(const Layout& L) {
  std::vector<std::pair<std::string, Rect>> boxes;
  if (L.text) boxes.push_back({"text", L.text->box});
  if (L.scalebar) {
    boxes.push_back({"scale bar", L.scalebar->bar});
    boxes.push_back({"scale-bar label", L.scalebar->label.box});
  }
  if (L.colorbar) {
    boxes.push_back({"colour bar", L.colorbar->bar.grown(1)});  // with its frame
    boxes.push_back({"colour-bar top label", L.colorbar->hi.box});
    boxes.push_back({"colour-bar bottom label", L.colorbar->lo.box});
    boxes.push_back({"colour-bar title", L.colorbar->title.box});
  }
  return boxes;
}

TEST(LayoutTest, OverlaysLieInsideTheImageAndBesideTheCell) {
  for (const Size& s : sizes) {
    const Frame f = build_frame(test::random_snapshot(60, 1), with_overlays(s));
    const Layout L = layout_frame(f, s.w, s.h);
    SCOPED_TRACE(std::to_string(s.w) + " x " + std::to_string(s.h));
    ASSERT_TRUE(L.text && L.colorbar && L.scalebar);
    const Rect image{0, 0, s.w, s.h};
    ASSERT_FALSE(L.cell.empty());
    EXPECT_TRUE(image.contains(L.scene())) << L.scene();
    const auto boxes = overlay_boxes(L);
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const auto& [name, box] = boxes[i];
      EXPECT_FALSE(box.empty()) << name;
      EXPECT_TRUE(image.contains(box)) << name << " " << box << " leaves the image";
      EXPECT_FALSE(box.intersects(L.scene())) << name << " " << box << " covers the cell " << L.scene();
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_FALSE(box.intersects(boxes[j].second))
            << name << " " << box << " meets " << boxes[j].first << " " << boxes[j].second;
    }
    // Where the spec puts them: text above the cell, colour bar right of it, scale bar below.
    EXPECT_LE(L.text->box.bottom(), L.scene().y);
    EXPECT_GE(L.colorbar->box.x, L.scene().right());
    EXPECT_GE(L.scalebar->box.y, L.scene().bottom());
    // The colour bar is as tall as the cell.
    EXPECT_EQ(L.colorbar->bar.y - 1, L.cell.y);
    EXPECT_EQ(L.colorbar->bar.bottom() + 1, L.cell.bottom());
    // Margins take at most 40 % of each side: the cell keeps most of the image.
    // (the cell, fitted at its aspect, reaches them on one side).
    EXPECT_TRUE(L.cell.w >= 0.6 * s.w - 1 || L.cell.h >= 0.6 * s.h - 1) << L.cell;
  }
}

TEST(LayoutTest, TheCellKeepsTheCameraWindowsAspect) {
  for (const Size& s : sizes) {
    const Frame f = build_frame(test::random_snapshot(60, 1), with_overlays(s));
    const Layout L = layout_frame(f, s.w, s.h);
    SCOPED_TRACE(std::to_string(s.w) + " x " + std::to_string(s.h));
    const double aspect = static_cast<double>(f.camera.half_width) / f.camera.half_height;
    // Within rounding: one pixel on the shorter side.
    EXPECT_NEAR(L.cell.w, L.cell.h * aspect, std::max(1.0, aspect)) << L.cell;
  }
}

TEST(LayoutTest, TheCellDoesNotMoveWhenTheTextGetsWider) {
  for (const Size& s : sizes) {
    SCOPED_TRACE(std::to_string(s.w) + " x " + std::to_string(s.h));
    const auto s1 = test::random_snapshot(60, 1);
    Frame a = build_frame(s1, with_overlays(s));
    Frame b = a;
    a.overlays.text = "t = 1 s";
    b.overlays.text = "t = 100.00 s";
    const Layout la = layout_frame(a, s.w, s.h), lb = layout_frame(b, s.w, s.h);
    EXPECT_EQ(la.cell.x, lb.cell.x);
    EXPECT_EQ(la.cell.y, lb.cell.y);
    EXPECT_EQ(la.cell.w, lb.cell.w);
    EXPECT_EQ(la.cell.h, lb.cell.h);
    EXPECT_LT(la.text->box.w, lb.text->box.w);
    EXPECT_EQ(la.colorbar->box.x, lb.colorbar->box.x);
  }
}

TEST(LayoutTest, ATextWiderThanTheImageIsSetSmallerAndStaysInside) {
  const Size s{320, 320, ViewSpec::Projection::top};
  Frame f = build_frame(test::random_snapshot(60, 1), with_overlays(s));
  f.overlays.text = "t = 123.45 s   B = 300 G   a rather long caption that cannot fit";
  const Layout L = layout_frame(f, s.w, s.h);
  ASSERT_TRUE(L.text);
  EXPECT_LT(L.text->px, L.font_px);
  EXPECT_TRUE((Rect{0, 0, s.w, s.h}).contains(L.text->box)) << L.text->box;
  EXPECT_FALSE(L.text->box.intersects(L.scene()));
}

TEST(LayoutTest, AFrameWithoutOverlaysFillsTheImage) {
  for (const Size& s : sizes) {
    ViewSpec v;
    v.view = s.view;
    v.width = s.w;
    v.height = s.h;
    const Frame f = build_frame(test::random_snapshot(60, 1), v);
    const Layout L = layout_frame(f, s.w, s.h);
    EXPECT_EQ(L.cell.x, 0);
    EXPECT_EQ(L.cell.y, 0);
    EXPECT_EQ(L.cell.w, s.w);
    EXPECT_EQ(L.cell.h, s.h);
    EXPECT_EQ(L.bleed, 0);
    EXPECT_FALSE(L.text || L.colorbar || L.scalebar);
  }
}

TEST(LayoutTest, APerspectiveViewFillsWhatTheMarginsLeave) {
  ViewSpec v;
  v.view = ViewSpec::Projection::perspective;
  v.width = 640;
  v.height = 480;
  v.colorbar = true;
  v.overlay = "t = {t} s";
  const Frame f = build_frame(test::random_snapshot(60, 1), v);
  const Layout L = layout_frame(f, 640, 480);
  ASSERT_TRUE(L.colorbar && L.text);
  EXPECT_FALSE(L.scalebar);  // orthographic views only
  const Rect image{0, 0, 640, 480};
  for (const auto& [name, box] : overlay_boxes(L)) {
    EXPECT_TRUE(image.contains(box)) << name << " " << box;
    EXPECT_FALSE(box.intersects(L.scene())) << name << " " << box;
  }
  EXPECT_GE(L.cell.w, 0.6 * 640);
  EXPECT_GE(L.cell.h, 0.6 * 480);
}

TEST(LayoutTest, EveryImageSizeFrom320UpKeepsOverlaysOffTheCellAndApart) {
  for (const ViewSpec::Projection view : {ViewSpec::Projection::top, ViewSpec::Projection::side})
    for (int w = 320; w <= 2000; w += 73)
      for (int h : {160, 240, 320, 480, 720, 1080}) {
        const Size s{w, h, view};
        const Frame f = build_frame(test::random_snapshot(20, 1), with_overlays(s));
        const Layout L = layout_frame(f, w, h);
        const Rect image{0, 0, w, h};
        ASSERT_FALSE(L.cell.empty()) << w << " x " << h;
        ASSERT_TRUE(image.contains(L.scene())) << w << " x " << h;
        const auto boxes = overlay_boxes(L);
        for (std::size_t i = 0; i < boxes.size(); ++i) {
          const auto& [name, box] = boxes[i];
          ASSERT_TRUE(image.contains(box)) << name << " " << box << " in " << w << " x " << h;
          ASSERT_FALSE(box.intersects(L.scene())) << name << " " << box << " in " << w << " x " << h;
          for (std::size_t j = 0; j < i; ++j)
            ASSERT_FALSE(box.intersects(boxes[j].second))
                << name << " meets " << boxes[j].first << " in " << w << " x " << h;
        }
      }
}

}  // namespace
}  // namespace magbeads::render
