// OSMesa backend: a core-profile context from OSMesaCreateContextAttribs (llvmpipe gives 4.5).
// OSMesa insists on a client colour buffer for MakeCurrent; we give it 1x1 pixel and draw into FBOs.
#include "render/gl_context.hpp"

#ifdef MAGBEADS_HAVE_OSMESA
#include <GL/osmesa.h>
#endif

#include <array>

namespace magbeads::render {

#ifdef MAGBEADS_HAVE_OSMESA
namespace {

void* osmesa_lookup(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext() {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_) throw GlError("osmesa: OSMesaCreateContextAttribs failed (no 3.3 core profile)");
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      OSMesaDestroyContext(ctx_);
      throw GlError("osmesa: OSMesaMakeCurrent failed");
    }
    try {
      load_gl_api(api_, osmesa_lookup, "osmesa");
    } catch (...) {
      OSMesaDestroyContext(ctx_);
      throw;
    }
  }
  ~OsmesaContext() override {
    if (OSMesaGetCurrentContext() == ctx_) OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(ctx_);
  }
  void make_current() override {
    if (OSMesaGetCurrentContext() != ctx_ && !OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw GlError("osmesa: OSMesaMakeCurrent failed");
  }
  Backend backend() const override { return Backend::osmesa; }
  std::string description() const override {
    auto str = [&](GLenum e) {
      auto s = api_.GetString(e);
      return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    return "osmesa: " + str(GL_VERSION) + ", " + str(GL_RENDERER);
  }

 private:
  OSMesaContext ctx_ = nullptr;
  std::array<unsigned char, 4> buffer_{};
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context() { return std::make_unique<OsmesaContext>(); }
#else
std::unique_ptr<GlContext> create_osmesa_context() {
  throw GlError("osmesa: magbeads was built without OSMesa (pkg-config osmesa not found)");
}
#endif

}  // namespace magbeads::render
