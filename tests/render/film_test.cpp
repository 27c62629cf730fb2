// Films: the page grid shared with `magbeads panel`, strip charts, a film's frames (with a golden
// image), its segments and resume, and films made afterwards from a run's snapshots.
#include "movie_probe.hpp"
#include "render/chart.hpp"
#include "render/filmer.hpp"
#include "render/frame.hpp"
#include "render/image.hpp"
#include "render/page.hpp"
#include "render/video.hpp"
#include "render_test_util.hpp"
#include "sim/io/scene.hpp"
#include "sim/model/params.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

namespace magbeads::render {
namespace {

namespace fs = std::filesystem;

// --- The page grid.

// The layout of examples/panel/top_and_side.yaml: a top view over a short side band.  Each row
// is as tall as its own panel, so nothing is left blank below the band.
TEST(PageTest, EachRowIsAsTallAsItsTallestPanel) {
  const PageLayout L = layout_page({{480, 420, "(a) top"}, {480, 120, "(b) side"}}, 1, 8, 16);
  const int strip = 16 * 3 / 2;
  EXPECT_EQ(L.width, 8 + 480 + 8);
  EXPECT_EQ(L.height, 8 + strip + 420 + 8 + strip + 120 + 8);
  EXPECT_EQ(L.images[1].bottom(), L.height - 8);
}

TEST(PageTest, ColumnsTakeTheirWidestPanel) {
  // Two columns, three panels: the third goes under the first.
  const PageLayout L = layout_page({{100, 100, "a"}, {50, 100, "b"}, {200, 40, "c"}}, 2, 10, 16);
  EXPECT_EQ(L.columns, 2);
  EXPECT_EQ(L.width, 10 + 200 + 10 + 50 + 10);
  EXPECT_EQ(L.images[2].x, 10);
  EXPECT_EQ(L.images[1].x, 10 + 200 + 10);
  EXPECT_EQ(L.height, 10 + (24 + 100) + 10 + (24 + 40) + 10);
}

TEST(PageTest, APanelSpanningRowsSitsBesideTheOthersAndNothingOverlaps) {
  const std::vector<PageCell> cells = {
      {640, 640, "top view", 3, 1}, {600, 120, "side"}, {600, 220, "field"}, {600, 220, "lid fraction"}};
  const PageLayout L = layout_page(cells, 2, 8, 18, 1280, 720, true);
  EXPECT_EQ(L.width, 1280);
  EXPECT_EQ(L.height, 720);
  EXPECT_LT(L.images[0].right(), L.images[1].x);  // the top view left of the others
  EXPECT_LT(L.images[1].bottom(), L.images[2].y);
  EXPECT_LT(L.images[2].bottom(), L.images[3].y);
  const Rect page{0, 0, L.width, L.height};
  for (std::size_t i = 0; i < cells.size(); ++i) {
    EXPECT_TRUE(page.contains(L.images[i])) << i;
    ASSERT_TRUE(L.labels[i]) << i;
    EXPECT_TRUE(L.areas[i].contains(L.labels[i]->box)) << i << " label whole inside its panel";
    EXPECT_FALSE(L.labels[i]->box.intersects(L.images[i])) << i;
    for (std::size_t j = 0; j < i; ++j) EXPECT_FALSE(L.areas[i].intersects(L.areas[j])) << i << " " << j;
  }
}

TEST(PageTest, ALabelWiderThanItsImageWidensTheColumnAndStaysWhole) {
  const std::string label = "a label much wider than the small image below it";
  const PageLayout L = layout_page({{40, 40, label}}, 1, 4, 16);
  ASSERT_TRUE(L.labels[0]);
  EXPECT_GE(L.labels[0]->box.x, 0);
  EXPECT_LE(L.labels[0]->box.right(), L.width);
  EXPECT_GT(L.width, 100);
}

TEST(PageTest, ItsOwnSizeIsMadeEvenAndAGivenSizeMustHoldTheGrid) {
  const PageLayout odd = layout_page({{101, 51, ""}}, 1, 4, 16, 0, 0, true);
  EXPECT_EQ(odd.width % 2, 0);
  EXPECT_EQ(odd.height % 2, 0);
  EXPECT_THROW(layout_page({{300, 300, ""}}, 1, 4, 16, 200, 200), std::invalid_argument);
  const PageLayout big = layout_page({{100, 100, ""}}, 1, 0, 16, 300, 200);
  EXPECT_EQ(big.images[0].x, 100);  // centred
  EXPECT_EQ(big.images[0].y, 50);
}

// A panel or film gives every view the largest view's overlay font: the side band of
// examples/panel/top_and_side.yaml then sets its scale bar's label as large as the top view's.
TEST(PageTest, ViewsOfAPageShareTheirOverlayFont) {
  sim::ViewSpec top = test::overlay_view(sim::ViewSpec::Projection::top, 480, 420);
  sim::ViewSpec side = test::overlay_view(sim::ViewSpec::Projection::side, 480, 120);
  side.overlay.clear();
  side.colorbar = false;
  const sim::Snapshot s = test::random_snapshot(60, 2);
  Frame a = build_frame(s, top), b = build_frame(s, side);
  a.overlays.font_px = b.overlays.font_px =
      static_cast<float>(std::max(default_font_px(480, 420), default_font_px(480, 120)));
  const Layout la = layout_frame(a, 480, 420), lb = layout_frame(b, 480, 120);
  ASSERT_TRUE(la.scalebar && lb.scalebar);
  EXPECT_EQ(lb.scalebar->label.px, la.scalebar->label.px);
  EXPECT_GT(la.scalebar->label.px, default_font_px(480, 120));
}

// --- Strip charts.

TEST(ChartTest, TicksAreRoundNumbersWithinTheRange) {
  EXPECT_EQ(nice_ticks(0, 300, 4), (std::vector<double>{0, 100, 200, 300}));
  EXPECT_EQ(nice_ticks(0, 1, 4), (std::vector<double>{0, 0.5, 1}));
  EXPECT_EQ(nice_ticks(0, 2, 6), (std::vector<double>{0, 0.5, 1, 1.5, 2}));
  const std::vector<double> t = nice_ticks(0.13, 0.87, 3);
  ASSERT_FALSE(t.empty());
  for (double v : t) {
    EXPECT_GE(v, 0.13);
    EXPECT_LE(v, 0.87);
  }
  EXPECT_TRUE(nice_ticks(1, 1, 4).empty());
}

TEST(ChartTest, UnitsComeFromTheColumnsSuffix) {
  EXPECT_EQ(chart_unit("B_T").title, "B [G]");
  EXPECT_DOUBLE_EQ(chart_unit("B_T").scale, 1e4);
  EXPECT_EQ(chart_unit("dz_m").title, "dz [mm]");
  EXPECT_EQ(chart_unit("E_k_J").title, "E_k [J]");
  EXPECT_EQ(chart_unit("lid_fraction").title, "lid_fraction");
}

TEST(ChartTest, EveryTextLiesWholeInsideTheChartAndOffThePlot) {
  for (const auto& [w, h] : {std::pair{600, 220}, std::pair{320, 100}, std::pair{200, 60}, std::pair{1200, 400}}) {
    ChartStyle st;
    st.column = "B_T";
    st.t1 = 2.0;
    st.hi = 0.03;
    const ChartLayout L = layout_chart(st, w, h);
    const Rect chart{0, 0, w, h};
    EXPECT_GE(L.plot.w, 16) << w << "x" << h;
    EXPECT_GE(L.x_ticks.size(), 2u) << w << "x" << h;
    if (h >= 100) {
      EXPECT_GE(L.y_ticks.size(), 2u) << w << "x" << h;  // fewer where labels would touch
    }
    EXPECT_GE(L.y_ticks.size(), 1u) << w << "x" << h;
    for (std::size_t i = 0; i < L.texts.size(); ++i) {
      const TextPlacement& t = L.texts[i];
      EXPECT_TRUE(chart.contains(t.box)) << w << "x" << h << " \"" << t.text << "\"";
      EXPECT_FALSE(t.box.intersects(L.plot)) << w << "x" << h << " \"" << t.text << "\"";
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_FALSE(t.box.intersects(L.texts[j].box)) << "\"" << t.text << "\" on \"" << L.texts[j].text << "\"";
    }
  }
}

// A rising line: at half time the curve fills the left half of the plot and nothing of it is
// right of the cursor; the axes and labels do not change between frames.
TEST(ChartTest, ThePastIsDrawnTheFutureNotAndTheAxesStayPut) {
  ChartStyle st;
  st.column = "epsilon";
  st.t1 = 1.0;
  st.hi = 1.0;
  st.curve = {0.0f, 0.0f, 1.0f, 1.0f};
  st.cursor = {1.0f, 0.0f, 0.0f, 1.0f};
  Series s;
  for (int k = 0; k <= 100; ++k) {
    s.t.push_back(k * 0.01);
    s.v.push_back(k * 0.01);
  }
  StripChart chart(st, 400, 160);
  Image early, late;
  chart.draw(s, 0.5, early);
  const Rect& P = chart.layout().plot;
  auto blue = [](const Image& img, int x0, int x1, int y0, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const std::uint8_t* p = img.at(x, y);
        n += p[2] > 150 && p[0] < 100 && p[1] < 100;
      }
    return n;
  };
  const int mid = P.x + P.w / 2;
  EXPECT_GT(blue(early, P.x, mid - 2, P.y, P.bottom()), P.w / 4) << "the past is drawn";
  EXPECT_EQ(blue(early, mid + 3, P.right(), P.y, P.bottom()), 0) << "the future is not";
  int red = 0;
  for (int y = P.y; y < P.bottom(); ++y) red += early.at(mid, y)[0] > 150 && early.at(mid, y)[2] < 150;
  EXPECT_GT(red, P.h / 2) << "the cursor is at t";
  chart.draw(s, 1.0, late);
  EXPECT_GT(blue(late, mid + 3, P.right() - 3, P.y, P.bottom()), P.w / 4);
  int changed_outside = 0;
  for (int y = 0; y < late.height; ++y)
    for (int x = 0; x < late.width; ++x)
      if (!P.grown(4).contains({x, y, 1, 1})) changed_outside += early.at(x, y)[0] != late.at(x, y)[0];
  EXPECT_EQ(changed_outside, 0) << "the axes and labels are the same in every frame";
}

TEST(ChartTest, SeriesTableReadsTheColumnsAskedForByHeader) {
  SeriesTable t({"B_T", "lid_fraction"});
  t.add_row("t_s,B_T,epsilon", "0.5,0.015,2");
  t.add_row("t_s,B_T,epsilon", "1,0.03,3");
  t.add_row("t_s,B_T,lid_fraction", "1,0.03,nan");  // B_T: taken from the first file only
  t.add_row("t_s,B_T,epsilon", "1.5,0.03");         // a torn line: skipped
  t.add_row("t_s,B_T,epsilon", "2,0.04,3");
  EXPECT_EQ(t.series("B_T").t, (std::vector<double>{0.5, 1, 2}));
  EXPECT_EQ(t.series("B_T").v, (std::vector<double>{0.015, 0.03, 0.04}));
  ASSERT_EQ(t.series("lid_fraction").v.size(), 1u);
  EXPECT_TRUE(std::isnan(t.series("lid_fraction").v[0]));
  EXPECT_TRUE(t.series("epsilon").t.empty());
}

// --- The movies' colour conversion.

// RGBA -> yuv420p, BT.601 limited range: the primaries, white and black of the standard, and the
// chroma of a 2 x 2 block as the mean of its four pixels.
TEST(ColourTest, RgbaToYuv420pIsBt601LimitedRange) {
  Image img(4, 2, {0, 0, 0, 255});
  const std::array<std::array<std::uint8_t, 3>, 4> top = {{{255, 255, 255}, {255, 255, 255}, {255, 0, 0}, {0, 0, 255}}};
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 2; ++y)
      for (int k = 0; k < 3; ++k) img.at(x, y)[k] = y == 0 || x < 2 ? top[static_cast<std::size_t>(x)][k] : 0;
  std::uint8_t Y[8], U[2], V[2];
  rgba_to_yuv420p(img, Y, 4, U, 2, V, 2);
  EXPECT_EQ(Y[0], 235);  // white
  EXPECT_EQ(Y[6], 16);   // black
  EXPECT_EQ(Y[2], 82);   // red: 16 + 65.5
  EXPECT_EQ(Y[3], 41);   // blue: 16 + 25
  EXPECT_EQ(U[0], 128);  // a white block has no chroma
  EXPECT_EQ(V[0], 128);
  // The second block: red, blue and two black pixels: the mean of (255, 0, 0) and (0, 0, 255) over 4.
  EXPECT_NEAR(U[1], 128 + (-38.0 * 255 + 112.0 * 255) / 4 / 256, 1.0);
  EXPECT_NEAR(V[1], 128 + (112.0 * 255 - 18.0 * 255) / 4 / 256, 1.0);
}

