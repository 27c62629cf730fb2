// Frame building without GL: colours, selection (crop, slab), camera, overlays.
#include "render/frame.hpp"
#include "render/colormap.hpp"
#include "render_test_util.hpp"
#include "sim/model/params.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <string>

namespace magbeads::render {
namespace {

using sim::ViewSpec;

void expect_rgb(const glm::vec4& c, const glm::vec3& want, float tol = 1e-5f) {
  EXPECT_NEAR(c.r, want.r, tol);
  EXPECT_NEAR(c.g, want.g, tol);
  EXPECT_NEAR(c.b, want.b, tol);
}

// The default range is the range of centre heights the gap allows: a/2 above the cell
// bottom (a bead resting on it) to h - a/2 (a bead touching the lid).
TEST(FrameTest, HeightColoursHitTheColormapEndsAtFloorAndLid) {
  auto s = test::snapshot({{5e-3, 5e-3, 1e-4 + 0.5e-3}, {6e-3, 6e-3, 1e-4 + 1.3e-3}, {7e-3, 7e-3, 1e-4 + 0.9e-3}});
  ViewSpec v;
  const Frame f = build_frame(s, v);
  ASSERT_EQ(f.spheres.size(), 3u);
  expect_rgb(f.spheres[0].color, colormap("viridis", 0.0f));
  expect_rgb(f.spheres[1].color, colormap("viridis", 1.0f));
  expect_rgb(f.spheres[2].color, colormap("viridis", 0.5f));
  // The table's ends are matplotlib's first and last viridis entries.
  expect_rgb(f.spheres[0].color, {0.267004f, 0.004874f, 0.329415f});
  expect_rgb(f.spheres[1].color, {0.993248f, 0.906157f, 0.143936f});
  EXPECT_FLOAT_EQ(f.spheres[0].radius, 0.5e-3f);
}

TEST(FrameTest, HeightRangeIsFixedNotAutoRanged) {
  // Two beads close together in z: with a per-frame range they would span the whole map.
  auto s = test::snapshot({{5e-3, 5e-3, 1e-4 + 0.6e-3}, {6e-3, 6e-3, 1e-4 + 0.61e-3}});
  const Frame f = build_frame(s, ViewSpec{});
  expect_rgb(f.spheres[0].color, colormap("viridis", 0.1f / 0.8f), 1e-4f);
  ViewSpec v;
  v.color_range = {0.5e-3, 1.0e-3};
  v.colormap = "magma";
  const Frame g = build_frame(s, v);
  expect_rgb(g.spheres[0].color, colormap("magma", 0.2f), 1e-4f);
}

TEST(FrameTest, DomainColoursFollowFig9) {
  auto s = test::snapshot({{1e-3, 1e-3, 1e-3}, {2e-3, 1e-3, 1e-3}, {3e-3, 1e-3, 1e-3}, {4e-3, 1e-3, 1e-3}});
  s.fields["domain"] = {0, 1, 2, -1};
  ViewSpec v;
  v.color_by = ViewSpec::ColorBy::domain;
  const Frame f = build_frame(s, v);
  ASSERT_EQ(f.spheres.size(), 4u);
  EXPECT_GT(f.spheres[0].color.r, 0.8f);  // red
  EXPECT_LT(f.spheres[0].color.g, 0.3f);
  EXPECT_GT(f.spheres[1].color.g, 0.6f);  // green
  EXPECT_LT(f.spheres[1].color.r, 0.3f);
  EXPECT_GT(f.spheres[2].color.b, 0.8f);  // blue
  EXPECT_LT(f.spheres[2].color.r, 0.3f);
  expect_rgb(f.spheres[3].color, missing_color());
  // No domain field at all: everything grey.
  s.fields.clear();
  for (const Sphere& sp : build_frame(s, v).spheres) expect_rgb(sp.color, missing_color());
}

TEST(FrameTest, ChainIdsGetStableCategoricalColours) {
  auto s = test::snapshot({{1e-3, 1e-3, 1e-3}, {2e-3, 1e-3, 1e-3}, {3e-3, 1e-3, 1e-3}, {4e-3, 1e-3, 1e-3}});
  s.fields["chain"] = {7, 7, 8, -1};
  ViewSpec v;
  v.color_by = ViewSpec::ColorBy::chain;
  const Frame f = build_frame(s, v);
  expect_rgb(f.spheres[0].color, glm::vec3(f.spheres[1].color));
  expect_rgb(f.spheres[0].color, categorical_color(7));
  expect_rgb(f.spheres[3].color, missing_color());
  int distinct = 0;
  for (int id = 0; id < 10; ++id) distinct += categorical_color(id) != categorical_color(id + 1);
  EXPECT_GE(distinct, 7);
}

TEST(FrameTest, SpeedFixedAndFieldColours) {
  auto s = test::snapshot({{1e-3, 1e-3, 1e-3}, {2e-3, 1e-3, 1e-3}});
  s.vel = {{0, 0, 0}, {0.03, 0.0, 0.04}};  // |v| = 0.05 = top of the default range
  ViewSpec v;
  v.color_by = ViewSpec::ColorBy::speed;
  Frame f = build_frame(s, v);
  expect_rgb(f.spheres[0].color, colormap("viridis", 0.0f));
  expect_rgb(f.spheres[1].color, colormap("viridis", 1.0f));
  v.color_by = ViewSpec::ColorBy::fixed;
  v.color = "#ff8000";
  f = build_frame(s, v);
  expect_rgb(f.spheres[0].color, {1.0f, 128 / 255.0f, 0.0f});
  v.color_by = ViewSpec::ColorBy::field;
  v.field = "energy";
  EXPECT_THROW(build_frame(s, v), std::invalid_argument);
  s.fields["energy"] = {0.25, 1.0};
  f = build_frame(s, v);
  expect_rgb(f.spheres[0].color, colormap("viridis", 0.25f));
}

TEST(FrameTest, CropExcludesBeadsOutsideTheWindow) {
  auto s = test::snapshot({{10e-3, 10e-3, 1e-3}, {2e-3, 2e-3, 1e-3}, {17e-3, 10e-3, 1e-3}, {15.3e-3, 10e-3, 1e-3}});
  ViewSpec v;
  v.crop = {5e-3, 5e-3, 15e-3, 15e-3};
  v.width = v.height = 100;
  const Frame f = build_frame(s, v);
  // Inside, far outside, and partly inside (centre within a radius of the edge).
  ASSERT_EQ(f.spheres.size(), 2u);
  EXPECT_FLOAT_EQ(f.spheres[0].centre.x, 10e-3f);
  EXPECT_FLOAT_EQ(f.spheres[1].centre.x, 15.3e-3f);
  // The camera sees exactly the crop window.
  const glm::vec3 corner = f.camera.to_pixel({5e-3f, 15e-3f, 1e-3f}, 100, 100);
  EXPECT_NEAR(corner.x, 0.0f, 1e-3f);
  EXPECT_NEAR(corner.y, 0.0f, 1e-3f);
}

TEST(FrameTest, SlabSelectsAlongTheViewingAxis) {
  auto s = test::snapshot({{10e-3, 2e-3, 1e-3}, {10e-3, 9e-3, 1e-3}, {10e-3, 16e-3, 1e-3}});
  ViewSpec v;
  v.view = ViewSpec::Projection::side;
  v.slab = {5e-3, 12e-3};
  Frame f = build_frame(s, v);
  ASSERT_EQ(f.spheres.size(), 1u);
  EXPECT_FLOAT_EQ(f.spheres[0].centre.y, 9e-3f);
  // Along x instead: all three share x = 10 mm, inside [5, 12] mm.
  v.side_axis = 'x';
  f = build_frame(s, v);
  EXPECT_EQ(f.spheres.size(), 3u);
  v.slab = {11e-3, 12e-3};
  EXPECT_EQ(build_frame(s, v).spheres.size(), 0u);
}

TEST(FrameTest, SideViewLooksAlongYWithXRightAndZUp) {
  auto s = test::snapshot({});
  ViewSpec v;
  v.view = ViewSpec::Projection::side;
  v.width = 400;
  v.height = 120;
  const Frame f = build_frame(s, v);
  const glm::vec3 left = f.camera.to_pixel({2e-3f, 10e-3f, 1e-4f + 0.9e-3f}, 400, 120);
  const glm::vec3 high = f.camera.to_pixel({2e-3f, 10e-3f, 1e-4f + 1.4e-3f}, 400, 120);
  EXPECT_NEAR(left.x, 40.0f, 1e-2f);  // 20 mm over 400 px
  EXPECT_NEAR(left.y, 60.0f, 1e-2f);  // cell mid-height at the image centre
  EXPECT_NEAR(high.y, 50.0f, 1e-2f);  // 0.5 mm higher = 10 px up
  // Nearer the camera (smaller y) means smaller depth.
  EXPECT_LT(f.camera.to_pixel({2e-3f, 1e-3f, 1e-3f}, 400, 120).z,
            f.camera.to_pixel({2e-3f, 19e-3f, 1e-3f}, 400, 120).z);
}

TEST(FrameTest, OverlaysAreDescribed) {
  auto s = test::snapshot({});
  ViewSpec v;
  v.colorbar = true;
  v.scalebar = true;
  v.overlay = "t = {t} s  B = {B} G";
  const Frame f = build_frame(s, v);
  EXPECT_EQ(f.overlays.text, "t = 1.23 s  B = 300 G");
  ASSERT_TRUE(f.overlays.colorbar);
  EXPECT_FLOAT_EQ(f.overlays.colorbar->hi, 1.3f);
  ASSERT_TRUE(f.overlays.scalebar);
  EXPECT_FLOAT_EQ(f.overlays.scalebar->length, 5e-3f);  // a nice length near 20 mm / 5
  EXPECT_EQ(f.overlays.scalebar->label, "5 mm");
  EXPECT_EQ(f.lines.size(), 4u);
}

TEST(FrameTest, BadViewsThrowWithTheViewName) {
  auto s = test::snapshot({});
  ViewSpec v;
  v.name = "overview";
  v.colormap = "jet";
  try {
    build_frame(s, v);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("overview"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("jet"), std::string::npos);
  }
  v.colormap = "viridis";
  v.crop = {1, 2, 3};
  EXPECT_THROW(build_frame(s, v), std::invalid_argument);
  v.crop.clear();
  v.background = "#12345";
  EXPECT_THROW(build_frame(s, v), std::invalid_argument);
}

TEST(FrameTest, ParsesColours) {
  EXPECT_EQ(parse_color("#ffffff"), glm::vec4(1.0f));
  EXPECT_EQ(parse_color("#000"), glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(parse_color("#00000080").a, 128 / 255.0f);
  EXPECT_EQ(parse_color("white"), glm::vec4(1.0f));
  EXPECT_THROW(parse_color("ffffff"), std::invalid_argument);
  // Every name of the one list (sim/model/params.hpp) is drawn as its RGBA, whatever its case;
  // a name not in it is refused.
  for (const sim::NamedColor& n : sim::kColorNames) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "#%08x", n.rgba);
    EXPECT_EQ(parse_color(n.name), parse_color(hex)) << n.name;
    std::string upper = n.name;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    EXPECT_EQ(parse_color(upper), parse_color(hex)) << upper;
  }
  EXPECT_EQ(parse_color("transparent").a, 0.0f);
  EXPECT_THROW(parse_color("purple"), std::invalid_argument);
}

}  // namespace
}  // namespace magbeads::render
