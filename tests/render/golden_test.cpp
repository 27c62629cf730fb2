// Golden images compared with a tolerance: foreground coverage first, then the mean squared
// difference.  Both GL backends must match the same golden.  Most are about 160 x 120; the
// overlay cases are a small (320 x 320) and a large (1280 x 720) frame of a top and a side
// view with text, colour bar and scale bar laid out beside the cell.
//
// Regenerate after an intended change:  MAGBEADS_UPDATE_GOLDEN=1 ctest -L render -R Golden
// (writes tests/data/golden/*.png in the source tree; look at them before committing).
// On a mismatch the rendered image is written beside the test binary as <name>.actual.png.
#include "render/frame.hpp"
#include "render/renderer.hpp"
#include "render_test_util.hpp"
#include "sim/model/params.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>

namespace magbeads::render {
namespace {

using sim::ViewSpec;

struct GoldenCase {
  std::string name;
  std::function<Frame()> frame;
  int width = 160;
  int height = 120;
};

// A top or side view of 250 beads at width x height with every overlay.
GoldenCase overlay_case(const std::string& name, ViewSpec::Projection view, int width, int height) {
  return {name, [=] { return build_frame(test::random_snapshot(250, 5), test::overlay_view(view, width, height)); },
          width, height};
}

// Tolerances: coverage within 1 % of the image, RMS difference below 6 grey levels.
constexpr double coverage_tolerance = 0.01;
constexpr double mse_tolerance = 36.0;

std::vector<GoldenCase> cases() {
  return {
      {"top_height",
       [] {
         ViewSpec v;
         v.width = 160;
         v.height = 120;
         return build_frame(test::random_snapshot(60, 1), v);
       }},
      {"top_crop_domain_overlays",
       [] {
         ViewSpec v;
         v.width = 160;
         v.height = 120;
         v.crop = {4e-3, 4e-3, 12e-3, 10e-3};
         v.color_by = ViewSpec::ColorBy::domain;
         v.background = "#202020";
         v.scalebar = true;
         v.overlay = "t = {t} s";
         return build_frame(test::random_snapshot(60, 2), v);
       }},
      {"side_chain",
       [] {
         ViewSpec v;
         v.view = ViewSpec::Projection::side;
         v.width = 160;
         v.height = 40;
         v.color_by = ViewSpec::ColorBy::chain;
         v.slab = {5e-3, 15e-3};
         return build_frame(test::random_snapshot(60, 3), v);
       },
       160, 40},
      {"perspective_height_colorbar",
       [] {
         ViewSpec v;
         v.view = ViewSpec::Projection::perspective;
         v.width = 160;
         v.height = 120;
         v.colormap = "magma";
         v.colorbar = true;
         return build_frame(test::random_snapshot(60, 4), v);
       }},
      overlay_case("top_overlays_small", ViewSpec::Projection::top, 320, 320),
      overlay_case("top_overlays_large", ViewSpec::Projection::top, 1280, 720),
      overlay_case("side_overlays_small", ViewSpec::Projection::side, 320, 320),
      overlay_case("side_overlays_large", ViewSpec::Projection::side, 1280, 720),
  };
}

std::filesystem::path golden_path(const std::string& name) {
  return std::filesystem::path(MAGBEADS_SOURCE_DIR) / "tests" / "data" / "golden" / (name + ".png");
}

std::array<std::uint8_t, 3> background_of(const Frame& f) {
  auto c = [](float v) { return static_cast<std::uint8_t>(std::lround(v * 255.0f)); };
  return {c(f.background.r), c(f.background.g), c(f.background.b)};
}

void check_golden(const GoldenCase& gc, const Image& img, const std::string& tag) {
  const auto path = golden_path(gc.name);
  const char* update = std::getenv("MAGBEADS_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    std::filesystem::create_directories(path.parent_path());
    write_png(path.string(), img);
    std::cout << "updated " << path << "\n";
    return;
  }
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " missing; run with MAGBEADS_UPDATE_GOLDEN=1";
  const Image golden = read_png(path.string());
  const Frame f = gc.frame();
  const ImageDiff d = compare_images(img, golden, background_of(f));
  const bool ok = std::abs(d.coverage_a - d.coverage_b) <= coverage_tolerance && d.mse <= mse_tolerance;
  if (!ok) write_png(gc.name + "." + tag + ".actual.png", img);
  EXPECT_NEAR(d.coverage_a, d.coverage_b, coverage_tolerance) << gc.name << " (" << tag << ") foreground coverage";
  EXPECT_LE(d.mse, mse_tolerance) << gc.name << " (" << tag << ") mean squared difference";
  EXPECT_GT(d.coverage_b, 0.01) << "golden " << gc.name << " is nearly empty";
}

TEST(GoldenTest, OsmesaMatchesTheGoldens) {
  Renderer r(Backend::osmesa, false);
  for (const GoldenCase& gc : cases()) {
    const Frame f = gc.frame();
    check_golden(gc, r.render(f, gc.width, gc.height, 4), "osmesa");
  }
}

TEST(GoldenTest, BothBackendsRenderTheSameImages) {
  // Both contexts in one process, used in turn: the images must agree with each other (and,
  // through the test above, with the goldens).
  Renderer osmesa(Backend::osmesa, false);
  Renderer egl(Backend::egl, false);
  for (const GoldenCase& gc : cases()) {
    const Frame f = gc.frame();
    const Image a = osmesa.render(f, gc.width, gc.height, 4);
    const Image b = egl.render(f, gc.width, gc.height, 4);
    const ImageDiff d = compare_images(a, b, background_of(f));
    EXPECT_NEAR(d.coverage_a, d.coverage_b, coverage_tolerance) << gc.name;
    EXPECT_LE(d.mse, mse_tolerance) << gc.name;
    const char* update = std::getenv("MAGBEADS_UPDATE_GOLDEN");
    if (!(update && std::string(update) == "1")) {
      const ImageDiff g = compare_images(b, read_png(golden_path(gc.name).string()), background_of(f));
      EXPECT_LE(g.mse, mse_tolerance) << gc.name << " (egl vs golden)";
    }
  }
}

}  // namespace
}  // namespace magbeads::render