// --- Films.

sim::Params film_params(bool png, bool mp4) {
  sim::Params p = sim::load_scene_text(R"(
cell: {lx: 20 mm, ly: 20 mm, h: 1.8 mm}
init: {n: 40}
field: {points: [[0 s, 0 G], [1 s, 300 G]]}
run: {duration: 1 s}
output:
  films:
    - name: film
      columns: 2
      font_size: 14
      panels:
        - {view: {view: top, width: 200, height: 200, overlay: "t = {t} s", scalebar: true}, label: top view, row_span: 3}
        - {view: {view: side, width: 220, height: 40, slab: [5 mm, 15 mm]}, label: side band}
        - {chart: {column: B_T, width: 220, height: 90}, label: field}
        - {chart: {column: epsilon, width: 220, height: 90, range: [0, 2]}, label: epsilon}
)",
                                       "film.yaml");
  p.output.films[0].png = png;
  p.output.films[0].mp4 = mp4;
  p.output.films[0].interval = 0.1;
  return p;
}

// The rows a run would give: observables.csv's B_T and epsilon every 10 ms.
void feed_rows(Filmer& f, double t0, double t1) {
  const std::string header = "t_s,B_T,z_cell_m,E_k_J,E_m_J,epsilon";
  for (int k = static_cast<int>(std::lround(t0 * 100)); k <= static_cast<int>(std::lround(t1 * 100)); ++k) {
    const double t = k * 0.01;
    char row[128];
    std::snprintf(row, sizeof row, "%g,%g,0,1e-7,1e-7,%g", t, 0.03 * std::min(t, 1.0), 1.0 + std::sin(6 * t));
    f.add_row(header, row);
  }
}

