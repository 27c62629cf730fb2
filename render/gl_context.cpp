#include "render/gl_context.hpp"

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <string>

namespace magbeads::render {

const char* backend_name(Backend b) { return b == Backend::osmesa ? "osmesa" : "egl"; }

void load_gl_api(GlApi& api, GlProcLookup lookup, const std::string& backend) {
#define MAGBEADS_GL_LOAD(type, name)                     \
  api.name = reinterpret_cast<type>(lookup("gl" #name)); \
  if (!api.name) throw GlError(backend + ": GL entry point gl" #name " not found");
  MAGBEADS_GL_FUNCTIONS(MAGBEADS_GL_LOAD)
#undef MAGBEADS_GL_LOAD
}

namespace {
std::atomic<long> created{0};
}  // namespace

long GlContext::contexts_created() { return created.load(); }

namespace {
// llvmpipe (Mesa's software rasteriser, what OSMesa and headless EGL give here)
// splits a frame into tiles and shades them on LP_NUM_THREADS threads, one per core
// by default.  Tiles hold very different numbers of beads, so with one thread per
// core some cores idle at the end of every frame; more threads than cores balance
// the load: on 2 cores the 1920 x 1080 benchmark frame took ~20 ms with 2 threads,
// ~17 ms with 4 and, after the square impostors, 14.0 ms with 4 against 12.2 ms with
// 16 (docs/benchmarks.md).  So: llvmpipe's maximum, 16, on every machine.  A user's
// own LP_NUM_THREADS is kept.  Mesa reads the variable when the first context is
// made, so set it before that.
void tune_llvmpipe() {
  if (std::getenv("LP_NUM_THREADS")) return;
  const std::string n = std::to_string(16);  // llvmpipe's maximum (LP_MAX_THREADS in Mesa 22)
  ::setenv("LP_NUM_THREADS", n.c_str(), 0);
}
}  // namespace

std::unique_ptr<GlContext> GlContext::create(Backend preferred, bool fallback) {
  tune_llvmpipe();
  auto make = [](Backend b) {
    auto c = b == Backend::osmesa ? create_osmesa_context() : create_egl_context();
    ++created;
    return c;
  };
  std::string first_error;
  try {
    return make(preferred);
  } catch (const GlError& e) {
    first_error = e.what();
    if (!fallback) throw;
  }
  const Backend other = preferred == Backend::osmesa ? Backend::egl : Backend::osmesa;
  try {
    auto ctx = make(other);
    std::cerr << "magbeads: warning: GL backend " << backend_name(preferred) << " failed (" << first_error
              << "); using " << backend_name(other) << "\n";
    return ctx;
  } catch (const GlError& e) {
    throw GlError("no off-screen OpenGL 3.3 context available: " + first_error + "; " + e.what() +
                  " (install libosmesa6 or libegl-mesa0 / a GPU EGL driver)");
  }
}

}  // namespace magbeads::render
