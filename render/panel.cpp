#include "render/panel.hpp"

#include "render/colormap.hpp"
#include "render/frame.hpp"
#include "render/image.hpp"
#include "render/overlay.hpp"
#include "render/renderer.hpp"
#include "sim/model/params.hpp"
#include "sim/io/snapshot.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

namespace magbeads::render {

double parse_si_quantity(const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw std::invalid_argument("'" + text + "' is not a number");
  }
  std::string unit = text.substr(used);
  unit.erase(std::remove_if(unit.begin(), unit.end(), [](unsigned char c) { return std::isspace(c); }), unit.end());
  struct U { const char* name; double scale; };
  static constexpr U units[] = {{"", 1.0},     {"m", 1.0},       {"cm", 1e-2},     {"mm", 1e-3},  {"um", 1e-6},
                                {"\xc2\xb5m", 1e-6}, {"nm", 1e-9}, {"m/s", 1.0}, {"cm/s", 1e-2}, {"mm/s", 1e-3},
                                {"s", 1.0},    {"ms", 1e-3},     {"T", 1.0},       {"mT", 1e-3},  {"G", 1e-4}};
  for (const U& u : units) if (unit == u.name) return v * u.scale;
  throw std::invalid_argument("unknown unit '" + unit + "' in '" + text + "'");
}

namespace {

// Exit code of a bad spec (file, key or value; a snapshot that cannot be read), as every
// command's for bad input (app::exit_bad_input).
constexpr int kBadSpec = 2;

// A spec error located in the YAML file.
struct SpecError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class SpecReader {
 public:
  explicit SpecReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& msg) const {
    const YAML::Mark m = n.Mark();
    std::string where = file_;
    if (m.line >= 0) where += ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
    throw SpecError(where + ": " + key + ": " + msg);
  }

  template <class T>
  T scalar(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a scalar");
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, key, "cannot read '" + n.Scalar() + "'");
    }
  }

  double quantity(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a number");
    try {
      return parse_si_quantity(n.Scalar());
    } catch (const std::invalid_argument& e) {
      fail(n, key, e.what());
    }
  }

  std::vector<double> quantities(const YAML::Node& n, const std::string& key, std::size_t count) const {
    if (!n.IsSequence() || n.size() != count) fail(n, key, "expected a list of " + std::to_string(count) + " values");
    std::vector<double> v;
    for (std::size_t i = 0; i < n.size(); ++i) v.push_back(quantity(n[i], key + "[" + std::to_string(i) + "]"));
    return v;
  }

  void known_keys(const YAML::Node& map, const std::string& prefix, const std::set<std::string>& keys) const {
    for (const auto& kv : map) {
      const std::string k = kv.first.Scalar();
      if (!keys.count(k)) {
        std::string list;
        for (const auto& s : keys) list += (list.empty() ? "" : ", ") + s;
        fail(kv.first, prefix + k, "unknown key (known: " + list + ")");
      }
    }
  }

  sim::ViewSpec view(const YAML::Node& n, const std::string& prefix) const {
    using P = sim::ViewSpec::Projection;
    using C = sim::ViewSpec::ColorBy;
    if (!n.IsMap()) fail(n, prefix, "expected a map of view settings");
    known_keys(n, prefix + ".",
               {"name", "view", "side_axis", "width", "height", "crop", "slab", "color_by", "field", "color",
                "color_range", "colormap", "background", "antialias", "colorbar", "scalebar", "overlay", "interval",
                "png", "mp4", "fps", "quality"});
    sim::ViewSpec v;
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      const std::string key = prefix + "." + k;
      const YAML::Node& val = kv.second;
      if (k == "name") v.name = scalar<std::string>(val, key);
      else if (k == "view") {
        const auto s = scalar<std::string>(val, key);
        if (s == "top") v.view = P::top;
        else if (s == "side") v.view = P::side;
        else if (s == "perspective") v.view = P::perspective;
        else fail(val, key, "'" + s + "' is not top, side or perspective");
      } else if (k == "side_axis") {
        const auto s = scalar<std::string>(val, key);
        if (s != "x" && s != "y") fail(val, key, "must be x or y");
        v.side_axis = s[0];
      } else if (k == "width") v.width = scalar<int>(val, key);
      else if (k == "height") v.height = scalar<int>(val, key);
      else if (k == "crop") v.crop = quantities(val, key, 4);
      else if (k == "slab") v.slab = quantities(val, key, 2);
      else if (k == "color_range") v.color_range = quantities(val, key, 2);
      else if (k == "color_by") {
        const auto s = scalar<std::string>(val, key);
        static const std::pair<const char*, C> names[] = {{"height", C::height}, {"fixed", C::fixed}, {"domain", C::domain},
                                                          {"chain", C::chain},   {"speed", C::speed}, {"field", C::field}};
        bool found = false;
        for (const auto& [nm, c] : names) if (s == nm) { v.color_by = c; found = true; }
        if (!found) fail(val, key, "'" + s + "' is not height, fixed, domain, chain, speed or field");
      } else if (k == "field") v.field = scalar<std::string>(val, key);
      else if (k == "color") v.color = scalar<std::string>(val, key);
      else if (k == "colormap") v.colormap = scalar<std::string>(val, key);
      else if (k == "background") v.background = scalar<std::string>(val, key);
      else if (k == "antialias") v.antialias = scalar<int>(val, key);
      else if (k == "colorbar") v.colorbar = scalar<bool>(val, key);
      else if (k == "scalebar") v.scalebar = scalar<bool>(val, key);
      else if (k == "overlay") v.overlay = scalar<std::string>(val, key);
      else if (k == "interval") v.interval = quantity(val, key);
      else if (k == "png") v.png = scalar<bool>(val, key);
      else if (k == "mp4") v.mp4 = scalar<bool>(val, key);
      else if (k == "fps") v.fps = scalar<double>(val, key);
      else if (k == "quality") v.quality = scalar<int>(val, key);
    }
    if (v.width <= 0 || v.width > 16384) fail(n["width"] ? n["width"] : n, prefix + ".width", "must be in 1..16384");
    if (v.height <= 0 || v.height > 16384) fail(n["height"] ? n["height"] : n, prefix + ".height", "must be in 1..16384");
    return v;
  }

 private:
  std::string file_;
};

