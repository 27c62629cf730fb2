// Colour maps (perceptual, tabulated), a categorical palette, and colour parsing.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace magbeads::render {

/// Names of the colour maps: "viridis", "magma", "gray" (also "grey").
const std::vector<std::string>& colormap_names();
/// True when name is a known colour map.
bool has_colormap(const std::string& name);
/// Colour of map `name` at t in [0, 1] (clamped), linear interpolation in the table.
/// viridis and magma are matplotlib's 256-entry tables sampled at every 8th entry (and the last);
/// throws std::invalid_argument for an unknown name.
glm::vec3 colormap(const std::string& name, float t);
/// A colour of a 10-colour categorical palette (Tableau 10) chosen by hashing id, so equal ids
/// always get equal colours and neighbouring ids usually differ.
glm::vec3 categorical_color(std::int64_t id);
/// Parses "#rgb", "#rrggbb", "#rrggbbaa" or a name (white, black, gray/grey, red, green, blue,
/// yellow, orange, transparent) into RGBA in [0, 1]; throws std::invalid_argument otherwise.
glm::vec4 parse_color(const std::string& text);

}  // namespace magbeads::render
