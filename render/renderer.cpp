// Design note: how a Frame becomes pixels.
//
// 1. An FBO of the requested size (colour RGBA8 + depth 24, multisampled when samples > 1) is
//    taken from a small cache, so a movie allocates once.
// 2. Spheres: one instanced draw of 4-vertex squares; sphere.frag ray-casts each bead.  With
//    MSAA or a perspective camera it writes gl_FragDepth, which rules out early depth rejection
//    in llvmpipe; an orthographic view with one sample keeps the square's depth (the bead
//    centre's) and relies on the back-to-front order.  In orthographic views beads hidden
//    behind nearer ones are culled on the CPU first (occlusion_cull: a side
//    view of a whole cell has ~60 beads along each line of sight).  Rim coverage goes to alpha:
//    with MSAA through alpha-to-coverage (alpha-to-one keeps alpha 1); with one sample the
//    beads are drawn back to front and their rims blended (for disjoint equal spheres in an
//    orthographic view, centre depth order is exactly the per-pixel order).
// 3. Lines: one instanced draw of screen-space quads.
// 4. The multisampled FBO is resolved into a single-sample one (glBlitFramebuffer), glFinish,
//    glReadPixels.  GL reads bottom-up; instead of copying rows afterwards the projection is
//    mirrored in y, so the bottom GL row is the top image row and the read lands top-down.
// 5. Overlays (text, colour bar, scale bar) are drawn on the CPU (overlay.cpp).
// With overlays the scene is drawn into a viewport inside the image, the cell rectangle of
// layout_frame() (layout.hpp) grown by its bleed, and the overlays go in the margins around it.
#include "render/renderer.hpp"

#include "render/layout.hpp"
#include "render/overlay.hpp"
#include "render/shaders.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <regex>
#include <string>
#include <vector>