struct PanelItem {
  std::string snapshot;
  sim::ViewSpec view;
  std::string label;
  YAML::Node node;
};

}  // namespace

int run_panel(const std::string& spec_path, std::ostream& err, const SnapshotLoader& load) {
  try {
    YAML::Node root;
    try {
      root = YAML::LoadFile(spec_path);
    } catch (const YAML::BadFile&) {
      err << spec_path << ": cannot open\n";
      return kBadSpec;
    } catch (const YAML::ParserException& e) {
      err << spec_path << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": " << e.msg << "\n";
      return kBadSpec;
    }
    SpecReader rd(spec_path);
    if (!root.IsMap()) rd.fail(root, "(top level)", "expected a map");
    rd.known_keys(root, "", {"output", "columns", "padding", "font_size", "background", "gl", "panels"});
    const std::filesystem::path base = std::filesystem::path(spec_path).parent_path();
    auto resolve = [&](const std::string& p) {
      const std::filesystem::path fp(p);
      return (fp.is_absolute() ? fp : base / fp).string();
    };
    if (!root["output"]) rd.fail(root, "output", "missing (the PNG to write)");
    const std::string output = resolve(rd.scalar<std::string>(root["output"], "output"));
    const YAML::Node panels = root["panels"];
    if (!panels) rd.fail(root, "panels", "missing");
    if (!panels.IsSequence() || panels.size() == 0) rd.fail(panels, "panels", "expected a non-empty list");
    const int columns = root["columns"] ? rd.scalar<int>(root["columns"], "columns") : static_cast<int>(panels.size());
    if (columns < 1) rd.fail(root["columns"], "columns", "must be at least 1");
    const int padding = root["padding"] ? rd.scalar<int>(root["padding"], "padding") : 8;
    if (padding < 0 || padding > 1000) rd.fail(root["padding"], "padding", "must be in 0..1000");
    const int font = root["font_size"] ? rd.scalar<int>(root["font_size"], "font_size") : 18;
    if (font < 4 || font > 400) rd.fail(root["font_size"], "font_size", "must be in 4..400");
    glm::vec4 page(1.0f);
    if (root["background"]) {
      try {
        page = parse_color(rd.scalar<std::string>(root["background"], "background"));
      } catch (const std::invalid_argument& e) {
        rd.fail(root["background"], "background", e.what());
      }
    }
    Backend backend = Backend::osmesa;
    if (root["gl"]) {
      const auto g = rd.scalar<std::string>(root["gl"], "gl");
      if (g == "egl") backend = Backend::egl;
      else if (g != "osmesa") rd.fail(root["gl"], "gl", "must be osmesa or egl");
    }

    // Read every panel before rendering anything, so spec errors come out first.
    std::vector<PanelItem> items;
    for (std::size_t i = 0; i < panels.size(); ++i) {
      const YAML::Node p = panels[i];
      const std::string key = "panels[" + std::to_string(i) + "]";
      if (!p.IsMap()) rd.fail(p, key, "expected a map with snapshot, view, label");
      rd.known_keys(p, key + ".", {"snapshot", "view", "label"});
      PanelItem it;
      if (!p["snapshot"]) rd.fail(p, key + ".snapshot", "missing");
      it.snapshot = resolve(rd.scalar<std::string>(p["snapshot"], key + ".snapshot"));
      if (p["view"]) it.view = rd.view(p["view"], key + ".view");
      if (p["label"]) it.label = rd.scalar<std::string>(p["label"], key + ".label");
      it.node = p;
      items.push_back(std::move(it));
    }

    // Render the panels.
    Renderer renderer(backend);
    std::vector<Image> images;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const PanelItem& it = items[i];
      const std::string key = "panels[" + std::to_string(i) + "]";
      sim::Snapshot s;
      try {
        s = load(it.snapshot);
      } catch (const std::exception& e) {
        rd.fail(it.node["snapshot"], key + ".snapshot", e.what());
      }
      Frame f;
      try {
        f = build_frame(s, it.view);
      } catch (const std::invalid_argument& e) {
        rd.fail(it.node["view"] ? it.node["view"] : it.node, key + ".view", e.what());
      }
      images.push_back(renderer.render(f, it.view.width, it.view.height, it.view.antialias));
    }

    // Lay out: a grid of equal cells, each a label strip above its image.
    int cell_w = 0, cell_h = 0;
    for (const Image& im : images) {
      cell_w = std::max(cell_w, im.width);
      cell_h = std::max(cell_h, im.height);
    }
    const bool any_label = std::any_of(items.begin(), items.end(), [](const PanelItem& it) { return !it.label.empty(); });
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
    write_png(output, out);
    return 0;
  } catch (const SpecError& e) {
    err << e.what() << "\n";
    return kBadSpec;
  } catch (const std::exception& e) {
    err << spec_path << ": " << e.what() << "\n";
  }
  return 1;
}

}  // namespace magbeads::render
