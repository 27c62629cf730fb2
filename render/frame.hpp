// Design note: the plain frame description between a snapshot and OpenGL.
//
// build_frame() turns (Snapshot, ViewSpec) into a Frame: coloured spheres, lines, a camera, a
// background and overlay descriptions.  It is the only render file that knows sim types (the
// glue in filmer/panel/render_command aside), and it needs no GL, so colouring, cropping and
// slabs are tested without a context.  The renderer draws any Frame, whatever made it.
#pragma once

#include "render/camera.hpp"
#include "render/gl_context.hpp"

#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <vector>

namespace magbeads::sim {
struct Snapshot;
struct ViewSpec;
enum class GlBackend;
}  // namespace magbeads::sim

namespace magbeads::render {

/// One bead to draw.
struct Sphere {
  glm::vec3 centre{0.0f};                ///< centre [m], world (lab) frame
  float radius = 0.5e-3f;                ///< radius [m]
  glm::vec4 color{0.7f, 0.7f, 0.7f, 1};  ///< base colour, RGBA in [0, 1] (sRGB values)
};

/// One line segment (cell outline, walls), drawn `width` pixels wide.
struct Line {
  glm::vec3 a{0.0f};                     ///< first end [m]
  glm::vec3 b{0.0f};                     ///< second end [m]
  glm::vec4 color{0.2f, 0.2f, 0.2f, 1};  ///< colour, RGBA in [0, 1]
  float width = 1.5f;                    ///< width [px]
};

/// Light and material of the sphere shading: ambient + diffuse (Lambert) + white specular.
struct Lighting {
  glm::vec3 direction{-0.35f, 0.45f, 1.0f};  ///< towards the light, view space (normalised when used)
  float ambient = 0.35f;                     ///< ambient fraction of the base colour
  float diffuse = 0.65f;                     ///< diffuse fraction of the base colour
  float specular = 0.25f;                    ///< white specular intensity
  float shininess = 40.0f;                   ///< Blinn-Phong exponent
};

/// The shaded colour of a sphere with base colour `base` at a point whose view-space normal is
/// n, seen along -z (orthographic); the same formula as shaders/sphere.frag.
glm::vec3 shade(const glm::vec3& base, const glm::vec3& n, const Lighting& light);

/// A colour bar: the colour map from lo to hi, labelled in display units.
struct ColorBar {
  std::string colormap = "viridis";  ///< colour map name
  float lo = 0.0f;                   ///< value at the bottom, display units (e.g. mm)
  float hi = 1.0f;                   ///< value at the top, display units
  std::string label;                 ///< e.g. "z - z_cell [mm]"
};

/// A scale bar of a given world length (orthographic views only).
struct ScaleBar {
  float length = 1e-3f;  ///< [m]
  std::string label;     ///< e.g. "5 mm"
};

/// What is composited on the image after drawing, in margins around the cell image
/// (render/layout.hpp says where).
struct Overlays {
  std::optional<ColorBar> colorbar;    ///< right of the cell, when set
  std::optional<ScaleBar> scalebar;    ///< below the cell at its left, when set
  std::string text;                    ///< above the cell, already substituted ("t = 1.23 s  B = 300 G")
  glm::vec4 ink{0.0f, 0.0f, 0.0f, 1};  ///< text and bar colour
  float font_px = 0.0f;                ///< font size [px]; 0 = from the image size
};

/// Everything the renderer draws, in world units [m].
struct Frame {
  std::vector<Sphere> spheres;                ///< beads
  std::vector<Line> lines;                    ///< outline
  Camera camera;                              ///< view
  glm::vec4 background{1.0f, 1.0f, 1.0f, 1};  ///< clear colour
  Lighting lighting;                          ///< sphere shading
  Overlays overlays;                          ///< colour bar, scale bar, text
};

/// Base colour of a bead in domain d (paper Fig. 9): 0 red, 1 green, 2 blue, anything else grey.
glm::vec3 domain_color(int d);
/// Grey used for beads without a value (domain -1, chain -1, missing field).
glm::vec3 missing_color();

/// Default colour range [lo, hi] (SI) of view.color_by for snapshot s when view.color_range is
/// empty: height [0, h]; speed [0, 0.05 m/s]; field [0, 1].  Fixed per run, never per frame.
glm::dvec2 default_color_range(const sim::Snapshot& s, const sim::ViewSpec& view);

/// Builds the frame of snapshot s seen as `view`: selects beads (crop window, slab), colours
/// them, places the camera and the cell outline, and describes the overlays.  Throws
/// std::invalid_argument for a bad view (unknown colour map, missing field, bad crop).
Frame build_frame(const sim::Snapshot& s, const sim::ViewSpec& view);

/// Substitutes {t} (time [s], 2 decimals) and {B} (field [G], no decimals) in an overlay text.
std::string format_overlay(const std::string& text, double t, double b_tesla);

/// The render backend of a sim::GlBackend.
Backend to_backend(sim::GlBackend b);

}  // namespace magbeads::render
