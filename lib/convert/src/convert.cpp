// convert_scene: runs the stages of converter.h in order and reports.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <string>

#include "converter.h"
#include "curvify/parallel.h"
#include "gpu_order.h"

namespace curvify {

std::string_view refine_name(Refine r) {
  switch (r) {
    case Refine::adaptive:
      return "adaptive";
    case Refine::compact:
      return "compact";
    case Refine::uniform:
      return "uniform";
    case Refine::none:
      return "none";
  }
  return "adaptive";
}

std::optional<Refine> parse_refine(std::string_view name) {
  if (name == "adaptive") return Refine::adaptive;
  if (name == "compact") return Refine::compact;
  if (name == "uniform") return Refine::uniform;
  if (name == "none") return Refine::none;
  return std::nullopt;
}

namespace convert_detail {

Converter::Converter(Scene& s, const ConvertOptions& o)
    : scene(s),
      doc(s.document),
      options(o),
      g(o.geometry),
      placement(o.placement),
      refine(o.refine),
      file(s.source.string()) {}

void Converter::warn(const std::string& what) {
  ++warnings;
  if (options.warn) options.warn(prefix() + what);
}

void Converter::fail(const std::string& what) const {
  throw Error(ErrorKind::input, {file, ""}, what);
}

Isometry Converter::node_matrix(int node) const {
  const NodePlacement& np = nodes[node];
  return node_isometry(g, np.translation, np.rotation, radius);
}

int Converter::replace_accessor(int old, AccessorData data, const std::string& name) {
  if (old >= 0) replaced.insert(old);
  return scene.add_accessor(std::move(data), name);
}

namespace {

std::size_t triangles_of(const tinygltf::Primitive& p, std::size_t n) {
  switch (p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode) {
    case TINYGLTF_MODE_TRIANGLES:
      return n / 3;
    case TINYGLTF_MODE_TRIANGLE_STRIP:
    case TINYGLTF_MODE_TRIANGLE_FAN:
      return n >= 3 ? n - 2 : 0;
    default:
      return 0;
  }
}

std::size_t segments_of(const tinygltf::Primitive& p, std::size_t n) {
  switch (p.mode) {
    case TINYGLTF_MODE_LINE:
      return n / 2;
    case TINYGLTF_MODE_LINE_STRIP:
      return n >= 2 ? n - 1 : 0;
    case TINYGLTF_MODE_LINE_LOOP:
      return n >= 2 ? n : 0;
    default:
      return 0;
  }
}

struct Counts {
  std::size_t triangles = 0, segments = 0, vertices = 0;
};

std::size_t element_count(const Scene& s, const tinygltf::Primitive& p) {
  if (p.indices >= 0) return s.accessor(p.indices).count;
  const auto it = p.attributes.find("POSITION");
  return it == p.attributes.end() ? 0 : s.accessor(it->second).count;
}

Counts count(const Scene& s) {
  Counts c;
  std::set<int> positions;
  for (const auto& mesh : s.document.meshes)
    for (const auto& p : mesh.primitives) {
      const std::size_t n = element_count(s, p);
      c.triangles += triangles_of(p, n);
      c.segments += segments_of(p, n);
      const auto it = p.attributes.find("POSITION");
      if (it != p.attributes.end() && positions.insert(it->second).second)
        c.vertices += s.accessor(it->second).count;
    }
  return c;
}

void check_options(const Converter& c) {
  const ConvertOptions& o = c.options;
  auto positive = [&](const std::optional<double>& v, const char* what) {
    if (v && !(std::isfinite(*v) && *v > 0))
      c.fail(std::string(what) + " must be a positive number, not " + std::to_string(*v));
  };
  positive(o.radius, "the radius");
  positive(o.fit_distance, "the fit distance");
  positive(o.tolerance, "the tolerance");
  positive(o.max_edge, "the maximum edge length");
  if (o.radius && o.fit_distance) c.fail("give either a radius or a fit distance, not both");
  if (!(o.directional_light_distance >= 0) || !std::isfinite(o.directional_light_distance))
    c.fail("the directional light distance must be 0 (automatic) or positive");
  if (o.max_triangles == 0) c.fail("the triangle limit must be positive");
}

// The farthest curved distance (curved units) of the vertices of units whose nodes move them
// off the origin, for radius r (object placement).
double farthest_curved(Converter& c, double r, double closed_form_max) {
  const Geometry gm = c.g == Geometry::elliptic ? Geometry::spherical : c.g;
  double best = closed_form_max / r;
  std::vector<Isometry> world(c.doc.nodes.size());
  for (const int i : c.order) {
    const NodePlacement& np = c.nodes[i];
    const Isometry m = node_isometry(c.g, np.translation, np.rotation, r);
    world[i] = c.parent[i] >= 0 ? world[c.parent[i]] * m : m;
  }
  for (const MeshUnit& u : c.units) {
    std::set<int> accessors;
    for (const auto& p : c.doc.meshes[u.mesh].primitives)
      if (auto it = p.attributes.find("POSITION"); it != p.attributes.end())
        accessors.insert(it->second);
    for (const int node : u.nodes) {
      if (c.nodes[node].new_world.t == Vec3{}) continue;  // closed form
      for (const int acc : accessors) {
        const AccessorData& d = c.scene.accessor(acc);
        for (std::size_t i = 0; i < d.count; ++i) {
          const Vec3 x = u.bake.apply(read_vec3(d, i)) / r;
          best = std::max(best, distance(gm, origin(), world[node] * exp_map(c.g, x)));
        }
      }
    }
  }
  return best;
}

Vec3 min3(const Vec3& a, const Vec3& b) {
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
Vec3 max3(const Vec3& a, const Vec3& b) {
  return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}

// What fit_radius gathers over the vertices: the world box, the farthest world point, and the
// farthest baked point of units whose nodes sit at the origin.
struct Extent {
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  double farthest = 0, closed_form = 0;
  void add(const Vec3& x, double closed_form_length) {
    lo = min3(lo, x), hi = max3(hi, x);
    farthest = std::max(farthest, length(x));
    closed_form = std::max(closed_form, closed_form_length);
  }
  void merge(const Extent& e) {
    lo = min3(lo, e.lo), hi = max3(hi, e.hi);
    farthest = std::max(farthest, e.farthest);
    closed_form = std::max(closed_form, e.closed_form);
  }
};

}  // namespace

void fit_radius(Converter& c) {
  // The scene's extent in the Euclidean source (world coordinates).
  double closed_form_max = 0;  // |bake x| of units whose nodes sit at the origin
  for (const MeshUnit& u : c.units) {
    std::set<int> accessors;
    for (const auto& p : c.doc.meshes[u.mesh].primitives)
      if (auto it = p.attributes.find("POSITION"); it != p.attributes.end())
        accessors.insert(it->second);
    std::vector<int> nodes = u.nodes;
    if (nodes.empty()) nodes.push_back(-1);
    for (const int node : nodes) {
      const Affine w = node >= 0 ? c.nodes[node].new_world * u.bake : u.bake;
      const bool at_origin = node < 0 || c.nodes[node].new_world.t == Vec3{};
      for (const int acc : accessors) {
        const AccessorData& d = c.scene.accessor(acc);
        if (d.components() != 3) continue;
        // Bounds and maxima only (the same for any order): in pieces on the conversion's threads.
        const Extent e = parallel_reduce(
            c.options.threads, d.count, std::size_t(1) << 14, Extent{},
            [&](Extent& e, std::size_t i) {
              const Vec3 p = read_vec3(d, i);
              e.add(w.apply(p), at_origin ? length(u.bake.apply(p)) : 0.0);
            },
            [](Extent& e, const Extent& piece) { e.merge(piece); });
        c.box_min = min3(c.box_min, e.lo), c.box_max = max3(c.box_max, e.hi);
        c.farthest = std::max(c.farthest, e.farthest);
        closed_form_max = std::max(closed_form_max, e.closed_form);
      }
    }
  }
  const bool empty = !(c.box_max.x >= c.box_min.x);
  if (empty) c.box_min = c.box_max = {};
  const double diagonal = length(c.box_max - c.box_min);

  if (c.options.radius) {
    c.radius = *c.options.radius;
  } else if (c.g == Geometry::euclidean && !c.options.fit_distance) {
    c.radius = 1;
  } else {
    const double d = c.options.fit_distance.value_or(1.0);
    if (!(c.farthest > 0))
      c.fail("cannot fit the radius: the scene has no extent (give a radius instead)");
    c.radius = c.farthest / d;
    // Object placement composes node isometries: the curved distance of a vertex is not
    // |world x| / R. Iterate R <- R f(R) / d on the exact distances (f ~ 1/R, so a few steps).
    const bool measurable =
        c.g == Geometry::hyperbolic || (c.g != Geometry::euclidean && d < 0.95 * std::numbers::pi);
    if (c.placement == Placement::object && measurable) {
      for (int it = 0; it < 30; ++it) {
        const double f = farthest_curved(c, c.radius, closed_form_max);
        if (!(f > 0)) break;
        const double next = c.radius * f / d;
        if (std::abs(next - c.radius) <= 1e-13 * c.radius) break;
        c.radius = next;
      }
    }
  }
  if (c.refine == Refine::none) {
    c.tolerance = 0;
  } else {
    c.tolerance = c.options.tolerance.value_or(kDefaultRelativeTolerance *
                                               (diagonal > 0 ? diagonal : c.radius));
  }
  c.max_edge = c.options.max_edge.value_or(INFINITY);
}

void remove_unused_accessors(Converter& c) {
  std::vector<char> used(c.doc.accessors.size(), 0);
  for_each_accessor_reference(c.doc, [&](int& acc) {
    if (acc >= 0 && std::size_t(acc) < used.size()) used[acc] = 1;
  });
  std::vector<int> remap(c.doc.accessors.size());
  int next = 0;
  for (std::size_t i = 0; i < remap.size(); ++i)
    remap[i] = used[i] || !c.replaced.count(int(i)) ? next++ : -1;
  if (next == int(remap.size())) return;
  std::size_t out = 0;
  for (std::size_t i = 0; i < remap.size(); ++i) {
    if (remap[i] < 0) continue;
    if (out != i) {
      c.doc.accessors[out] = std::move(c.doc.accessors[i]);
      c.scene.data[out] = std::move(c.scene.data[i]);
    }
    ++out;
  }
  c.doc.accessors.resize(out);
  c.scene.data.resize(out);
  for_each_accessor_reference(c.doc, [&](int& acc) {
    if (acc >= 0) acc = remap[acc];
  });
}

}  // namespace convert_detail

std::size_t memory_triangle_cap(std::uint64_t max_memory) {
  if (max_memory == 0) return std::numeric_limits<std::size_t>::max();
  return std::size_t(std::max<std::uint64_t>(1, max_memory / kBytesPerOutputTriangle));
}

namespace {

// What the memory budget allows, for messages: "about 6355 triangles, what the memory budget
// of 1048576 bytes allows at 165 bytes a triangle".
std::string memory_limit_text(std::uint64_t max_memory) {
  return "about " + std::to_string(memory_triangle_cap(max_memory)) +
         " triangles, what the memory budget of " + std::to_string(max_memory) +
         " bytes allows at " + std::to_string(kBytesPerOutputTriangle) + " bytes a triangle";
}

// A refinement that met the triangle cap (Limit::triangles): the error names where the cap came
// from, the triangle limit itself or the memory budget it was derived from.
[[noreturn]] void rethrow_naming_the_cap(const Error& e, bool memory_bound,
                                         std::uint64_t max_memory) {
  if (e.kind() != ErrorKind::budget || e.limit() != Limit::triangles) throw e;
  if (!memory_bound)
    throw Error(ErrorKind::budget, e.place(), e.detail() + ", the triangle limit",
                Limit::triangles);
  throw Error(ErrorKind::budget, e.place(), e.detail() + " (" + memory_limit_text(max_memory) + ")",
              Limit::memory);
}

}  // namespace

ConvertReport convert_scene(Scene& scene, const ConvertOptions& requested) {
  using namespace convert_detail;
  // The memory budget acts through the triangle cap that refinement checks as it grows.
  ConvertOptions options = requested;
  const bool memory_bound = memory_triangle_cap(requested.max_memory) < requested.max_triangles;
  if (memory_bound) options.max_triangles = memory_triangle_cap(requested.max_memory);
  Converter c(scene, options);
  check_options(c);
  check_scene(scene, c.file.empty() ? std::string("scene") : c.file);
  if (curved_space::is_curved(c.doc))
    c.fail("already carries " + std::string(curved_space::kExtension) + " (converted twice?)");
  ConvertReport report;
  const Counts in = count(scene);
  report.triangles_in = in.triangles, report.segments_in = in.segments,
  report.vertices_in = in.vertices;

  expand_instancing(c);
  compute_transforms(c);
  place_nodes(c);
  fit_radius(c);
  compute_curved_world(c);
  for (const MeshUnit& u : c.units)
    for (const auto& p : c.doc.meshes[u.mesh].primitives)
      c.pending_triangles += triangles_of(p, element_count(scene, p));
  if (c.pending_triangles > options.max_triangles)
    throw Error(
        ErrorKind::budget, {c.file, ""},
        "the scene has " + std::to_string(c.pending_triangles) +
            " triangles (meshes duplicated by placement counted once per copy), more than " +
            (memory_bound ? memory_limit_text(requested.max_memory)
                          : "the triangle limit of " + std::to_string(options.max_triangles)),
        memory_bound ? Limit::memory : Limit::triangles);
  try {
    convert_meshes(c);
  } catch (const Error& e) {
    rethrow_naming_the_cap(e, memory_bound, requested.max_memory);
  }
  convert_skins(c);
  convert_animations(c);
  convert_cameras_and_lights(c);
  write_node_extensions(c);
  write_root_extension(c);
  remove_unused_accessors(c);
  if (options.gpu_order) order_for_gpu(c);

  // Past the injective radius the exponential map wraps around (elliptic pi/2, spherical pi).
  const double reach = std::max(c.max_curved_distance, c.farthest / c.radius);
  const double limit = c.g == Geometry::elliptic    ? std::numbers::pi / 2
                       : c.g == Geometry::spherical ? std::numbers::pi
                                                    : INFINITY;
  if (reach > limit * (1 + 1e-9))
    c.warn("the scene reaches curved distance " + std::to_string(reach) +
           ", past the injective radius " + std::to_string(limit) + " of " +
           std::string(geometry_name(c.g)) +
           " space: points beyond it wrap around; use a larger radius or a smaller fit");

  const Counts out = count(scene);
  report.triangles_out = out.triangles, report.segments_out = out.segments,
  report.vertices_out = out.vertices;
  report.max_deviation = c.refine == Refine::none ? std::nullopt : c.max_deviation;
  if (c.refine != Refine::none && !report.max_deviation) report.max_deviation = 0.0;
  report.worst_pose_deviation = c.worst_pose_deviation;
  report.worst_pose = c.worst_pose;
  report.radius = c.radius;
  report.tolerance = c.tolerance;
  report.max_curved_distance = c.max_curved_distance;
  report.warnings = c.warnings;
  return report;
}

}  // namespace curvify
