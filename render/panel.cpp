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
#include "sim/model/outcome.hpp"
#include "sim/model/params.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace magbeads::render {

namespace {

// Exit code of a bad spec (file, key or value; a snapshot that cannot be read), as every
// command's for bad input (sim/model/outcome.hpp).
constexpr int kBadSpec = sim::exit_code(sim::RunOutcome::bad_input);

// A problem with one panel found while drawing it, at the place the spec gives for it.
sim::Diagnostic at(const sim::Diagnostic& place, const std::string& message) {
  sim::Diagnostic d = place;
  d.message = message;
  return d;
}

}  // namespace

int run_panel(const std::string& spec_path, std::ostream& err, const SnapshotLoader& load) {
  // The spec's problems, then those of its snapshots (read even when the spec has problems)
  // and of its views (built only when it has none, as a bad value keeps its default).
  std::vector<sim::Diagnostic> bad;
  const sim::PanelSpec spec = sim::read_panel_spec(spec_path, bad);
  const bool spec_ok = bad.empty();
  try {
    // Read every snapshot and build every frame before drawing anything, so that all the
    // problems of the spec's snapshots and views come out together and nothing is written.
    std::vector<Frame> frames;
    for (const sim::PanelItem& it : spec.panels) {
      if (it.snapshot.empty()) continue;  // missing or wrong in the spec: reported with it
      sim::Snapshot s;
      try {
        s = load(it.snapshot);
      } catch (const std::exception& e) {
        bad.push_back(at(it.snapshot_at, e.what()));
        continue;
      }
      if (!spec_ok) continue;
      try {
        frames.push_back(build_frame(s, it.view));
      } catch (const std::invalid_argument& e) {
        bad.push_back(at(it.view_at, e.what()));
      }
    }
    if (!bad.empty()) {
      sim::sort_diagnostics(bad, spec_path);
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
    return sim::exit_code(sim::RunOutcome::ok);
  } catch (const std::exception& e) {
    err << spec_path << ": " << e.what() << "\n";
  }
  return sim::exit_code(sim::RunOutcome::internal);
}

}  // namespace magbeads::render
