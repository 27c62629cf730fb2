// GLSL sources of shaders/, embedded into the binary at build time (embed_shaders.cmake).
#pragma once

#include <string_view>

namespace magbeads::render {

/// Source of an embedded shader by file name ("sphere.vert"); throws std::out_of_range if unknown.
std::string_view shader_source(std::string_view file_name);

}  // namespace magbeads::render
