// Stage 4: drawing a frame. Per draw the camera-relative matrix V * C * F is composed in double
// and only then rounded to float (docs/math.md, Precision); lights go to camera space the same
// way, and per draw on to the primitive's stored frame with the eye, where the fragment shader
// works (shaders.cpp). Hyperbolic frames use the reversed [0, 1] depth (perspective_reversed).
// Passes per geometry:
//   euclidean, hyperbolic  one pass;
//   elliptic               p and -p in one depth range (points are diameters: every object is
//                          seen twice, in front and behind; Sect. 7);
//   spherical              p in the near half of the depth range, -p in the far half: the far
//                          pass shows what lies more than pi away along each ray.
// Opaque and masked primitives first, then blended ones back to front across all passes.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string_view>

#include "curvify/render.h"
#include "gl.h"
#include "gpu_scene.h"
#include "shaders.h"

namespace curvify {

namespace {

constexpr double kPi = std::numbers::pi;

struct Pass {
  double anti;        // +1, or -1 for the antipodal / far copy
  double depth_near;  // glDepthRange
  double depth_far;
  double path_offset;  // curved units added to the eye path
};

std::vector<Pass> passes(Geometry g) {
  if (g == Geometry::elliptic) return {{1, 0, 1, 0}, {-1, 0, 1, 0}};
  if (g == Geometry::spherical) return {{1, 0, 0.5, 0}, {-1, 0.5, 1, kPi}};
  return {{1, 0, 1, 0}};
}

std::array<float, 16> to_float(const Mat4& m, double scale = 1) {
  std::array<float, 16> f;
  for (std::size_t i = 0; i < 16; ++i) f[i] = float(m.m[i] * scale);
  return f;
}

// The length of the viewing geodesic to a camera-space point (as the shader's eye_path).
double eye_path(Geometry g, const Vec4& p) {
  const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
  if (curvature_sign(g) > 0) return std::atan2(r, p.w);
  if (curvature_sign(g) < 0) return std::atanh(std::min(r / p.w, 1 - 1e-16));
  return r / p.w;
}

struct Framebuffer {
  GLuint fbo = 0;
  GLuint color = 0, depth = 0;  // renderbuffers
  int width = 0, height = 0, samples = 0;
  GLenum format = 0;

  void destroy() {
    if (fbo) glDeleteFramebuffers(1, &fbo);
    if (color) glDeleteRenderbuffers(1, &color);
    if (depth) glDeleteRenderbuffers(1, &depth);
    *this = {};
  }
  // (Re)creates it when it is too small or the samples or format change; frames draw into its
  // lower left w x h, so a smaller frame (auto exposure's meter pass) reuses it. Depth is
  // 32-bit float.
  void ensure(int w, int h, int s, GLenum f, bool with_depth) {
    if (fbo && w <= width && h <= height && s == samples && f == format) return;
    w = std::max(w, width), h = std::max(h, height);
    destroy();
    width = w, height = h, samples = s, format = f;
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenRenderbuffers(1, &color);
    glBindRenderbuffer(GL_RENDERBUFFER, color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, s > 1 ? s : 0, f, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    if (with_depth) {
      glGenRenderbuffers(1, &depth);
      glBindRenderbuffer(GL_RENDERBUFFER, depth);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, s > 1 ? s : 0, GL_DEPTH_COMPONENT32F, w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    }
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw Error("framebuffer " + std::to_string(w) + "x" + std::to_string(h) + " with " +
                  std::to_string(s) + " samples is incomplete (status " + std::to_string(status) +
                  ")");
    gl::check("creating a framebuffer");
  }
};

bool has_clip_control() {
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major > 4 || (major == 4 && minor >= 5)) return true;
  GLint count = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &count);
  for (GLint i = 0; i < count; ++i) {
    const char* name = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, GLuint(i)));
    if (name && std::string_view(name) == "GL_ARB_clip_control") return true;
  }
  return false;
}

}  // namespace

