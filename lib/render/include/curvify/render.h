// curvify render: the preview renderer for curved-space scenes, following the rendering
// pipeline of Szirmay-Kalos & Magdics 2021 (Sect. 4 and 7) with the corrections of
// docs/math.md (Lorentzian products, transported normals, direction with -L, attenuation).
//
// The pipeline, one stage per call:
//   1. pose_scene       the scene's draws, lights and cameras as curved world isometries
//                       (double, CPU), for a time of its animations;
//   2. HeadlessContext  an OpenGL 3.3 core context through EGL (a window's context works too);
//   3. Renderer         the scene's primitives, materials and textures uploaded to that context;
//   4. Renderer::render one frame: per primitive view * world * frame composed in double, only the
//                       camera-relative float matrix reaches the GPU; elliptic scenes drawn twice
//                       (p and -p) in one depth range, spherical twice (far pass behind);
//   5. write_image      PNG/JPEG (sRGB, 8 bit) or EXR (linear float), written atomically.
//
// Units: a View holds curved units (source units / radius); RenderSettings and the depth AOV use
// source units, like the file. Every function throws curvify::Error with a one-line message on
// failure and never prints.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "curvify/kernel.h"
#include "curvify/scene.h"

namespace curvify {

// ---------------------------------------------------------------------------------------------
// 1. The posed scene (CPU, double)

// True when the document carries the root extension CURVIFY_curved_space.
bool is_curved(const Scene& scene);

// One primitive to draw: curved world position of a stored vertex p4 is world_from_stored * p4,
// with world_from_stored = C * F (C the node's curved world isometry, F the primitive frame).
struct Draw {
  int node = -1;
  int mesh = -1;
  int primitive = -1;
  Isometry world_from_stored;
  // A skinned draw (docs/format.md, section 8.1): per joint of the skin, the joint's motion in
  // the stored frame, K_j = (C_N F)^-1 C_j(t) B_j F (identity in the bind pose), which the vertex
  // shader blends by JOINTS_0 / WEIGHTS_0; empty when the draw is not skinned in curved space.
  std::vector<Mat4> joints;
  // Morph weights at the pose's time (section 4.1); empty when the mesh has no 4D targets.
  std::vector<double> morph_weights;
};

// A KHR_lights_punctual point or spot light placed by its node's curved isometry.
struct Light {
  enum class Type { point, spot };
  Type type = Type::point;
  std::array<double, 3> color{1, 1, 1};
  double intensity = 1;        // candela; radiance falls off as 1/(R^2 sin^2 d) etc.
  double inner_cone = 0;       // spot only, radians
  double outer_cone = 0.7854;  // spot only, radians
  double range = 0;            // geodesic distance in source units beyond which it is dark; 0: none
  Point4 position;             // curved world
  Tangent4 direction;          // spot axis at position (the node's -z), unit
};

// A glTF camera placed by its node's curved isometry.
struct SceneCamera {
  int camera = -1;   // index into document.cameras
  std::string name;  // the camera's name, else its node's name
  Isometry world_from_camera;
  double yfov = 0.8;  // radians
  double znear = 0;   // source units
  double zfar = 0;    // source units; 0: infinite
};

// The output of pose_scene: what to draw and with which lights and cameras, in curved world
// coordinates (double), for one time of the scene's animations.
struct PosedScene {
  Geometry geometry = Geometry::euclidean;
  double radius = 1;  // curvature radius in source units
  std::vector<Draw> draws;
  std::vector<Light> lights;
  std::vector<SceneCamera> cameras;
};

// Reads CURVIFY_curved_space (geometry, radius, node matrices, primitive frames) and walks the
// default scene's node tree: world = parent * local. At `time` (seconds) the translation and
// rotation channels of every animation pose their nodes by the object rule
// T(exp(t / R)) * Rot(r); other nodes use their stored matrix. Throws Error if the scene is not
// curved. Directional lights, orthographic cameras, scale channels and primitives without
// _POSITION4D are skipped with a warning.
PosedScene pose_scene(const Scene& scene, double time = 0, const WarningSink& warn = {});

// ---------------------------------------------------------------------------------------------
// Cameras

// What the renderer looks through: a camera isometry (columns right, up, back, eye) and a
// perspective, all in curved units. Spherical: near and far bound each of the two passes.
struct View {
  Isometry world_from_camera;
  double yfov = 0.8;   // vertical, radians
  double near = 0.01;  // curved units
  double far = 100;    // curved units; elliptic and spherical at most pi - near
  double focus = 1;    // curved distance to the subject: the default rig gives it irradiance 1
};

// A geodesic ball holding the scene's vertices (every draw, positions sampled).
struct Bounds {
  Point4 center;
  double radius = 0;  // curved units
};
// The bounds of the posed scene's draws (`scene` is the scene it was posed from).
Bounds scene_bounds(const Scene& scene, const PosedScene& posed);

// A camera looking at the bounds' center from slightly above, at the distance where the ball
// fills the field of view (asin(sinh r / sinh d) = fov / 2 and its elliptic and Euclidean
// forms), near and far to fit.
View default_view(const PosedScene& posed, const Bounds& bounds, double yfov, double aspect);

// The field of view default_view should frame the bounds with: yfov, or in elliptic and
// spherical space, where a ball of radius r never looks smaller than r (from the equator), the
// one that frames bounds too large for yfov, at most kMaxFramingFov.
constexpr double kMaxFramingFov = 2.0944;  // 120 degrees
double framing_fov(const PosedScene& posed, const Bounds& bounds, double yfov, double aspect);

// The view through one of the scene's cameras; zfar 0 (infinite) takes a far plane that holds
// the bounds. Elliptic and spherical: the near plane at most pi / 4 curved units (a znear meant
// for a Euclidean scale may lie past the equator), the far plane at most pi - near.
View camera_view(const PosedScene& posed, const SceneCamera& camera, const Bounds& bounds);

// A view from eye toward target with up, given in the source's Euclidean coordinates and ported
// with the exponential map (eye -> exp(eye / R), up carried to the eye by parallel transport).
View look_at_view(const PosedScene& posed, const Vec3& eye, const Vec3& target, const Vec3& up,
                  double yfov, const Bounds& bounds);

// Frame k of n of a camera path around (orbit) or through (fly) the bounds, starting from
// `start`: orbit turns the eye on the geodesic circle around the bounds' center through the
// start eye; fly moves the camera along its own view geodesic (a parallel transport) from the
// start through the center and as far beyond it.
View orbit_view(const PosedScene& posed, const View& start, const Bounds& bounds, int k, int n);
View fly_view(const PosedScene& posed, const View& start, const Bounds& bounds, int k, int n);

// The camera-relative perspective of a view (kernel perspective for the geometry).
Mat4 projection_matrix(Geometry g, const View& view, double aspect);

// ---------------------------------------------------------------------------------------------
// 2. OpenGL context

// An OpenGL 3.3+ core profile context with no window, made current on the calling thread:
// EGL_MESA_platform_surfaceless, then EGL_EXT_platform_device, then the default display; the
// renderer draws into its own framebuffer objects, so no surface is created.
class HeadlessContext {
 public:
  // Throws Error("no OpenGL 3.3 core context through EGL: ...") when none can be created.
  HeadlessContext();
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;
  // "llvmpipe (LLVM 15.0.6, 256 bits) | 4.5 (Core Profile) Mesa 22.3.6 | surfaceless".
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---------------------------------------------------------------------------------------------
// 3-4. The renderer

// What a fragment shows: lit (Blinn-Phong with curved attenuation), unlit (base colour),
// normals (camera-space normal as colour) or depth (grey from 1 at the eye to 0 at the far plane).
enum class Shading { lit, unlit, normals, depth };
// "lit", "unlit", "normals", "depth" -> Shading; nullopt for any other name.
std::optional<Shading> parse_shading(std::string_view name);

// How lit colour becomes the frame's colour (docs/viewer.md, "Exposure and tone mapping").
// linear: radiance times the exposure (measurements, EXR); aces_filmic: the exposed radiance
// through the ACES filmic curve (aces_filmic below), display-linear in [0, 1], for 8-bit output
// and windows. Unlit materials, the background and fog colour, and the unlit, normals and depth
// shadings are never exposed or tone mapped.
enum class ToneMap { linear, aces_filmic };

// Per-frame options of Renderer::render and Renderer::draw.
struct RenderSettings {
  int width = 512;
  int height = 512;
  int samples = 4;  // MSAA samples per pixel (1: none); clamped to what the GL offers
  std::array<float, 4> background{0.05f, 0.05f, 0.06f, 1.0f};  // linear RGBA
  Shading shading = Shading::lit;
  double ambient = 0.03;  // ambient light La, times the base colour
  double exposure = 1;    // scales lit radiance (see auto_exposure)
  ToneMap tone_map = ToneMap::linear;
  double fog_distance = 0;  // source units: colour mixes toward the background by
                            // 1 - exp(-path / fog_distance); 0: no fog
  bool depth_aov = false;   // also fill Image::depth
};

// A rendered frame: linear RGBA float, top row first; depth (when asked) is the length of the
// viewing geodesic from the eye to the visible surface in source units (+inf where nothing is
// hit). For a direct image that is the geodesic distance; for the elliptic antipodal image and
// the spherical far pass it is the longer way the light travelled (pi R - d, 2 pi R - d).
struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;     // width * height * 4
  std::vector<float> depth;    // width * height, or empty
  bool nothing_drawn = false;  // no fragment of the scene reached the frame (all clipped or culled)