std::filesystem::path golden_path(const std::string& name) {
  return fs::path(MAGBEADS_SOURCE_DIR) / "tests" / "data" / "golden" / (name + ".png");
}

// A frame of a film against its golden image (the golden tests' tolerances: coverage within 1 %
// of the image, RMS difference below 6 grey levels).  MAGBEADS_UPDATE_GOLDEN=1 rewrites it.
TEST(FilmTest, AFrameOfTheLayoutMatchesItsGolden) {
  const fs::path d = test::temp_dir("film_golden", false);
  {
    Filmer f(film_params(true, false), d.string());
    ASSERT_EQ(f.films(), 1u);
    const auto [w, h] = f.film_size(0);
    EXPECT_EQ(w % 2, 0);
    EXPECT_EQ(h % 2, 0);
    feed_rows(f, 0, 0.6);
    sim::Snapshot s = test::random_snapshot(120, 3);
    for (int k = 0; k <= 6; ++k) {
      s.time = 0.1 * k;
      f.capture(s);
    }
    f.finish();
  }
  const Image img = read_png((d / "film" / "frame_000006.png").string());
  const fs::path path = golden_path("film_frame");
  const char* update = std::getenv("MAGBEADS_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    write_png(path.string(), img);
    std::cout << "updated " << path << "\n";
  } else {
    ASSERT_TRUE(fs::exists(path)) << path << " missing; run with MAGBEADS_UPDATE_GOLDEN=1";
    const ImageDiff diff = compare_images(img, read_png(path.string()), {255, 255, 255});
    if (diff.mse > 36.0) write_png("film_frame.actual.png", img);
    EXPECT_NEAR(diff.coverage_a, diff.coverage_b, 0.01);
    EXPECT_LE(diff.mse, 36.0);
    EXPECT_GT(diff.coverage_b, 0.05);
  }
  fs::remove_all(d);
}

