#include "render/gl_context.hpp"

#include <atomic>
#include <iostream>

namespace magbeads::render {

const char* backend_name(Backend b) { return b == Backend::osmesa ? "osmesa" : "egl"; }

void load_gl_api(GlApi& api, GlProcLookup lookup, const std::string& backend) {
#define MAGBEADS_GL_LOAD(type, name)                                                        \
  api.name = reinterpret_cast<type>(lookup("gl" #name));                                    \
  if (!api.name) throw GlError(backend + ": GL entry point gl" #name " not found");
  MAGBEADS_GL_FUNCTIONS(MAGBEADS_GL_LOAD)
#undef MAGBEADS_GL_LOAD
}

namespace {
std::atomic<long> created{0};
}  // namespace

long GlContext::contexts_created() { return created.load(); }

std::unique_ptr<GlContext> GlContext::create(Backend preferred, bool fallback) {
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