  const float* pixel(int x, int y) const { return &rgba[(std::size_t(y) * width + x) * 4]; }
  float depth_at(int x, int y) const { return depth[std::size_t(y) * width + x]; }
};

// The GPU copy of a scene. Needs a current OpenGL 3.3 core context for its whole life.
class Renderer {
 public:
  // Uploads every primitive with _POSITION4D (as float vec4; _NORMAL4D, _TANGENT4D, TEXCOORD_0/1
  // and COLOR_0 where present), the materials and the textures they use (images decoded from their
  // bytes with OpenImageIO). `scene` must outlive the Renderer. Warnings go to `warn`.
  explicit Renderer(const Scene& scene, const WarningSink& warn = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders one frame into offscreen buffers and reads it back.
  Image render(const PosedScene& posed, const View& view, const RenderSettings& settings);

  // Draws one frame into the framebuffer bound now (a window), viewport width x height.
  void draw(const PosedScene& posed, const View& view, const RenderSettings& settings);

  // Triangles uploaded (each primitive once), and drawn per pass for a posed scene.
  std::size_t triangle_count() const;
  std::size_t drawn_triangles(const PosedScene& posed) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---------------------------------------------------------------------------------------------
// Light rig, exposure and tone mapping (docs/viewer.md gives every constant)

// The lights a scene without lights of its own is drawn with, in curved world coordinates
// (docs/viewer.md, "Light rig"): a key light (upper left) and a fill light (right), each at the
// view's focus distance f from the subject S (the point f ahead of the eye), placed by isometries
// from the camera frame: C * T(exp(0, 0, -f)) * exp(f u), u at angle spread * beta from the view
// direction, beta the half-angle at S of the cap that the eye sees of the ball filling the view
// (s(r) = sin(yfov / 2) s(f), cos beta = t(r) / t(f)); intensities R^2 a(f) E, giving S the
// irradiance E (key 1, fill kFillShare). The ambient term is RenderSettings::ambient.
constexpr double kKeySpread = 0.8, kFillSpread = 0.6, kFillShare = 0.15;
std::vector<Light> default_lights(const PosedScene& posed, const View& view);

// The ACES filmic tone map of one linear colour (the shader's curve, for tests and other
// renderers that must match it): display-linear, each channel in [0, 1].
std::array<double, 3> aces_filmic(const std::array<double, 3>& linear);

// Auto exposure: renders `view` once more at low resolution (the longer side kMeterSize pixels,
// one sample, linear, exposure 1, no fog), takes the luminance 0.2126 R + 0.7152 G + 0.0722 B of
// every pixel at least half covered (alpha >= 0.5 over a transparent background), and returns
// kExposureKey / Y, Y their kMeterPercentile-th percentile (nearest rank). 1 when nothing is
// covered, Y is 0, or the shading is not lit.
constexpr int kMeterSize = 64;
constexpr double kMeterPercentile = 0.95;
constexpr double kExposureKey = 1.0;
double auto_exposure(Renderer& renderer, const PosedScene& posed, const View& view,
                     const RenderSettings& settings);
// The exposure rule applied to a rendered linear image (what auto_exposure does with its pass).
double exposure_of(const Image& linear);

// ---------------------------------------------------------------------------------------------
// 5. Images

// Writes by extension through OpenImageIO: .png (8-bit sRGB, RGBA when the image has any alpha
// below 1), .jpg/.jpeg (8-bit sRGB RGB), .exr (linear float RGBA, plus a float "Z" channel
// holding the depth AOV when present), .gif (8-bit sRGB). Atomic: a temporary file in the same
// folder is renamed over the target. Throws Error naming the file and the reason.
void write_image(const Image& image, const std::filesystem::path& file);

// Writes frames as one animated GIF (fps frames a second), atomically.
void write_gif(std::span<const Image> frames, const std::filesystem::path& file, double fps);

// Places images (all the same size) in a grid of `columns`, each with its label written in its
// top-left corner when a font is available (DejaVu Sans; else the labels are left out and
// `warn` says so).
Image compose_grid(std::span<const Image> images, std::span<const std::string> labels, int columns,
                   const WarningSink& warn = {});

}  // namespace curvify