std::optional<Shading> parse_shading(std::string_view name) {
  if (name == "lit") return Shading::lit;
  if (name == "unlit") return Shading::unlit;
  if (name == "normals") return Shading::normals;
  if (name == "depth") return Shading::depth;
  return std::nullopt;
}

namespace {

// A light in camera space (double); each draw carries it on to its stored frame.
struct CameraLight {
  Vec4 position, direction;
  std::array<float, 3> radiance;
  float cos_outer, cos_inner, range;  // cos_outer -2: a point light
};

// What every draw of a frame shares.
struct Frame {
  Geometry g = Geometry::euclidean;
  double R = 1;  // the curvature radius
  Mat4 V, P;     // view and projection
  std::vector<CameraLight> lights;
  const CurvedShader* current = nullptr;               // the program in use
  std::vector<float> light_position, light_direction;  // per draw, in its stored frame
};

// The scene's lights in camera space; without lights of its own the scene gets the default rig
// (default_lights).
std::vector<CameraLight> camera_lights(const PosedScene& posed, const View& view, const Mat4& V) {
  const double R = posed.radius;
  std::vector<CameraLight> lights;
  const std::vector<Light> rig =
      posed.lights.empty() ? default_lights(posed, view) : std::vector<Light>{};
  for (const Light& l : posed.lights.empty() ? rig : posed.lights) {
    if (lights.size() >= std::size_t(kMaxLights)) break;
    const double k = l.intensity / (R * R);  // attenuation is R^2 <Lv,Lv> in source units
    const bool spot = l.type == Light::Type::spot;
    lights.push_back({(Isometry{V} * l.position).v,
                      (Isometry{V} * l.direction).v,
                      {float(l.color[0] * k), float(l.color[1] * k), float(l.color[2] * k)},
                      spot ? float(std::cos(l.outer_cone)) : -2.0f,
                      spot ? float(std::cos(l.inner_cone)) : -1.0f,
                      float(l.range / R)});
  }
  return lights;
}

}  // namespace

struct Renderer::Impl {
  const Scene& scene;
  CurvedShader opaque, masked;  // without and with `discard` (alphaMode MASK)
  GpuScene gpu;
  Framebuffer multisampled, resolved, distance;
  GLuint any_samples = 0;  // the query of Image::nothing_drawn
  // Reversed [0, 1] depth needs glClipControl (OpenGL 4.5 or ARB_clip_control).
  bool clip_control = false;
  WarningSink warn;
  bool warned_clip_control = false;

  Impl(const Scene& s, const WarningSink& w)
      : scene(s),
        opaque(CurvedShader::build(false)),
        masked(CurvedShader::build(true)),
        gpu(s, w),
        clip_control(has_clip_control()),
        warn(w) {}
  ~Impl() {
    multisampled.destroy();
    resolved.destroy();
    distance.destroy();
    opaque.destroy();
    masked.destroy();
    if (any_samples) glDeleteQueries(1, &any_samples);
  }

  void draw_frame(const PosedScene& posed, const View& view, const RenderSettings& settings,
                  int mode, int width, int height);

 private:
  // draw_frame's steps.
  bool begin_frame(Geometry g, const RenderSettings& settings, int mode, int width, int height);
  void set_frame_uniforms(const Frame& f, const RenderSettings& settings, int mode,
                          double max_path);
  void draw_one(Frame& f, const Draw& d, const GpuPrimitive& prim, const Pass& pass);
  void set_animation(const CurvedShader& s, const Draw& d, const GpuPrimitive& prim);
  void set_material(const CurvedShader& s, const GpuMaterial& m, const GpuPrimitive& prim);
  void draw_in_order(Frame& f, const PosedScene& posed, int mode);
};