namespace magbeads::render {

unsigned compile_shader(const GlApi& gl, unsigned type, std::string_view file_name, std::string_view source) {
  const GLuint s = gl.CreateShader(type);
  const GLchar* src = source.data();
  const GLint len = static_cast<GLint>(source.size());
  gl.ShaderSource(s, 1, &src, &len);
  gl.CompileShader(s);
  GLint ok = GL_FALSE;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return s;
  GLint log_len = 0;
  gl.GetShaderiv(s, GL_INFO_LOG_LENGTH, &log_len);
  std::string log(static_cast<std::size_t>(std::max(log_len, 1)), '\0');
  gl.GetShaderInfoLog(s, static_cast<GLsizei>(log.size()), nullptr, log.data());
  log.resize(std::strlen(log.c_str()));
  gl.DeleteShader(s);
  // Source string 0 is the file itself: Mesa writes "0:LINE(COL): ", NVIDIA "0(LINE) : ".
  const std::string name(file_name);
  log = std::regex_replace(log, std::regex(R"((^|\n)0:(\d+)\((\d+)\): )"), "$1" + name + ":$2:$3: ");
  log = std::regex_replace(log, std::regex(R"((^|\n)0\((\d+)\) ?: )"), "$1" + name + ":$2: ");
  throw GlError("shader " + name + " does not compile:\n" + log);
}

namespace {

// A shader's source with `#define` lines after its #version line, and a #line directive so
// that compile errors still quote the file's own line numbers.
std::string with_defines(std::string_view source, std::string_view defines) {
  if (defines.empty()) return std::string(source);
  const std::size_t eol = source.find('\n');
  if (eol == std::string_view::npos) return std::string(source);
  return std::string(source.substr(0, eol + 1)) + std::string(defines) + "#line 2\n" +
         std::string(source.substr(eol + 1));
}

// Links vert + frag; `defines` ("#define NAME\n" lines) go into the fragment shader.
GLuint link_program(const GlApi& gl, std::string_view vert, std::string_view frag, std::string_view defines = {}) {
  const GLuint vs = compile_shader(gl, GL_VERTEX_SHADER, vert, shader_source(vert));
  GLuint fs = 0;
  try {
    fs = compile_shader(gl, GL_FRAGMENT_SHADER, frag, with_defines(shader_source(frag), defines));
  } catch (...) {
    gl.DeleteShader(vs);
    throw;
  }
  const GLuint p = gl.CreateProgram();
  gl.AttachShader(p, vs);
  gl.AttachShader(p, fs);
  gl.LinkProgram(p);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = GL_FALSE;
  gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[4096] = {};
    gl.GetProgramInfoLog(p, sizeof log, nullptr, log);
    gl.DeleteProgram(p);
    throw GlError("program " + std::string(vert) + " + " + std::string(frag) + " does not link:\n" + log);
  }
  return p;
}

// Drawing order of the spheres, back to front, without those an orthographic view cannot show.
// A bitmap marks the pixels already hidden behind the opaque interior of a nearer bead; going
// nearest first, a bead whose every pixel (rim included) is marked is dropped.  For equal,
// disjoint spheres the nearer centre wins every shared pixel, so this is exact; soft-contact
// overlaps (< 10 % of a) change nothing visible.  Spans of a row are tested 64 pixels at a time.
class CoverageBitmap {
 public:
  CoverageBitmap(int w, int h) : w_(w), h_(h), words_((w + 63) / 64), bits_(static_cast<std::size_t>(words_) * h, 0) {}
  // True when every pixel x0..x1 of row y is marked (pixels outside the image count as hidden).
  bool all(int y, int x0, int x1) const {
    if (y < 0 || y >= h_) return true;
    x0 = std::max(x0, 0);
    x1 = std::min(x1, w_ - 1);
    for (int x = x0; x <= x1;) {
      const int word = x / 64, bit = x % 64, n = std::min(64 - bit, x1 - x + 1);
      const std::uint64_t mask = (n == 64 ? ~0ULL : ((1ULL << n) - 1)) << bit;
      if ((bits_[static_cast<std::size_t>(y) * words_ + word] & mask) != mask) return false;
      x += n;
    }
    return true;
  }
  void mark(int y, int x0, int x1) {
    if (y < 0 || y >= h_) return;
    x0 = std::max(x0, 0);
    x1 = std::min(x1, w_ - 1);
    for (int x = x0; x <= x1;) {
      const int word = x / 64, bit = x % 64, n = std::min(64 - bit, x1 - x + 1);
      bits_[static_cast<std::size_t>(y) * words_ + word] |= (n == 64 ? ~0ULL : ((1ULL << n) - 1)) << bit;
      x += n;
    }
  }

 private:
  int w_, h_, words_;
  std::vector<std::uint64_t> bits_;
};

// The camera's window is drawn on a w x h cell; the viewport (and the bitmap) reaches `bleed`
// pixels beyond it on every side.
std::vector<std::uint32_t> draw_order(const Frame& frame, const glm::mat4& view, int w, int h, int bleed) {
  const std::size_t n = frame.spheres.size();
  const bool ortho = frame.camera.projection == Camera::Projection::orthographic;
  std::vector<float> depth(n);
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3 c = glm::vec3(view * glm::vec4(frame.spheres[i].centre, 1.0f));
    depth[i] = ortho ? -c.z : glm::length(c);
    order[i] = static_cast<std::uint32_t>(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return depth[a] < depth[b]; });
  if (ortho) {
    const float px = frame.camera.pixel_size(w, h);
    const glm::vec2 half = frame.camera.window_half_extent(w, h) + glm::vec2(static_cast<float>(bleed) * px);
    CoverageBitmap hidden(w + 2 * bleed, h + 2 * bleed);
    std::vector<std::uint32_t> kept;
    kept.reserve(n);
    for (std::uint32_t i : order) {
      const Sphere& s = frame.spheres[i];
      const glm::vec3 c = glm::vec3(view * glm::vec4(s.centre, 1.0f));
      // Pixel coordinates, y down (the image is mirrored in y, so down = -view y).
      const float cx = (c.x + half.x) / px, cy = (half.y - c.y) / px, r = s.radius / px;
      const float ro = r + 0.5f;  // anti-aliased rim
      const int ya = static_cast<int>(std::floor(cy - ro)), yb = static_cast<int>(std::ceil(cy + ro));
      bool visible = false;
      for (int y = ya; y <= yb && !visible; ++y) {
        const float dy = y + 0.5f - cy;
        if (dy * dy >= ro * ro) continue;
        const float hw = std::sqrt(ro * ro - dy * dy);
        visible =
            !hidden.all(y, static_cast<int>(std::ceil(cx - hw - 0.5f)), static_cast<int>(std::floor(cx + hw - 0.5f)));
      }
      if (!visible) continue;
      kept.push_back(i);
      if (s.color.a < 1.0f) continue;  // translucent beads hide nothing
      const float ri = r - 1.0f;
      for (int y = ya; y <= yb; ++y) {
        const float dy = y + 0.5f - cy;
        if (ri <= 0.0f || dy * dy >= ri * ri) continue;
        const float hw = std::sqrt(ri * ri - dy * dy);
        hidden.mark(y, static_cast<int>(std::ceil(cx - hw - 0.5f)), static_cast<int>(std::floor(cx + hw - 0.5f)));
      }
    }
    order.swap(kept);
  }
  std::reverse(order.begin(), order.end());  // back to front
  return order;
}

