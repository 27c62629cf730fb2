#include "render/frame.hpp"

#include "render/colormap.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/model/params.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace magbeads::render {

glm::vec3 shade(const glm::vec3& base, const glm::vec3& n, const Lighting& light) {
  const glm::vec3 l = glm::normalize(light.direction);
  const glm::vec3 v(0.0f, 0.0f, 1.0f);
  const float diffuse = std::max(glm::dot(n, l), 0.0f);
  const glm::vec3 h = glm::normalize(l + v);
  // The Blinn-Phong lobe x^s as (1 - s (1 - x) / 8)^8, as sphere.frag computes it (cheaper
  // than pow() on llvmpipe, and the same highlight to within a few percent of its peak).
  const float x = std::max(glm::dot(n, h), 0.0f);
  float t = std::max(1.0f - light.shininess * (1.0f - x) * 0.125f, 0.0f);
  t *= t;
  t *= t;
  const float spec = diffuse > 0.0f ? t * t : 0.0f;
  return glm::min(base * (light.ambient + light.diffuse * diffuse) + glm::vec3(light.specular * spec), glm::vec3(1.0f));
}

glm::vec3 domain_color(int d) {
  switch (d) {
    case 0: return {0.86f, 0.16f, 0.16f};
    case 1: return {0.17f, 0.66f, 0.22f};
    case 2: return {0.16f, 0.33f, 0.86f};
    default: return missing_color();
  }
}

glm::vec3 missing_color() { return {0.62f, 0.62f, 0.62f}; }

Backend to_backend(sim::GlBackend b) { return b == sim::GlBackend::egl ? Backend::egl : Backend::osmesa; }

std::string format_overlay(const std::string& text, double t, double b_tesla) {
  std::string out;
  char buf[64];
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, 3, "{t}") == 0) {
      std::snprintf(buf, sizeof buf, "%.2f", t);
      out += buf;
      i += 3;
    } else if (text.compare(i, 3, "{B}") == 0) {
      std::snprintf(buf, sizeof buf, "%.0f", b_tesla * 1e4);
      out += buf;
      i += 3;
    } else {
      out += text[i++];
    }
  }
  return out;
}

glm::dvec2 default_color_range(const sim::Snapshot& s, const sim::ViewSpec& view) {
  using C = sim::ViewSpec::ColorBy;
  if (view.color_range.size() == 2) return {view.color_range[0], view.color_range[1]};
  switch (view.color_by) {
    // The heights a bead centre can take in the gap, from resting on the cell bottom to
    // touching the lid: floor beads come out dark, lid beads bright, as in the paper's figures.
    case C::height: return {0.5 * s.diameter, s.h - 0.5 * s.diameter};
    case C::speed: return {0.0, 0.05};
    default: return {0.0, 1.0};
  }
}

