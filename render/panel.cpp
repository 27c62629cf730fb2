#include "render/panel.hpp"

#include "render/colormap.hpp"
#include "render/frame.hpp"
#include "render/image.hpp"
#include "render/overlay.hpp"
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

    const glm::vec4 page = parse_color(spec.background);
    const int columns = spec.columns, padding = spec.padding, font = spec.font_size;
    const std::vector<sim::PanelItem>& items = spec.panels;

    // Render the panels.
    Renderer renderer(spec.gl);
    std::vector<Image> images;
    for (std::size_t i = 0; i < items.size(); ++i)
      images.push_back(renderer.render(frames[i], items[i].view.width, items[i].view.height, items[i].view.antialias));

    // Lay out: a grid of equal cells, each a label strip above its image.
    int cell_w = 0, cell_h = 0;
    for (const Image& im : images) {
      cell_w = std::max(cell_w, im.width);
      cell_h = std::max(cell_h, im.height);
    }
    const bool any_label =
        std::any_of(items.begin(), items.end(), [](const sim::PanelItem& it) { return !it.label.empty(); });
    const int strip = any_label ? font * 3 / 2 : 0;
    const int n = static_cast<int>(images.size());
    const int cols = std::min(columns, n);
    const int rows = (n + cols - 1) / cols;
    const auto c8 = [](float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
    Image out(padding + cols * (cell_w + padding), padding + rows * (cell_h + strip + padding),
              {c8(page.r), c8(page.g), c8(page.b), 255});
    const float lum = 0.2126f * page.r + 0.7152f * page.g + 0.0722f * page.b;
    const glm::vec4 ink = lum < 0.5f ? glm::vec4(1.0f) : glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    for (int i = 0; i < n; ++i) {
      const int x = padding + (i % cols) * (cell_w + padding);
      const int y = padding + (i / cols) * (cell_h + strip + padding);
      const Image& im = images[static_cast<std::size_t>(i)];
      if (!items[static_cast<std::size_t>(i)].label.empty()) {
        const std::string& label = items[static_cast<std::size_t>(i)].label;
        const int tx = x + std::max(0, (cell_w - text_width(label, font)) / 2);
        draw_text(out, label, tx, y + font, font, ink);
      }
      out.blit(im, x + (cell_w - im.width) / 2, y + strip);
    }
    write_png(spec.output, out);
    return sim::exit_code(sim::RunOutcome::ok);
  } catch (const std::exception& e) {
    err << spec_path << ": " << e.what() << "\n";
  }
  return sim::exit_code(sim::RunOutcome::internal);
}

}  // namespace magbeads::render