struct Target {
  int w = 0, h = 0, samples = 0;
  GLuint draw_fbo = 0, resolve_fbo = 0;
  GLuint color_rb = 0, depth_rb = 0, resolve_rb = 0;
};

// Milliseconds between laps (Renderer::Timings), the first from construction.
class Stopwatch {
 public:
  double lap() {
    const auto now = clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - mark_).count();
    mark_ = now;
    return ms;
  }

 private:
  using clock = std::chrono::steady_clock;
  clock::time_point mark_ = clock::now();
};

// Where and how the scene is drawn: its viewport, the cell the camera's window is made for,
// and the camera's matrices.
struct SceneView {
  Rect port;
  int cw = 0, ch = 0;
  glm::mat4 view, proj;
  bool ortho = false;
};

// The scene's viewport: the whole image, or with overlays the cell rectangle (grown by
// the bleed) that the layout leaves beside them.  Image rows are GL rows here (the
// projection is mirrored in y), so the layout's top-down rectangle is used as it is.
SceneView scene_view(const Camera& cam, const Layout& layout) {
  SceneView sv;
  sv.port = layout.scene();
  sv.cw = layout.cell.w;
  sv.ch = layout.cell.h;
  // Mirrored in y, and the camera's window (made for the cell) shrunk to its share of the
  // viewport, which is wider by the bleed.
  const float sx = static_cast<float>(sv.cw) / static_cast<float>(sv.port.w),
              sy = static_cast<float>(sv.ch) / static_cast<float>(sv.port.h);
  const glm::mat4 to_viewport = glm::mat4(sx, 0, 0, 0, 0, -sy, 0, 0, 0, 0, 1.0f, 0, 0, 0, 0, 1.0f);
  sv.view = cam.view_matrix();
  sv.proj = to_viewport * cam.projection_matrix(sv.cw, sv.ch);
  sv.ortho = cam.projection == Camera::Projection::orthographic;
  return sv;
}
}  // namespace

struct Renderer::Impl {
  std::unique_ptr<GlContext> ctx;
  // The sphere program in three variants: [0] perspective with exact depth, [1] orthographic
  // with exact depth (MSAA), [2] orthographic, one sample, depth from the draw order.
  struct SphereProgram {
    GLuint prog = 0;
    GLint view, proj, depth, ortho, pixel, light, half, shading;
  };
  SphereProgram spheres[3]{};
  GLuint line_prog = 0;
  GLuint quad_vbo = 0, line_quad_vbo = 0, sphere_vbo = 0, line_vbo = 0;
  GLuint sphere_vao = 0, line_vao = 0;
  GLint max_samples = 1;
  std::vector<Target> targets;  // most recently used last
  std::vector<float> scratch;

  struct {
    GLint view_proj, viewport;
  } lu{};

