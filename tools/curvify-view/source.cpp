// Reading the input, converting it in-process (through curvify_convert, with the converter's
// defaults), and choosing the view.
#include <algorithm>
#include <numbers>

#include "curvify/io.h"
#include "view.h"
#ifdef CURVIFY_VIEW_CONVERT
#include "curvify/convert.h"
#endif

namespace curvify::view {

namespace {

#ifdef CURVIFY_VIEW_CONVERT
constexpr const char* kExtension = "CURVIFY_curved_space";

// The Euclidean fallback of a curved scene (docs/format.md, section 5): the same document
// without the curved attributes and extension objects.
Scene euclidean_fallback(const Scene& curved) {
  Scene s = curved;
  tinygltf::Model& doc = s.document;
  doc.extensions.erase(kExtension);
  std::erase(doc.extensionsUsed, std::string(kExtension));
  std::erase(doc.extensionsRequired, std::string(kExtension));
  for (tinygltf::Node& n : doc.nodes) n.extensions.erase(kExtension);
  for (tinygltf::Mesh& m : doc.meshes)
    for (tinygltf::Primitive& p : m.primitives) {
      p.extensions.erase(kExtension);
      for (const char* a : {"_POSITION4D", "_NORMAL4D", "_TANGENT4D"}) p.attributes.erase(a);
    }
  return s;
}

double curved_radius(const Scene& s) {
  const auto it = s.document.extensions.find(kExtension);
  if (it == s.document.extensions.end() || !it->second.Get("radius").IsNumber()) return 0;
  return it->second.Get("radius").GetNumberAsDouble();
}
#endif

}  // namespace

bool can_convert() {
#ifdef CURVIFY_VIEW_CONVERT
  return true;
#else
  return false;
#endif
}

Scene convert_to(const Scene& source, Geometry g, const Options& options, std::optional<double> radius,
                 const WarningSink& warn) {
#ifdef CURVIFY_VIEW_CONVERT
  Scene s = is_curved(source) ? euclidean_fallback(source) : source;
  ConvertOptions o;
  o.geometry = g;
  o.radius = radius ? radius : options.radius;
  if (!o.radius) o.fit_distance = options.fit;
  if (!o.radius && !o.fit_distance && is_curved(source)) o.radius = curved_radius(source);
  if (!options.refine.empty()) {
    const std::optional<Refine> refine = parse_refine(options.refine);
    if (!refine) throw Failure{kUsage, "--refine: '" + options.refine + "' is not adaptive, compact, uniform or none"};
    o.refine = *refine;
  }
  o.warn = warn;
  try {
    convert_scene(s, o);
  } catch (const Error& e) {
    throw Failure{kInput, e.what()};
  }
  return s;
#else
  (void)source, (void)g, (void)options, (void)radius, (void)warn;
  throw Failure{kInput, "converting in-process needs curvify_convert, which this build lacks"};
#endif
}

Scene load_source(const Options& options, const WarningSink& warn) {
  Scene scene;
  try {
    ReadOptions ro;
    ro.warn = warn;
    scene = read_scene(options.input, ro);
  } catch (const Error& e) {
    throw Failure{kInput, e.what()};
  }
  if (options.geometry)
    return convert_to(scene, *options.geometry, options, std::nullopt, warn);
  if (!is_curved(scene) && options.compare.empty())
    throw Failure{kInput, options.input.string() +
                              ": not a curved-space file (no CURVIFY_curved_space extension); "
                              "convert it with curvify, or give --geometry G"};
  return scene;
}

View choose_view(const Options& options, const Scene& scene, const PosedScene& posed,
                 const Bounds& bounds) {
  const double aspect = double(options.width) / double(options.height);
  const double yfov = options.fov_degrees.value_or(45) * std::numbers::pi / 180;
  View view;
  if (!options.camera.empty()) {
    const std::string& want = options.camera;
    const bool is_index = std::all_of(want.begin(), want.end(), ::isdigit);
    const auto found = std::find_if(posed.cameras.begin(), posed.cameras.end(), [&](const SceneCamera& c) {
      return is_index ? c.camera == std::stoi(want) : c.name == want;
    });
    if (found == posed.cameras.end()) {
      std::string names;
      for (const SceneCamera& c : posed.cameras)
        names += (names.empty() ? "" : ", ") + std::to_string(c.camera) + (c.name.empty() ? "" : " '" + c.name + "'");
      throw Failure{kInput, options.input.string() + ": no camera " + (is_index ? want : "'" + want + "'") +
                                " (the file has " + std::to_string(scene.document.cameras.size()) +
                                " cameras" + (names.empty() ? "" : " placed in the scene: " + names) + ")"};
    }
    view = camera_view(posed, *found, bounds);
    if (options.fov_degrees) view.yfov = yfov;
  } else if (options.eye) {
    view = look_at_view(posed, *options.eye, *options.target, options.up.value_or(Vec3{0, 1, 0}),
                        yfov, bounds);
  } else {  // without --fov, compact spaces widen the view to frame the scene
    view =
        default_view(posed, bounds,
                     options.fov_degrees ? yfov : framing_fov(posed, bounds, yfov, aspect), aspect);
  }
  const double R = posed.radius;
  if (options.near) view.near = *options.near / R;
  if (options.far) view.far = *options.far / R;
  const bool compact = posed.geometry == Geometry::elliptic || posed.geometry == Geometry::spherical;
  if (compact && view.near >= std::numbers::pi / 2)
    throw Failure{kUsage, "--near must be below pi/2 curvature radii in " +
                              std::string(geometry_name(posed.geometry)) + " space"};
  if (compact) view.far = std::min(view.far, std::numbers::pi - view.near);
  if (view.far <= view.near) throw Failure{kUsage, "the far plane must lie beyond the near plane"};
  return view;
}

}  // namespace curvify::view