namespace {

using Projection = sim::ViewSpec::Projection;
using ColorBy = sim::ViewSpec::ColorBy;

std::invalid_argument view_error(const sim::ViewSpec& v, const std::string& msg) {
  return std::invalid_argument("view '" + v.name + "': " + msg);
}

// A "nice" length close to x: 1, 2 or 5 times a power of ten.
double nice_length(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  const double m = x / p;
  return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

std::string length_label(double metres) {
  char buf[64];
  if (metres < 1e-3)
    std::snprintf(buf, sizeof buf, "%g \xc2\xb5m", metres * 1e6);
  else
    std::snprintf(buf, sizeof buf, "%g mm", metres * 1e3);
  return buf;
}

// Throws view_error unless the view's sizes, crop, slab, colour range, side axis and colour map
// are usable.
void check_view(const sim::ViewSpec& view) {
  if (view.width <= 0 || view.height <= 0) throw view_error(view, "width and height must be positive");
  if (!view.crop.empty() && (view.crop.size() != 4 || !(view.crop[2] > view.crop[0]) || !(view.crop[3] > view.crop[1])))
    throw view_error(view, "crop must be [x0, y0, x1, y1] with x1 > x0 and y1 > y0");
  if (!view.slab.empty() && (view.slab.size() != 2 || !(view.slab[1] > view.slab[0])))
    throw view_error(view, "slab must be [lo, hi] with hi > lo");
  if (!view.color_range.empty() && (view.color_range.size() != 2 || view.color_range[1] == view.color_range[0]))
    throw view_error(view, "color_range must be [lo, hi] with hi != lo");
  if (view.view == Projection::side && view.side_axis != 'x' && view.side_axis != 'y')
    throw view_error(view, "side_axis must be 'x' or 'y'");
  if ((view.color_by == ColorBy::height || view.color_by == ColorBy::speed || view.color_by == ColorBy::field) &&
      !has_colormap(view.colormap))
    throw view_error(view, "unknown colormap '" + view.colormap + "' (viridis, magma, gray)");
}

// What the camera looks at: the crop window (the whole cell without one) and the cell.
struct ViewGeometry {
  const sim::Snapshot& s;
  double r;                               // bead radius [m]
  double zc;                              // height of the cell bottom [m]
  double x0, y0;                          // crop window, lower corner [m]
  double x1, y1;                          // crop window, upper corner [m]
  glm::vec4 outline;                      // colour of the cell outline
  float line_px;                          // width of the cell outline [px]
  static constexpr double margin = 0.01;  // camera distance outside the cell [m]
};

// The selection box of bead centres: lo, hi per axis.
struct Box {
  glm::dvec3 lo{-1e30}, hi{1e30};
};

// The background, the ink and cell outline that contrast with it, and the crop window.
ViewGeometry background_and_window(const sim::Snapshot& s, const sim::ViewSpec& view, Frame& f) {
  try {
    f.background = parse_color(view.background);
  } catch (const std::invalid_argument& e) {
    throw view_error(view, std::string("background: ") + e.what());
  }
  const float lum = 0.2126f * f.background.r + 0.7152f * f.background.g + 0.0722f * f.background.b;
  const bool dark = lum < 0.5f;
  f.overlays.ink = dark ? glm::vec4(1.0f) : glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  const glm::vec4 outline = dark ? glm::vec4(0.75f, 0.75f, 0.75f, 1.0f) : glm::vec4(0.3f, 0.3f, 0.3f, 1.0f);
  const float line_px = std::max(1.0f, static_cast<float>(view.height) / 500.0f);
  const bool crop = !view.crop.empty();
  return {s,
          0.5 * s.diameter,
          s.z_cell,
          crop ? view.crop[0] : 0.0,
          crop ? view.crop[1] : 0.0,
          crop ? view.crop[2] : s.lx,
          crop ? view.crop[3] : s.ly,
          outline,
          line_px};
}

// The four sides of a quadrilateral, as outline lines.
void outline_loop(const ViewGeometry& sc, const glm::vec3 (&c)[4], Frame& f) {
  for (int i = 0; i < 4; ++i) f.lines.push_back({c[i], c[(i + 1) % 4], sc.outline, sc.line_px});
}

// Top view: orthographic from above, the cell bottom's outline.
Box top_camera(const ViewGeometry& sc, const sim::ViewSpec& view, Frame& f) {
  const sim::Snapshot& s = sc.s;
  const double margin = ViewGeometry::margin;
  Camera& cam = f.camera;
  cam.projection = Camera::Projection::orthographic;
  cam.half_width = static_cast<float>(0.5 * (sc.x1 - sc.x0));
  cam.half_height = static_cast<float>(0.5 * (sc.y1 - sc.y0));
  const glm::vec2 e = cam.window_half_extent(view.width, view.height);
  const double cx = 0.5 * (sc.x0 + sc.x1), cy = 0.5 * (sc.y0 + sc.y1);
  cam.eye = glm::vec3(cx, cy, sc.zc + s.h + margin);
  cam.target = glm::vec3(cx, cy, sc.zc);
  cam.up = glm::vec3(0, 1, 0);
  cam.near_dist = static_cast<float>(0.1 * margin);
  cam.far_dist = static_cast<float>(s.h + 2.0 * margin);
  const glm::vec3 c[4] = {{0, 0, sc.zc}, {s.lx, 0, sc.zc}, {s.lx, s.ly, sc.zc}, {0, s.ly, sc.zc}};
  outline_loop(sc, c, f);
  return {{cx - e.x - sc.r, cy - e.y - sc.r, -1e30}, {cx + e.x + sc.r, cy + e.y + sc.r, 1e30}};
}

// Side view: orthographic along y (x right, z up, looking +y) or along x (y right, z up,
// looking -x); the outline of the cell cross-section, behind the beads.
Box side_camera(const ViewGeometry& sc, const sim::ViewSpec& view, Frame& f) {
  const sim::Snapshot& s = sc.s;
  const double margin = ViewGeometry::margin, r = sc.r, zc = sc.zc;
  const bool along_y = view.side_axis == 'y';
  const double h0 = along_y ? sc.x0 : sc.y0, h1 = along_y ? sc.x1 : sc.y1;  // horizontal range
  const double d0 = along_y ? sc.y0 : sc.x0, d1 = along_y ? sc.y1 : sc.x1;  // depth range
  const double zpad = 0.05 * s.h + 0.1 * r;
  Camera& cam = f.camera;
  cam.projection = Camera::Projection::orthographic;
  cam.half_width = static_cast<float>(0.5 * (h1 - h0));
  cam.half_height = static_cast<float>(0.5 * s.h + zpad);
  const glm::vec2 e = cam.window_half_extent(view.width, view.height);
  const double ch = 0.5 * (h0 + h1), cz = zc + 0.5 * s.h;
  Box box;
  if (along_y) {
    cam.eye = glm::vec3(ch, d0 - margin, cz);
    cam.target = glm::vec3(ch, d1, cz);
    box = {{ch - e.x - r, d0, -1e30}, {ch + e.x + r, d1, 1e30}};
  } else {
    cam.eye = glm::vec3(d1 + margin, ch, cz);
    cam.target = glm::vec3(d0, ch, cz);
    box = {{d0, ch - e.x - r, -1e30}, {d1, ch + e.x + r, 1e30}};
  }
  cam.up = glm::vec3(0, 0, 1);
  cam.near_dist = static_cast<float>(0.1 * margin);
  cam.far_dist = static_cast<float>((d1 - d0) + 2.0 * margin + 2.0 * r);
  const double back = along_y ? d1 + r : d0 - r;
  auto pt = [&](double hcoord, double z) { return along_y ? glm::vec3(hcoord, back, z) : glm::vec3(back, hcoord, z); };
  const double len = along_y ? s.lx : s.ly;
  const glm::vec3 c[4] = {pt(0, zc), pt(len, zc), pt(len, zc + s.h), pt(0, zc + s.h)};
  outline_loop(sc, c, f);
  return box;
}

// Perspective: from the front (-y), above, looking at the centre of the crop window; the
// outline of the cell's bottom, lid and corners.
Box perspective_camera(const ViewGeometry& sc, Frame& f) {
  const sim::Snapshot& s = sc.s;
  const double zc = sc.zc;
  const double cx = 0.5 * (sc.x0 + sc.x1), cy = 0.5 * (sc.y0 + sc.y1), cz = zc + 0.5 * s.h;
  const double size = std::max(sc.x1 - sc.x0, sc.y1 - sc.y0);
  Camera& cam = f.camera;
  cam.projection = Camera::Projection::perspective;
  cam.fovy = 0.6f;
  cam.target = glm::vec3(cx, cy, cz);
  cam.eye = glm::vec3(cx, cy - 1.0 * size, cz + 0.9 * size);
  cam.up = glm::vec3(0, 0, 1);
  cam.near_dist = static_cast<float>(0.05 * size);
  cam.far_dist = static_cast<float>(4.0 * size);
  for (int k = 0; k < 2; ++k) {
    const double z = zc + k * s.h;
    const glm::vec3 c[4] = {{0, 0, z}, {s.lx, 0, z}, {s.lx, s.ly, z}, {0, s.ly, z}};
    outline_loop(sc, c, f);
  }
  for (const glm::vec3 c : {glm::vec3(0, 0, 0), glm::vec3(s.lx, 0, 0), glm::vec3(s.lx, s.ly, 0), glm::vec3(0, s.ly, 0)})
    f.lines.push_back({glm::vec3(c.x, c.y, zc), glm::vec3(c.x, c.y, zc + s.h), sc.outline, sc.line_px});
  return {{sc.x0 - sc.r, sc.y0 - sc.r, -1e30}, {sc.x1 + sc.r, sc.y1 + sc.r, 1e30}};
}

// The colour of each bead: what view.color_by takes from the snapshot, mapped.
class BeadColors {
 public:
  BeadColors(const sim::Snapshot& s, const sim::ViewSpec& view)
      : s_(s), view_(view), range_(default_color_range(s, view)) {
    switch (view.color_by) {
      case ColorBy::domain: values_ = find_field("domain"); break;
      case ColorBy::chain: values_ = find_field("chain"); break;
      case ColorBy::field:
        values_ = find_field(view.field);
        if (!values_) throw view_error(view, "snapshot has no per-bead field '" + view.field + "'");
        break;
      case ColorBy::fixed: try { fixed_ = parse_color(view.color);
        } catch (const std::invalid_argument& e) {
          throw view_error(view, std::string("color: ") + e.what());
        }
        break;
      default: break;
    }
  }

  // Bead i's colour, RGBA.
  glm::vec4 operator()(std::size_t i) const {
    const auto& p = s_.pos[i];
    const std::vector<double>* values = values_;
    glm::vec3 rgb;
    float alpha = 1.0f;
    switch (view_.color_by) {
      case ColorBy::height: rgb = mapped(p[2] - s_.z_cell); break;
      case ColorBy::speed:
        if (i < s_.vel.size())
          rgb = mapped(glm::length(glm::make_vec3(s_.vel[i].data())));
        else
          rgb = missing_color();
        break;
      case ColorBy::field: rgb = mapped((*values)[i]); break;
      case ColorBy::domain:
        rgb = values ? domain_color(static_cast<int>(std::lround((*values)[i]))) : missing_color();
        break;
      case ColorBy::chain: {
        const long id = values ? std::lround((*values)[i]) : -1;
        rgb = id >= 0 ? categorical_color(id) : missing_color();
        break;
      }
      case ColorBy::fixed:
        rgb = glm::vec3(fixed_);
        alpha = fixed_.a;
        break;
    }
    return glm::vec4(rgb, alpha);
  }

  glm::dvec2 range() const { return range_; }

 private:
  const std::vector<double>* find_field(const std::string& name) const {
    auto it = s_.fields.find(name);
    if (it == s_.fields.end()) return nullptr;
    if (it->second.size() != s_.size()) throw view_error(view_, "field '" + name + "' has the wrong length");
    return &it->second;
  }
  glm::vec3 mapped(double v) const {
    return colormap(view_.colormap, static_cast<float>((v - range_.x) / (range_.y - range_.x)));
  }

  const sim::Snapshot& s_;
  const sim::ViewSpec& view_;
  glm::dvec2 range_;
  const std::vector<double>* values_ = nullptr;
  glm::vec4 fixed_{0.7f, 0.7f, 0.7f, 1.0f};
};

// The beads inside the selection box (and the slab, when the view has one), coloured.
void add_beads(const sim::Snapshot& s, const sim::ViewSpec& view, const Box& box, const BeadColors& color, Frame& f) {
  const double r = 0.5 * s.diameter, zc = s.z_cell;
  const char axis = view.view == Projection::side ? view.side_axis : 'z';
  f.spheres.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto& p = s.pos[i];
    if (p[0] < box.lo.x || p[0] > box.hi.x || p[1] < box.lo.y || p[1] > box.hi.y) continue;
    if (view.slab.size() == 2) {
      const double along = axis == 'x' ? p[0] : axis == 'y' ? p[1] : p[2] - zc;
      if (along < view.slab[0] || along > view.slab[1]) continue;
    }
    f.spheres.push_back({glm::vec3(p[0], p[1], p[2]), static_cast<float>(r), color(i)});
  }
}

// The colour bar, the scale bar and the overlay text.
void add_overlays(const sim::Snapshot& s, const sim::ViewSpec& view, glm::dvec2 range, Frame& f) {
  if (view.colorbar &&
      (view.color_by == ColorBy::height || view.color_by == ColorBy::speed || view.color_by == ColorBy::field)) {
    ColorBar bar;
    bar.colormap = view.colormap;
    const double scale = view.color_by == ColorBy::field ? 1.0 : 1e3;
    bar.lo = static_cast<float>(range.x * scale);
    bar.hi = static_cast<float>(range.y * scale);
    bar.label = view.color_by == ColorBy::height  ? "z - z_cell [mm]"
                : view.color_by == ColorBy::speed ? "|v| [mm/s]"
                                                  : view.field;
    f.overlays.colorbar = bar;
  }
  if (view.scalebar && f.camera.projection == Camera::Projection::orthographic) {
    // A fifth of the window's width: with a scale bar the cell image keeps the window's aspect.
    const double visible = 2.0 * f.camera.half_width;
    const double len = nice_length(visible / 5.0);
    f.overlays.scalebar = ScaleBar{static_cast<float>(len), length_label(len)};
  }
  f.overlays.text = format_overlay(view.overlay, s.time, s.b);
}

}  // namespace

Frame build_frame(const sim::Snapshot& s, const sim::ViewSpec& view) {
  check_view(view);
  Frame f;
  const ViewGeometry sc = background_and_window(s, view, f);
  const Box box = view.view == Projection::top    ? top_camera(sc, view, f)
                  : view.view == Projection::side ? side_camera(sc, view, f)
                                                  : perspective_camera(sc, f);
  const BeadColors color(s, view);
  add_beads(s, view, box, color, f);
  add_overlays(s, view, color.range(), f);
  return f;
}

}  // namespace magbeads::render