  const GlApi& gl() const { return ctx->gl(); }

  explicit Impl(std::unique_ptr<GlContext> c) : ctx(std::move(c)) {
    const GlApi& g = gl();
    const char* defines[3] = {"#define EXACT_DEPTH\n", "#define ORTHO\n#define EXACT_DEPTH\n", "#define ORTHO\n"};
    for (int k = 0; k < 3; ++k) {
      SphereProgram& sp = spheres[k];
      sp.prog = link_program(g, "sphere.vert", "sphere.frag", defines[k]);
      const auto loc = [&](const char* name) { return g.GetUniformLocation(sp.prog, name); };
      sp.view = loc("u_view");
      sp.proj = loc("u_proj");
      sp.depth = loc("u_depth");
      sp.ortho = loc("u_ortho");
      sp.pixel = loc("u_pixel");
      sp.light = loc("u_light");
      sp.half = loc("u_half");
      sp.shading = loc("u_shading");
    }
    line_prog = link_program(g, "line.vert", "line.frag");
    lu = {g.GetUniformLocation(line_prog, "u_view_proj"), g.GetUniformLocation(line_prog, "u_viewport")};
    g.GetIntegerv(GL_MAX_SAMPLES, &max_samples);

    // Quad corners, shared by both programs.
    // The square circumscribing the unit circle (a triangle strip), and the line quad.  A square
    // wastes 21% of its area around the silhouette where an octagon wastes 5%, but llvmpipe's
    // cost is per triangle as much as per fragment: 2 triangles per bead instead of 6 draw a
    // 1080p frame of 2291 beads in 12 ms instead of 15 (docs/benchmarks.md).
    const float sphere_quad[8] = {-1, -1, 1, -1, -1, 1, 1, 1};
    const float line_quad[] = {0, -1, 1, -1, 0, 1, 1, 1};
    GLuint quads[2];
    g.GenBuffers(2, quads);
    quad_vbo = quads[0];
    line_quad_vbo = quads[1];
    g.BindBuffer(GL_ARRAY_BUFFER, quads[0]);
    g.BufferData(GL_ARRAY_BUFFER, sizeof sphere_quad, sphere_quad, GL_STATIC_DRAW);
    g.BindBuffer(GL_ARRAY_BUFFER, quads[1]);
    g.BufferData(GL_ARRAY_BUFFER, sizeof line_quad, line_quad, GL_STATIC_DRAW);
    g.GenBuffers(1, &sphere_vbo);
    g.GenBuffers(1, &line_vbo);

    auto attrib = [&](GLuint loc, int n, int stride, int offset, GLuint divisor) {
      g.EnableVertexAttribArray(loc);
      g.VertexAttribPointer(loc, n, GL_FLOAT, GL_FALSE, stride * 4,
                            reinterpret_cast<const void*>(static_cast<std::uintptr_t>(offset * 4)));
      g.VertexAttribDivisor(loc, divisor);
    };
    // Sphere instances: centre (3), radius (1), colour (4).
    g.GenVertexArrays(1, &sphere_vao);
    g.BindVertexArray(sphere_vao);
    g.BindBuffer(GL_ARRAY_BUFFER, quads[0]);
    attrib(0, 2, 2, 0, 0);
    g.BindBuffer(GL_ARRAY_BUFFER, sphere_vbo);
    attrib(1, 3, 8, 0, 1);
    attrib(2, 1, 8, 3, 1);
    attrib(3, 4, 8, 4, 1);
    // Line instances: a (3), b (3), colour (4), width (1).
    g.GenVertexArrays(1, &line_vao);
    g.BindVertexArray(line_vao);
    g.BindBuffer(GL_ARRAY_BUFFER, quads[1]);
    attrib(0, 2, 2, 0, 0);
    g.BindBuffer(GL_ARRAY_BUFFER, line_vbo);
    attrib(1, 3, 11, 0, 1);
    attrib(2, 3, 11, 3, 1);
    attrib(3, 4, 11, 6, 1);
    attrib(4, 1, 11, 10, 1);
    g.BindVertexArray(0);
    check("renderer setup");
  }

