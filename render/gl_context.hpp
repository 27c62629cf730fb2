// Off-screen OpenGL contexts: OSMesa and EGL (surfaceless or device platform) behind one interface.
#pragma once

#include "render/gl_api.hpp"

#include <memory>
#include <stdexcept>
#include <string>

namespace magbeads::render {

/// Which off-screen GL implementation to use (mirrors sim::GlBackend; see frame.hpp).
enum class Backend { osmesa, egl };

/// Name of a backend: "osmesa" or "egl".
const char* backend_name(Backend b);

/// Error creating or using a GL context, or compiling a shader; what() says what failed.
struct GlError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// An OpenGL 3.3+ core-profile context with no window and no default framebuffer to speak of:
/// all drawing goes into framebuffer objects.  Not copyable; one thread.
class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes this context current on the calling thread.
  virtual void make_current() = 0;
  /// The backend that made this context.
  virtual Backend backend() const = 0;
  /// Backend, GL version and renderer strings, e.g. "egl (surfaceless): 4.5 (Core Profile) Mesa, llvmpipe".
  virtual std::string description() const = 0;
  /// The GL entry points of this context.
  const GlApi& gl() const { return api_; }

  /// Creates a context with `preferred`; if that fails and fallback is true, tries the other
  /// backend (with a warning on stderr).  Throws GlError with every reason when none works.
  static std::unique_ptr<GlContext> create(Backend preferred, bool fallback = true);
  /// How many contexts create() has made in this process (tests check that none is made).
  static long contexts_created();

 protected:
  GlContext() = default;
  GlApi api_;
};

/// Creates an OSMesa context (throws GlError when OSMesa is unavailable).
std::unique_ptr<GlContext> create_osmesa_context();
/// Creates an EGL context: surfaceless platform, else device platform (throws GlError).
std::unique_ptr<GlContext> create_egl_context();

}  // namespace magbeads::render