// In the background the work goes on a thread of the Filmer's own; the frames are the same.
TEST(FilmTest, BackgroundFilmingWritesTheSameFrames) {
  Image frames[2];
  for (int background = 0; background < 2; ++background) {
    const fs::path d = test::temp_dir("film_bg" + std::to_string(background), false);
    {
      Filmer f(film_params(true, true), d.string(), FilmerOptions{background == 1});
      feed_rows(f, 0, 0.6);
      sim::Snapshot s = test::random_snapshot(120, 3);
      for (int k = 0; k <= 6; ++k) {
        s.time = 0.1 * k;
        f.capture(s);
        if (k == 3) {
          EXPECT_EQ(f.checkpoint(), (std::vector<std::int64_t>{4, 1}));
        }
      }
      EXPECT_EQ(f.frames(0), 7);
      f.finish();
    }
    EXPECT_EQ(probe((d / "film.mp4").string()).frames, 7);
    frames[background] = read_png((d / "film" / "frame_000005.png").string());
    fs::remove_all(d);
  }
  EXPECT_EQ(frames[0].rgba, frames[1].rgba);
}

TEST(FilmTest, AFilmThatDoesNotFitItsSizeIsRefusedUpFront) {
  sim::Params p = film_params(false, true);
  p.output.films[0].width = 200;
  p.output.films[0].height = 200;
  try {
    Filmer f(p, test::temp_dir("film_small", false).string());
    FAIL() << "a 200 x 200 film of these panels was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("output.films 'film'"), std::string::npos) << e.what();
  }
}