  ~Impl() {
    ctx->make_current();
    const GlApi& g = gl();
    for (Target& t : targets) release(t);
    g.DeleteVertexArrays(1, &sphere_vao);
    g.DeleteVertexArrays(1, &line_vao);
    g.DeleteBuffers(1, &sphere_vbo);
    g.DeleteBuffers(1, &line_vbo);
    const GLuint quads[2] = {quad_vbo, line_quad_vbo};
    g.DeleteBuffers(2, quads);
    for (const SphereProgram& sp : spheres) g.DeleteProgram(sp.prog);
    g.DeleteProgram(line_prog);
  }

  void check(const char* where) const {
    const GLenum e = gl().GetError();
    if (e != GL_NO_ERROR)
      throw GlError(std::string(where) + ": GL error 0x" + [&] {
        char b[16];
        std::snprintf(b, sizeof b, "%04x", e);
        return std::string(b);
      }());
  }

  void release(Target& t) {
    const GlApi& g = gl();
    GLuint fbos[2] = {t.draw_fbo, t.resolve_fbo};
    GLuint rbs[3] = {t.color_rb, t.depth_rb, t.resolve_rb};
    g.DeleteFramebuffers(t.resolve_fbo ? 2 : 1, fbos);
    g.DeleteRenderbuffers(t.resolve_rb ? 3 : 2, rbs);
  }

