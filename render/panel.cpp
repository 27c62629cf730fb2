#include "render/panel.hpp"

#include "render/colormap.hpp"
#include "render/frame.hpp"
#include "render/image.hpp"
#include "render/layout.hpp"
#include "render/overlay.hpp"
#include "render/page.hpp"
#include "render/renderer.hpp"
#include "sim/io/scene.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/model/params.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace magbeads::render {

namespace {

// Exit code of a bad spec (file, key or value; a snapshot that cannot be read), as every
// command's for bad input (app::exit_bad_input).
constexpr int kBadSpec = 2;

// A problem with one panel found while drawing it, at the place the spec gives for it.
sim::Diagnostic at(const sim::Diagnostic& place, const std::string& message) {
  sim::Diagnostic d = place;
  d.message = message;
  return d;
}

}  // namespace

int run_panel(const std::string& spec_path, std::ostream& err, const SnapshotLoader& load) {
  sim::PanelSpec spec;
  try {
    spec = sim::load_panel_spec(spec_path);
  } catch (const sim::SceneError& e) {
    err << e.what() << "\n";
    return kBadSpec;
  }
  try {
    // Read every snapshot and build every frame before drawing anything, so that all the
    // problems of the spec's snapshots and views come out together and nothing is written.
    std::vector<Frame> frames;
    std::vector<sim::Diagnostic> bad;
    for (const sim::PanelItem& it : spec.panels) {
      sim::Snapshot s;
      try {
        s = load(it.snapshot);
      } catch (const std::exception& e) {
        bad.push_back(at(it.snapshot_at, e.what()));
        continue;
      }
      try {
        frames.push_back(build_frame(s, it.view));
      } catch (const std::invalid_argument& e) {
        bad.push_back(at(it.view_at, e.what()));
      }
    }
    if (!bad.empty()) {
      for (const sim::Diagnostic& d : bad) err << d.str() << "\n";
      return kBadSpec;
    }

    const glm::vec4 page_color = parse_color(spec.background);
    const int columns = spec.columns, padding = spec.padding, font = spec.font_size;
    const std::vector<sim::PanelItem>& items = spec.panels;

    // One overlay font for every view of the page: the largest view's (layout.hpp).
    int overlay_px = 0;
    for (const sim::PanelItem& it : items)
      overlay_px = std::max(overlay_px, default_font_px(it.view.width, it.view.height));
    for (Frame& f : frames) f.overlays.font_px = static_cast<float>(overlay_px);

    // Render the panels.
    Renderer renderer(spec.gl);
    std::vector<Image> images;
    for (std::size_t i = 0; i < items.size(); ++i)
      images.push_back(renderer.render(frames[i], items[i].view.width, items[i].view.height, items[i].view.antialias));

    // Lay out: the grid of render/page.hpp, each panel its label over its image.
    std::vector<PageCell> cells;
    for (std::size_t i = 0; i < items.size(); ++i) cells.push_back({images[i].width, images[i].height, items[i].label});
    const PageLayout page = layout_page(cells, columns, padding, font);
    const auto c8 = [](float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
    Image out(page.width, page.height, {c8(page_color.r), c8(page_color.g), c8(page_color.b), 255});
    const float lum = 0.2126f * page_color.r + 0.7152f * page_color.g + 0.0722f * page_color.b;
    const glm::vec4 ink = lum < 0.5f ? glm::vec4(1.0f) : glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    for (std::size_t i = 0; i < images.size(); ++i) {
      out.blit(images[i], page.images[i].x, page.images[i].y);
      if (const auto& t = page.labels[i]) draw_text(out, t->text, t->x, t->y, t->px, ink);
    }
    write_png(spec.output, out);
    return 0;
  } catch (const std::exception& e) {
    err << spec_path << ": " << e.what() << "\n";
  }
  return 1;
}

}  // namespace magbeads::render