void Renderer::Impl::draw_frame(const PosedScene& posed, const View& view,
                                const RenderSettings& settings, int mode, int width, int height) {
  Frame f;
  f.g = posed.geometry;
  f.R = posed.radius;
  const Geometry g = f.g;
  const bool reversed = begin_frame(g, settings, mode, width, height);
  f.V = view_matrix(g, view.world_from_camera);
  const double aspect = double(width) / height;
  f.P = reversed ? perspective_reversed(g, view.yfov, aspect, view.near, view.far)
                 : projection_matrix(g, view, aspect);
  const double max_path = view.far + (g == Geometry::spherical ? kPi : 0);
  f.lights = camera_lights(posed, view, f.V);
  f.light_position.resize(f.lights.size() * 4);
  f.light_direction.resize(f.lights.size() * 4);
  set_frame_uniforms(f, settings, mode, max_path);
  draw_in_order(f, posed, mode);
  glBindVertexArray(0);
  glDepthRange(0, 1);
  glDepthFunc(GL_LESS);
  if (clip_control) glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
  glUseProgram(0);
  gl::check("drawing a frame");
}

// The frame's GL state and cleared buffers; true when its depth is reversed (hyperbolic:
// perspective_reversed, since the standard form's resolution falls like sinh^2 d, z-fighting
// from about 5 R with a small near plane).
bool Renderer::Impl::begin_frame(Geometry g, const RenderSettings& settings, int mode, int width,
                                 int height) {
  const bool reversed = g == Geometry::hyperbolic && clip_control;
  if (g == Geometry::hyperbolic && !clip_control && !warned_clip_control && warn) {
    warn(
        "OpenGL lacks glClipControl (4.5 or ARB_clip_control): hyperbolic depth resolution "
        "falls with distance (z-fighting from about 5 curvature radii)");
    warned_clip_control = true;
  }

  glViewport(0, 0, width, height);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(reversed ? GL_GREATER : GL_LESS);
  if (clip_control)
    glClipControl(GL_LOWER_LEFT, reversed ? GL_ZERO_TO_ONE : GL_NEGATIVE_ONE_TO_ONE);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glDepthRange(0, 1);
  glScissor(0, 0, width, height);  // the framebuffer may be larger than the frame
  glEnable(GL_SCISSOR_TEST);
  if (mode == kDistance) {
    const float inf[4] = {std::numeric_limits<float>::infinity(), 0, 0, 0};
    glClearBufferfv(GL_COLOR, 0, inf);
  } else {  // premultiplied, like everything blending writes
    const std::array<float, 4>& b = settings.background;
    const float clear[4] = {b[0] * b[3], b[1] * b[3], b[2] * b[3], b[3]};
    glClearBufferfv(GL_COLOR, 0, clear);
  }
  glClearDepth(reversed ? 0 : 1);
  glClear(GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  return reversed;
}

// The frame's uniforms, in both program variants.
void Renderer::Impl::set_frame_uniforms(const Frame& f, const RenderSettings& settings, int mode,
                                        double max_path) {
  const Geometry g = f.g;
  const double R = f.R;
  const GLsizei light_count = GLsizei(f.lights.size());
  std::vector<float> radiance, cone, range;
  for (const CameraLight& l : f.lights) {
    radiance.insert(radiance.end(), l.radiance.begin(), l.radiance.end());
    cone.insert(cone.end(), {l.cos_outer, l.cos_inner});
    range.push_back(l.range);
  }
  for (const CurvedShader* program : {&opaque, &masked}) {
    const CurvedShader& s = *program;
    glUseProgram(s.program);
    glUniform1f(s.curvature, float(curvature_sign(g)));
    glUniform1i(s.elliptic, g == Geometry::elliptic);
    glUniform1f(s.radius, float(R));
    glUniform1i(s.shading, mode);
    glUniform1f(s.depth_scale, float(1 / max_path));
    glUniform1i(s.light_count, light_count);
    glUniform3fv(s.light_radiance, light_count, radiance.data());
    glUniform2fv(s.light_cone, light_count, cone.data());
    glUniform1fv(s.light_range, light_count, range.data());
    const float ambient = float(settings.ambient);
    glUniform3f(s.ambient, ambient, ambient, ambient);
    glUniform1f(s.exposure, float(settings.exposure));
    glUniform1i(s.tone_map, settings.tone_map == ToneMap::aces_filmic ? kAcesFilmic : kLinear);
    glUniform1f(s.fog_distance, float(settings.fog_distance > 0 ? settings.fog_distance / R : 0));
    glUniform4fv(s.fog_color, 1, settings.background.data());
  }
}

void Renderer::Impl::draw_one(Frame& f, const Draw& d, const GpuPrimitive& prim, const Pass& pass) {
  const GpuMaterial& m = gpu.material(prim.material);
  const CurvedShader& s = m.alpha_mode == 1 ? masked : opaque;
  if (f.current != &s) glUseProgram(s.program);
  f.current = &s;
  // The camera-relative matrices, composed in double: only they are rounded to float.
  const Mat4 camera_from_stored = f.V * d.world_from_stored.m;
  const std::array<float, 16> MV = to_float(camera_from_stored, pass.anti);
  const std::array<float, 16> clip = to_float(f.P * camera_from_stored, pass.anti);
  glUniformMatrix4fv(s.model_view, 1, GL_FALSE, MV.data());
  glUniformMatrix4fv(s.clip, 1, GL_FALSE, clip.data());
  glUniform1f(s.anti, float(pass.anti));
  set_animation(s, d, prim);
  // The eye and the lights in the stored frame, where the fragment shader works.
  const Isometry stored_from_camera = inverse(f.g, Isometry{camera_from_stored});
  const Vec4 eye = (stored_from_camera * origin()).v;
  glUniform4f(s.eye, float(eye.x), float(eye.y), float(eye.z), float(eye.w));
  for (std::size_t i = 0; i < f.lights.size(); ++i) {
    const Vec4 lp = stored_from_camera.m * f.lights[i].position;
    const Vec4 ld = stored_from_camera.m * f.lights[i].direction;
    const float pf[4] = {float(lp.x), float(lp.y), float(lp.z), float(lp.w)};
    const float df[4] = {float(ld.x), float(ld.y), float(ld.z), float(ld.w)};
    std::copy_n(pf, 4, &f.light_position[i * 4]);
    std::copy_n(df, 4, &f.light_direction[i * 4]);
  }
  const GLsizei light_count = GLsizei(f.lights.size());
  glUniform4fv(s.light_position, light_count, f.light_position.data());
  glUniform4fv(s.light_direction, light_count, f.light_direction.data());
  glUniform1f(s.path_offset, float(pass.path_offset));
  set_material(s, m, prim);
  glDepthRange(pass.depth_near, pass.depth_far);
  // Context state, not vertex-array state: the values of attributes a primitive lacks.
  glVertexAttrib4f(kNormal4, 0, 0, 0, 0);
  glVertexAttrib2f(kTexcoord0, 0, 0);
  glVertexAttrib2f(kTexcoord1, 0, 0);
  glVertexAttrib4f(kColor0, 1, 1, 1, 1);
  glVertexAttrib4f(kTangent4, 0, 0, 0, 0);
  glVertexAttrib1f(kHandedness, 1);
  glVertexAttrib4f(kJoints0, 0, 0, 0, 0);
  glVertexAttrib4f(kWeights0, 0, 0, 0, 0);
  glBindVertexArray(prim.vertex_array);
  if (prim.indexed)
    glDrawElements(prim.mode, prim.count, GL_UNSIGNED_INT, nullptr);
  else
    glDrawArrays(prim.mode, 0, prim.count);
}

// Skins and morphs (docs/format.md, sections 4.1 and 8.1), in the stored frame.
void Renderer::Impl::set_animation(const CurvedShader& s, const Draw& d, const GpuPrimitive& prim) {
  const bool skinned = prim.skinned && !d.joints.empty();
  glUniform1i(s.skinned, skinned);
  glUniform1i(s.eight_influences, skinned && prim.eight_influences);
  if (skinned) {
    const std::size_t joints = std::min<std::size_t>(d.joints.size(), kMaxJoints);
    std::vector<float> motion(joints * 16);
    for (std::size_t j = 0; j < joints; ++j)
      for (int e = 0; e < 16; ++e)
        motion[j * 16 + std::size_t(e)] = float(d.joints[j].m[std::size_t(e)]);
    glUniformMatrix4fv(s.joint_motion, GLsizei(joints), GL_FALSE, motion.data());
  }
  const int morphs = std::min({prim.morph_targets, int(d.morph_weights.size()), kMaxMorphTargets});
  glUniform1i(s.morph_count, morphs);
  if (morphs > 0) {
    std::vector<float> w(static_cast<std::size_t>(morphs));
    for (int k = 0; k < morphs; ++k) w[std::size_t(k)] = float(d.morph_weights[std::size_t(k)]);
    glUniform1fv(s.morph_weight, morphs, w.data());
    glUniform1i(s.morph_vertices, prim.vertex_count);
    glActiveTexture(GLenum(GL_TEXTURE0 + kMorphUnit));
    glBindTexture(GL_TEXTURE_BUFFER, prim.morph_texture);
  }
}

void Renderer::Impl::set_material(const CurvedShader& s, const GpuMaterial& m,
                                  const GpuPrimitive& prim) {
  glUniform4fv(s.base_color, 1, m.base_color.data());
  glUniform3fv(s.emissive, 1, m.emissive.data());
  GLint has_map[kTextureSlots], map_uv[kTextureSlots];
  float transforms[kTextureSlots * 9];
  for (int i = 0; i < kTextureSlots; ++i) {
    const GpuTexture& t = m.maps[std::size_t(i)];
    // A normal map needs normals to perturb; without them the face normal is used as is.
    has_map[i] = t.texture != 0 && (i != kNormalSlot || prim.has_normals);
    map_uv[i] = t.uv;
    std::copy(t.transform.begin(), t.transform.end(), transforms + i * 9);
    glActiveTexture(GLenum(GL_TEXTURE0 + i));
    glBindTexture(GL_TEXTURE_2D, t.texture);
    glBindSampler(GLuint(i), t.sampler);
  }
  glUniform1iv(s.has_map, kTextureSlots, has_map);
  glUniform1iv(s.map_uv, kTextureSlots, map_uv);
  glUniformMatrix3fv(s.map_transform, kTextureSlots, GL_FALSE, transforms);
  glUniform1f(s.normal_scale, m.normal_scale);
  glUniform1f(s.occlusion_strength, m.occlusion_strength);
  glUniform1i(s.has_tangents, prim.has_tangents);
  glUniform1f(s.metallic, m.metallic);
  glUniform1f(s.roughness, m.roughness);
  glUniform1i(s.alpha_mode, m.alpha_mode);
  glUniform1f(s.alpha_cutoff, m.alpha_cutoff);
  glUniform1i(s.unlit, m.unlit);
  glUniform1i(s.has_normals, prim.has_normals);
  if (m.double_sided)
    glDisable(GL_CULL_FACE);
  else
    glEnable(GL_CULL_FACE);
}

// Opaque and masked draws front to back (the early depth test then skips hidden fragments),
// then blended ones back to front with no depth writes.
void Renderer::Impl::draw_in_order(Frame& f, const PosedScene& posed, int mode) {
  const Geometry g = f.g;
  struct Item {
    double path;  // of the primitive's mean point, along the viewing ray
    const Draw* draw;
    const GpuPrimitive* prim;
    Pass pass;
  };
  std::vector<Item> solid, blended;
  for (const Pass& pass : passes(g)) {
    for (const Draw& d : posed.draws) {
      const GpuPrimitive* prim = gpu.primitive(d.mesh, d.primitive);
      if (!prim) continue;
      const Vec4 c = (f.V * d.world_from_stored.m) * prim->center * pass.anti;
      const Item item{eye_path(g, c) + pass.path_offset, &d, prim, pass};
      if (gpu.material(prim->material).alpha_mode == 2 && mode != kDistance)
        blended.push_back(item);
      else
        solid.push_back(item);
    }
  }
  std::stable_sort(solid.begin(), solid.end(),
                   [](const Item& a, const Item& b) { return a.path < b.path; });
  for (const Item& i : solid) draw_one(f, *i.draw, *i.prim, i.pass);
  if (!blended.empty()) {
    std::stable_sort(blended.begin(), blended.end(),
                     [](const Item& a, const Item& b) { return a.path > b.path; });
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    for (const Item& i : blended) draw_one(f, *i.draw, *i.prim, i.pass);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
}

Renderer::Renderer(const Scene& scene, const WarningSink& warn)
    : impl_(std::make_unique<Impl>(scene, warn)) {}

Renderer::~Renderer() = default;

std::size_t Renderer::triangle_count() const {
  return impl_->gpu.triangle_count();
}

std::size_t Renderer::drawn_triangles(const PosedScene& posed) const {
  std::size_t n = 0;
  for (const Draw& d : posed.draws)
    if (const GpuPrimitive* p = impl_->gpu.primitive(d.mesh, d.primitive)) n += p->triangles;
  return n;
}

void Renderer::draw(const PosedScene& posed, const View& view, const RenderSettings& settings) {
  impl_->draw_frame(posed, view, settings, int(settings.shading), settings.width, settings.height);
}

Image Renderer::render(const PosedScene& posed, const View& view, const RenderSettings& settings) {
  const int w = settings.width, h = settings.height;
  if (w <= 0 || h <= 0 || w > 16384 || h > 16384)
    throw Error("image size " + std::to_string(w) + "x" + std::to_string(h) +
                " is outside 1..16384");
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  const int samples = std::clamp(settings.samples, 1, std::max(1, int(max_samples)));

  Image image;
  image.width = w;
  image.height = h;
  image.rgba.resize(std::size_t(w) * std::size_t(h) * 4);
  auto read_back = [&](std::vector<float>& out, GLenum format, int channels) {
    std::vector<float> rows(std::size_t(w) * std::size_t(h) * std::size_t(channels));
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, w, h, format, GL_FLOAT, rows.data());
    out.resize(rows.size());
    const std::size_t row = std::size_t(w) * std::size_t(channels);
    for (int y = 0; y < h; ++y)  // GL rows are bottom first
      std::copy_n(&rows[std::size_t(h - 1 - y) * row], row, &out[std::size_t(y) * row]);
  };

  const int mode = int(settings.shading);
  if (!impl_->any_samples) glGenQueries(1, &impl_->any_samples);
  impl_->resolved.ensure(w, h, 1, GL_RGBA16F, true);
  if (samples > 1) impl_->multisampled.ensure(w, h, samples, GL_RGBA16F, true);
  glBindFramebuffer(GL_FRAMEBUFFER, samples > 1 ? impl_->multisampled.fbo : impl_->resolved.fbo);
  glBeginQuery(GL_ANY_SAMPLES_PASSED, impl_->any_samples);
  impl_->draw_frame(posed, view, settings, mode, w, h);
  glEndQuery(GL_ANY_SAMPLES_PASSED);
  if (samples > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, impl_->multisampled.fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, impl_->resolved.fbo);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  GLuint any = 0;
  glGetQueryObjectuiv(impl_->any_samples, GL_QUERY_RESULT, &any);
  image.nothing_drawn = any == 0;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, impl_->resolved.fbo);
  read_back(image.rgba, GL_RGBA, 4);

  if (settings.depth_aov) {
    // One sample a pixel: a distance is never averaged across an edge.
    impl_->distance.ensure(w, h, 1, GL_R32F, true);
    glBindFramebuffer(GL_FRAMEBUFFER, impl_->distance.fbo);
    impl_->draw_frame(posed, view, settings, kDistance, w, h);
    read_back(image.depth, GL_RED, 1);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::check("reading a frame back");
  return image;
}

}  // namespace curvify
