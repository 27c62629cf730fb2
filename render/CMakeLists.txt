# The off-screen renderer: snapshot -> Frame -> GL (OSMesa or EGL) -> RGBA -> PNG / MP4.
# Public headers are included as "render/<name>.hpp".  Like the sim layers (sim/CMakeLists.txt)
# the include path holds this folder and what it links, not the source root: the renderer links
# sim/io for the scene's views (sim/model) and snapshots, and so reaches the layers below io
# (physics, model), never init, analysis or run.
#
# GL entry points: we link neither libGL nor libOpenGL; each context loads its functions
# through OSMesaGetProcAddress or eglGetProcAddress (render/gl_api.hpp).  Each backend is
# compiled when pkg-config finds it; at least one is required.
find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED CONFIG)
pkg_check_modules(MAGBEADS_OSMESA IMPORTED_TARGET osmesa)
pkg_check_modules(MAGBEADS_EGL IMPORTED_TARGET egl)
pkg_check_modules(MAGBEADS_FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(MAGBEADS_PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(MAGBEADS_AV REQUIRED IMPORTED_TARGET GLOBAL libavcodec libavformat libavutil)
if(NOT MAGBEADS_OSMESA_FOUND AND NOT MAGBEADS_EGL_FOUND)
  message(FATAL_ERROR "magbeads_render needs OSMesa (libosmesa6-dev) or EGL (libegl-dev)")
endif()

# Shaders: every file of shaders/ becomes a raw string literal in shaders_embedded.cpp.
set(MAGBEADS_SHADERS sphere.vert sphere.frag line.vert line.frag)
set(shader_files ${MAGBEADS_SHADERS})
list(TRANSFORM shader_files PREPEND ${PROJECT_SOURCE_DIR}/shaders/)
string(REPLACE ";" "," shader_arg "${MAGBEADS_SHADERS}")
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/shaders_embedded.cpp)
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${PROJECT_SOURCE_DIR}/shaders -DSHADERS=${shader_arg} -DOUT=${embedded}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${shader_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)

add_library(magbeads_render STATIC
  camera.cpp
  colormap.cpp
  frame.cpp
  image.cpp
  layout.cpp
  page.cpp
  chart.cpp
  overlay.cpp
  gl_context.cpp
  gl_context_osmesa.cpp
  gl_context_egl.cpp
  renderer.cpp
  video.cpp
  filmer.cpp
  panel.cpp
  render_command.cpp
  ${embedded}
)
set(render_root ${CMAKE_BINARY_DIR}/layers/render)
file(MAKE_DIRECTORY ${render_root})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${render_root}/render SYMBOLIC)
target_include_directories(magbeads_render PUBLIC $<BUILD_INTERFACE:${render_root}>)
target_link_libraries(magbeads_render
  PUBLIC magbeads_io glm::glm
  PRIVATE magbeads_flags PkgConfig::MAGBEADS_FREETYPE PkgConfig::MAGBEADS_PNG PkgConfig::MAGBEADS_AV)
if(MAGBEADS_OSMESA_FOUND)
  target_link_libraries(magbeads_render PRIVATE PkgConfig::MAGBEADS_OSMESA)
  target_compile_definitions(magbeads_render PRIVATE MAGBEADS_HAVE_OSMESA=1)
endif()
if(MAGBEADS_EGL_FOUND)
  target_link_libraries(magbeads_render PRIVATE PkgConfig::MAGBEADS_EGL)
  target_compile_definitions(magbeads_render PRIVATE MAGBEADS_HAVE_EGL=1)
endif()

# Benchmark: ms per frame for drawing, PNG and H.264 (not a test; prints a table).
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE magbeads_render magbeads_flags)