  Target& target(int w, int h, int samples) {
    for (std::size_t i = 0; i < targets.size(); ++i) {
      if (targets[i].w == w && targets[i].h == h && targets[i].samples == samples) {
        std::rotate(targets.begin() + static_cast<long>(i), targets.begin() + static_cast<long>(i) + 1, targets.end());
        return targets.back();
      }
    }
    if (targets.size() >= 4) {
      release(targets.front());
      targets.erase(targets.begin());
    }
    const GlApi& g = gl();
    Target t{w, h, samples};
    auto storage = [&](GLenum format) {
      if (samples > 1)
        g.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, w, h);
      else
        g.RenderbufferStorage(GL_RENDERBUFFER, format, w, h);
    };
    g.GenFramebuffers(1, &t.draw_fbo);
    g.BindFramebuffer(GL_FRAMEBUFFER, t.draw_fbo);
    g.GenRenderbuffers(1, &t.color_rb);
    g.BindRenderbuffer(GL_RENDERBUFFER, t.color_rb);
    storage(GL_RGBA8);
    g.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.color_rb);
    g.GenRenderbuffers(1, &t.depth_rb);
    g.BindRenderbuffer(GL_RENDERBUFFER, t.depth_rb);
    storage(GL_DEPTH_COMPONENT24);
    g.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth_rb);
    if (g.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw GlError("framebuffer " + std::to_string(w) + "x" + std::to_string(h) + " with " + std::to_string(samples) +
                    " samples is incomplete");
    if (samples > 1) {
      g.GenFramebuffers(1, &t.resolve_fbo);
      g.BindFramebuffer(GL_FRAMEBUFFER, t.resolve_fbo);
      g.GenRenderbuffers(1, &t.resolve_rb);
      g.BindRenderbuffer(GL_RENDERBUFFER, t.resolve_rb);
      g.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
      g.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.resolve_rb);
      if (g.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw GlError("resolve framebuffer is incomplete");
    }
    check("framebuffer allocation");
    targets.push_back(t);
    return targets.back();
  }

  Renderer::Timings timings;

  // The image size against the context's limit; makes the context current.
  void begin(int w, int h) {
    if (w <= 0 || h <= 0) throw GlError("image size must be positive");
    ctx->make_current();
    GLint max_size = 0;
    gl().GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (w > max_size || h > max_size)
      throw GlError("image larger than GL_MAX_RENDERBUFFER_SIZE " + std::to_string(max_size));
  }

  // Clears the whole image (glClear ignores the viewport), then sets the scene's viewport.
  void clear(const Target& t, const glm::vec4& bg, const Rect& port) {
    const GlApi& g = gl();
    g.BindFramebuffer(GL_FRAMEBUFFER, t.draw_fbo);
    g.ClearColor(bg.r, bg.g, bg.b, bg.a);
    g.ClearDepth(1.0);
    g.DepthMask(GL_TRUE);
    g.Enable(GL_DEPTH_TEST);
    g.DepthFunc(GL_LESS);
    g.Disable(GL_BLEND);
    g.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    g.Viewport(port.x, port.y, port.w, port.h);
  }

  // The spheres' instances in the given order: centre, radius, colour.
  void upload_spheres(const Frame& frame, const std::vector<std::uint32_t>& order) {
    scratch.resize(order.size() * 8);
    float* p = scratch.data();
    for (std::uint32_t i : order) {
      const Sphere& s = frame.spheres[i];
      *p++ = s.centre.x;
      *p++ = s.centre.y;
      *p++ = s.centre.z;
      *p++ = s.radius;
      *p++ = s.color.r;
      *p++ = s.color.g;
      *p++ = s.color.b;
      *p++ = s.color.a;
    }
    const GlApi& g = gl();
    g.BindBuffer(GL_ARRAY_BUFFER, sphere_vbo);
    g.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(scratch.size() * 4), scratch.data(), GL_STREAM_DRAW);
  }

  void use_sphere_program(const SphereProgram& sp, const Frame& frame, const SceneView& sv) {
    const GlApi& g = gl();
    g.UseProgram(sp.prog);
    g.UniformMatrix4fv(sp.view, 1, GL_FALSE, glm::value_ptr(sv.view));
    g.UniformMatrix4fv(sp.proj, 1, GL_FALSE, glm::value_ptr(sv.proj));
    g.Uniform1i(sp.ortho, sv.ortho ? 1 : 0);
    g.Uniform1f(sp.pixel, frame.camera.pixel_size(sv.cw, sv.ch));
    g.Uniform4f(sp.depth, sv.proj[2][2], sv.proj[3][2], sv.proj[2][3], sv.proj[3][3]);
    const glm::vec3 l = glm::normalize(frame.lighting.direction);
    g.Uniform3f(sp.light, l.x, l.y, l.z);
    const glm::vec3 half = glm::normalize(l + glm::vec3(0.0f, 0.0f, 1.0f));  // towards the eye: +z
    g.Uniform3f(sp.half, half.x, half.y, half.z);
    g.Uniform4f(sp.shading, frame.lighting.ambient, frame.lighting.diffuse, frame.lighting.specular,
                frame.lighting.shininess);
  }

  void draw_spheres(const Frame& frame, const SceneView& sv, int bleed, int samples, Stopwatch& clock) {
    timings.raster = clock.lap();  // setup; the clear is queued here and done with the draws
    const std::vector<std::uint32_t> order = draw_order(frame, sv.view, sv.cw, sv.ch, bleed);
    timings.order = clock.lap();
    upload_spheres(frame, order);
    timings.upload = clock.lap();
    // One sample in an orthographic view: the back-to-front order alone decides what is seen
    // (draw_order), so the shader keeps the impostor's depth and llvmpipe tests it early.
    use_sphere_program(spheres[!sv.ortho ? 0 : samples > 1 ? 1 : 2], frame, sv);
    const GlApi& g = gl();
    if (samples > 1) {
      g.Enable(GL_SAMPLE_ALPHA_TO_COVERAGE);
      g.Enable(GL_SAMPLE_ALPHA_TO_ONE);
    } else {
      g.Enable(GL_BLEND);
      g.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    }
    g.BindVertexArray(sphere_vao);
    g.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(order.size()));
    g.Disable(GL_SAMPLE_ALPHA_TO_COVERAGE);
    g.Disable(GL_SAMPLE_ALPHA_TO_ONE);
    g.Disable(GL_BLEND);
  }

  // The lines' instances: both ends, colour, width.
  void upload_lines(const Frame& frame) {
    scratch.resize(frame.lines.size() * 11);
    float* p = scratch.data();
    for (const Line& ln : frame.lines) {
      *p++ = ln.a.x;
      *p++ = ln.a.y;
      *p++ = ln.a.z;
      *p++ = ln.b.x;
      *p++ = ln.b.y;
      *p++ = ln.b.z;
      *p++ = ln.color.r;
      *p++ = ln.color.g;
      *p++ = ln.color.b;
      *p++ = ln.color.a;
      *p++ = ln.width;
    }
    const GlApi& g = gl();
    g.BindBuffer(GL_ARRAY_BUFFER, line_vbo);
    g.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(scratch.size() * 4), scratch.data(), GL_STREAM_DRAW);
  }

  void draw_lines(const Frame& frame, const SceneView& sv) {
    upload_lines(frame);
    const GlApi& g = gl();
    g.UseProgram(line_prog);
    const glm::mat4 vp = sv.proj * sv.view;
    g.UniformMatrix4fv(lu.view_proj, 1, GL_FALSE, glm::value_ptr(vp));
    g.Uniform2f(lu.viewport, static_cast<float>(sv.port.w), static_cast<float>(sv.port.h));
    g.BindVertexArray(line_vao);
    g.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(frame.lines.size()));
  }

  // Makes the finished image the read framebuffer (resolving the samples), and waits for it.
  void finish(const Target& t, int w, int h, int samples) {
    const GlApi& g = gl();
    if (samples > 1) {
      g.BindFramebuffer(GL_READ_FRAMEBUFFER, t.draw_fbo);
      g.BindFramebuffer(GL_DRAW_FRAMEBUFFER, t.resolve_fbo);
      g.BlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      g.BindFramebuffer(GL_READ_FRAMEBUFFER, t.resolve_fbo);
    } else {
      g.BindFramebuffer(GL_READ_FRAMEBUFFER, t.draw_fbo);
    }
    g.Finish();
  }

  void read_back(int w, int h, Image& img) {
    // Every byte is overwritten by the read-back: resize without filling.
    img.width = w;
    img.height = h;
    img.rgba.resize(static_cast<std::size_t>(w) * h * 4);
    const GlApi& g = gl();
    g.PixelStorei(GL_PACK_ALIGNMENT, 1);
    g.ReadBuffer(GL_COLOR_ATTACHMENT0);
    g.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
    g.BindFramebuffer(GL_FRAMEBUFFER, 0);
    check("render");
  }

  void render(const Frame& frame, int w, int h, int samples, Image& img) {
    Stopwatch clock;
    timings = {};
    begin(w, h);
    samples = std::clamp(samples, 1, std::max(1, max_samples));
    const Target& t = target(w, h, samples);
    const Layout layout = layout_frame(frame, w, h);
    const SceneView sv = scene_view(frame.camera, layout);
    clear(t, frame.background, sv.port);
    if (!frame.spheres.empty()) draw_spheres(frame, sv, layout.bleed, samples, clock);
    if (!frame.lines.empty()) draw_lines(frame, sv);
    gl().BindVertexArray(0);
    finish(t, w, h, samples);
    timings.raster += clock.lap();
    read_back(w, h, img);
    timings.readback = clock.lap();
    draw_overlays(img, frame, layout);
    timings.overlay = clock.lap();
  }
};

Renderer::Renderer(Backend backend, bool fallback)
    : impl_(std::make_unique<Impl>(GlContext::create(backend, fallback))) {}
Renderer::Renderer(sim::GlBackend backend) : Renderer(to_backend(backend)) {}
Renderer::~Renderer() = default;

Image Renderer::render(const Frame& frame, int width, int height, int samples) {
  Image img;
  impl_->render(frame, width, height, samples, img);
  return img;
}

void Renderer::render_into(const Frame& frame, int width, int height, int samples, Image& out) {
  impl_->render(frame, width, height, samples, out);
}

const GlContext& Renderer::context() const { return *impl_->ctx; }
const Renderer::Timings& Renderer::last_timings() const { return impl_->timings; }

}  // namespace magbeads::render
