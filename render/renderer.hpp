// The off-screen renderer: Frame -> RGBA image through one GL context, reused between frames.
#pragma once

#include "render/frame.hpp"
#include "render/gl_context.hpp"
#include "render/image.hpp"

#include <memory>
#include <string>
#include <string_view>

namespace magbeads::render {

/// Draws frames into framebuffer objects (multisampled when samples > 1, then resolved) and
/// reads them back.  Beads are instanced ray-cast sphere impostors; lines are screen-space
/// quads; overlays are composited on the CPU.  Owns its GL context; one thread.  Destroy it
/// before main returns (not in a static): GL drivers tear down their state in atexit handlers.
class Renderer {
 public:
  /// Where the last render() spent its wall time [ms], for benchmarks (render_bench).
  struct Timings {
    double order = 0;     ///< [ms] depth sort and occlusion culling on the CPU
    double upload = 0;    ///< [ms] instance buffer filled and sent
    double raster = 0;    ///< [ms] clear, draw calls and glFinish (the GL driver's work)
    double readback = 0;  ///< [ms] glReadPixels into the image
    double overlay = 0;   ///< [ms] text, colour bar and scale bar on the CPU
  };

  /// Creates the context (falling back to the other backend with a warning when allowed).
  explicit Renderer(Backend backend, bool fallback = true);
  /// Same, from the run parameters' enum.
  explicit Renderer(sim::GlBackend backend);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders frame at width x height with `samples` MSAA samples (1 = none; clamped to the
  /// implementation's maximum), overlays included.  Throws GlError on GL failures.
  Image render(const Frame& frame, int width, int height, int samples);
  /// The same into `out`, reusing its pixel buffer: a movie renders every frame into one
  /// image instead of allocating (and the kernel zeroing) 8 MB per 1920 x 1080 frame.
  void render_into(const Frame& frame, int width, int height, int samples, Image& out);
  /// The context in use.
  const GlContext& context() const;
  /// The phases of the last render() or render_into().
  const Timings& last_timings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Compiles one shader of the given GL type; on failure throws GlError whose text names the
/// file and line ("sphere.frag:12:3: error: ...").  Exposed for tests.
unsigned compile_shader(const GlApi& gl, unsigned type, std::string_view file_name, std::string_view source);

}  // namespace magbeads::render