// A run with a film and snapshots, killed after its first checkpoint and resumed, has a film
// with every frame once; the same run's snapshots filmed afterwards by `magbeads render RUN_DIR`
// give a film of the same size whose frames at the snapshots' times match the run's.
TEST(FilmTest, KilledRunResumesItsFilmAndItsSnapshotsFilmAfterwards) {
  const std::string bin = MAGBEADS_BINARY, scene = std::string(MAGBEADS_SOURCE_DIR) + "/tests/data/scenes/tiny.yaml";
  const std::string opts =
      " --set run.duration=0.6s --set output.checkpoint_interval=20ms --set output.snapshot_interval=0.1s"
      " --set analysis.structure=true --set analysis.window=0s --set analysis.interval=50ms"
      " --set 'output.films=[{name: film, png: true, interval: 20 ms, panels: ["
      "{view: {view: top, width: 96, height: 96}, label: top, row_span: 2},"
      " {chart: {column: B_T, width: 160, height: 60}}, {chart: {column: lid_fraction, width: 160, height: 60}}]}]'";
  const fs::path d = test::temp_dir("film_kill", false);
  const int rc = std::system(("bash " + std::string(MAGBEADS_SOURCE_DIR) + "/tests/data/signal_after.sh KILL 0 " +
                              (d / "checkpoint.bin").string() + " " + bin + " run " + scene + " -o " + d.string() +
                              opts + " > /dev/null 2>&1")
                                 .c_str());
  // Killed at its first checkpoint, 20 ms into 0.6 s: a run that finished first tested nothing.
  ASSERT_NE(rc, 0) << "the run finished before its kill";
  ASSERT_TRUE(fs::exists(d / "checkpoint.bin"));
  ASSERT_EQ(std::system((bin + " run " + scene + " -o " + d.string() + opts + " --resume > /dev/null 2>&1").c_str()),
            0);
  const MovieInfo film = probe((d / "film.mp4").string());
  EXPECT_EQ(film.frames, 31);
  EXPECT_FALSE(fs::exists(d / "film.segments"));

  const fs::path after = d / "after";
  ASSERT_EQ(std::system((bin + " render " + d.string() + " -o " + after.string() + " > /dev/null 2>&1").c_str()), 0);
  const MovieInfo again = probe((after / "film.mp4").string());
  EXPECT_EQ(again.frames, 31);
  EXPECT_EQ(again.width, film.width);
  EXPECT_EQ(again.height, film.height);
  // Frame 10 is t = 0.2 s, a snapshot's time: the run's picture and the one made afterwards.
  const Image a = read_png((d / "film" / "frame_000010.png").string());
  const Image b = read_png((after / "film" / "frame_000010.png").string());
  const ImageDiff diff = compare_images(a, b, {255, 255, 255});
  EXPECT_LE(diff.mse, 1.0);
  EXPECT_NEAR(diff.coverage_a, diff.coverage_b, 0.001);
  // Run again into the same folder: refused, nothing overwritten.
  EXPECT_EQ(
      WEXITSTATUS(std::system((bin + " render " + d.string() + " -o " + after.string() + " 2>/dev/null").c_str())), 2);
  fs::remove_all(d);
}

}  // namespace
}  // namespace magbeads::render
