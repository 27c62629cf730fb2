// EGL backend without any window system: the device platform (EGL_EXT_platform_device, a GPU
// through its driver) or Mesa's surfaceless platform (EGL_MESA_platform_surfaceless, llvmpipe
// when there is no GPU).  No pbuffer: the context is made current with EGL_NO_SURFACE
// (EGL_KHR_surfaceless_context) and all drawing goes into FBOs.
//
// Order tried: hardware devices of the device platform, then surfaceless, then software
// devices.  MAGBEADS_EGL_PLATFORM=device or =surfaceless restricts the choice.
#include "render/gl_context.hpp"

#ifdef MAGBEADS_HAVE_EGL
#include <EGL/egl.h>
#include <EGL/eglext.h>
#endif

#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace magbeads::render {

#ifdef MAGBEADS_HAVE_EGL
namespace {

void* egl_lookup(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

bool has_extension(const char* list, const char* ext) {
  if (!list) return false;
  const std::size_t n = std::strlen(ext);
  for (const char* p = list; (p = std::strstr(p, ext)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: return "EGL error " + std::to_string(e);
  }
}

// eglTerminate acts on the whole display, which every context on the same platform shares:
// count users and terminate with the last one.
std::mutex display_mutex;
std::map<EGLDisplay, int> display_users;

struct Candidate {
  EGLDisplay display;
  std::string what;
};

class EglContext final : public GlContext {
 public:
  EglContext() {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!client) throw GlError("egl: no client extensions (EGL 1.5 / EGL_EXT_client_extensions needed)");
    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display) throw GlError("egl: eglGetPlatformDisplayEXT missing");
    const char* only = std::getenv("MAGBEADS_EGL_PLATFORM");
    const std::string restrict_to = only ? only : "";

    // Candidate displays in order of preference.
    std::vector<Candidate> hardware, software, surfaceless;
    if (restrict_to != "surfaceless" && has_extension(client, "EGL_EXT_platform_device")) {
      auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
      auto query_device_string =
          reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
      EGLint n = 0;
      if (query_devices && query_devices(0, nullptr, &n) && n > 0) {
        std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(n));
        query_devices(n, devices.data(), &n);
        for (EGLint i = 0; i < n; ++i) {
          const char* exts = query_device_string ? query_device_string(devices[i], EGL_EXTENSIONS) : nullptr;
          EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
          if (d == EGL_NO_DISPLAY) continue;
          const bool soft = has_extension(exts, "EGL_MESA_device_software");
          (soft ? software : hardware)
              .push_back({d, std::string("device ") + std::to_string(i) + (soft ? " (software)" : "")});
        }
      }
    }
    if (restrict_to != "device" && has_extension(client, "EGL_MESA_platform_surfaceless")) {
      EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (d != EGL_NO_DISPLAY) surfaceless.push_back({d, "surfaceless"});
    }
    std::vector<Candidate> order = hardware;
    order.insert(order.end(), surfaceless.begin(), surfaceless.end());
    order.insert(order.end(), software.begin(), software.end());
    if (order.empty())
      throw GlError("egl: neither EGL_EXT_platform_device nor EGL_MESA_platform_surfaceless gave a display");

    std::string errors;
    for (const Candidate& c : order) {
      try {
        open(c.display);
        what_ = c.what;
        load_gl_api(api_, egl_lookup, "egl");
        return;
      } catch (const GlError& e) {
        close();
        errors += std::string(errors.empty() ? "" : "; ") + c.what + ": " + e.what();
      }
    }
    throw GlError("egl: no display gave a 3.3 core context: " + errors);
  }
  ~EglContext() override { close(); }

  void make_current() override {
    if (eglGetCurrentContext() != ctx_ && !eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_))
      throw GlError("egl: eglMakeCurrent failed: " + egl_error_name(eglGetError()));
  }
  Backend backend() const override { return Backend::egl; }
  std::string description() const override {
    auto str = [&](GLenum e) {
      auto s = api_.GetString(e);
      return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    return "egl (" + what_ + "): " + str(GL_VERSION) + ", " + str(GL_RENDERER);
  }

 private:
  void open(EGLDisplay d) {
    EGLint major = 0, minor = 0;
    if (!eglInitialize(d, &major, &minor)) throw GlError("eglInitialize failed: " + egl_error_name(eglGetError()));
    {
      std::lock_guard<std::mutex> lock(display_mutex);
      ++display_users[d];
    }
    display_ = d;
    const char* exts = eglQueryString(d, EGL_EXTENSIONS);
    if (!has_extension(exts, "EGL_KHR_surfaceless_context")) throw GlError("no EGL_KHR_surfaceless_context");
    if (!eglBindAPI(EGL_OPENGL_API)) throw GlError("eglBindAPI(EGL_OPENGL_API) failed");
    EGLConfig config = nullptr;
    if (!has_extension(exts, "EGL_KHR_no_config_context")) {
      const EGLint cfg[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      EGLint n = 0;
      if (!eglChooseConfig(d, cfg, &config, 1, &n) || n < 1) throw GlError("no EGL config with EGL_OPENGL_BIT");
    }
    const EGLint attribs[] = {
        EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    ctx_ = eglCreateContext(d, config, EGL_NO_CONTEXT, attribs);
    if (ctx_ == EGL_NO_CONTEXT) throw GlError("eglCreateContext(3.3 core) failed: " + egl_error_name(eglGetError()));
    if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_))
      throw GlError("eglMakeCurrent(no surface) failed: " + egl_error_name(eglGetError()));
  }
  void close() {
    if (display_ == EGL_NO_DISPLAY) return;
    if (ctx_ != EGL_NO_CONTEXT) {
      if (eglGetCurrentContext() == ctx_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display_, ctx_);
      ctx_ = EGL_NO_CONTEXT;
    }
    std::lock_guard<std::mutex> lock(display_mutex);
    if (--display_users[display_] == 0) {
      display_users.erase(display_);
      eglTerminate(display_);
    }
    display_ = EGL_NO_DISPLAY;
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
  std::string what_;
};

}  // namespace

std::unique_ptr<GlContext> create_egl_context() { return std::make_unique<EglContext>(); }
#else
std::unique_ptr<GlContext> create_egl_context() {
  throw GlError("egl: magbeads was built without EGL (pkg-config egl not found)");
}
#endif

}  // namespace magbeads::render
