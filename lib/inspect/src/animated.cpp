// Checks of curved skins and 4D morph targets (docs/format.md, sections 4.1 and 8.1): the curved
// inverse bind matrices are isometries, the skinned mesh at rest is the static port where the
// fallback's rest pose is its bind pose, vertices bound to one joint keep their distances on the
// animations' keyframes, and every morph target's 4D delta is tangent and exact at weight 1.
#include <algorithm>
#include <cmath>
#include <set>

#include "curvify/curved_space.h"
#include "curvify/node_tree.h"
#include "inspect_internal.h"

namespace curvify::inspect_detail {

namespace {

// Sampled frames: the animations' keyframe times, at most this many (evenly picked).
constexpr std::size_t kMaxFrames = 32;
// Vertices per joint and primitive whose distances skin_rigid_parts follows.
constexpr std::size_t kRigidVertices = 8;

// Element i of a VEC3 or VEC4 accessor (a VEC3 as (x, y, z, 0)).
Vec4 element(const AccessorData& d, std::size_t i) {
  Vec4 v;
  double* out[4] = {&v.x, &v.y, &v.z, &v.w};
  for (int c = 0; c < std::min(4, d.components()); ++c) *out[c] = d.get(i, c);
  return v;
}
Vec4 vec4_at(const AccessorData& d, std::size_t i) {
  return element(d, i);
}
Vec3 vec3_at(const AccessorData& d, std::size_t i) {
  return element(d, i).xyz();
}
double max_abs(const Vec4& v) {
  return std::max(std::max(std::abs(v.x), std::abs(v.y)), std::max(std::abs(v.z), std::abs(v.w)));
}
const AccessorData* find(const Scene& s, const std::map<std::string, int>& attributes,
                         const std::string& name) {
  const auto it = attributes.find(name);
  return it == attributes.end() || it->second < 0 ? nullptr : &s.accessor(it->second);
}
double relative_error(const Mat4& a, const Mat4& b) {
  double big = 1, err = 0;
  for (int k = 0; k < 16; ++k)
    big = std::max(big, std::abs(b.m[std::size_t(k)])),
    err = std::max(err, std::abs(a.m[std::size_t(k)] - b.m[std::size_t(k)]));
  return err / big;
}

// Curved and Euclidean world matrices of every node at rest (stored matrices, fallback TRS).
struct Worlds {
  std::vector<Mat4> curved, euclid;
};
Worlds rest_worlds(const tinygltf::Model& doc) {
  std::vector<Mat4> curved, euclid;
  for (const tinygltf::Node& node : doc.nodes) {
    curved.push_back(curved_space::node_matrix(node).value_or(Mat4::identity()));
    euclid.push_back(euclidean_local(node));
  }
  const NodeTree tree = node_tree(doc);
  return {world_transforms(tree, std::move(curved)), world_transforms(tree, std::move(euclid))};
}

std::vector<double> keyframe_times(const Scene& scene) {
  std::vector<double> t;
  for (const auto& a : scene.document.animations)
    for (const auto& s : a.samplers) {
      if (s.input < 0 || std::size_t(s.input) >= scene.data.size()) continue;
      const AccessorData& in = scene.accessor(s.input);
      for (std::size_t k = 0; k < in.count; ++k) t.push_back(in.get(k, 0));
    }
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  if (t.size() <= kMaxFrames) return t;
  std::vector<double> picked;
  for (std::size_t k = 0; k < kMaxFrames; ++k)
    picked.push_back(t[k * (t.size() - 1) / (kMaxFrames - 1)]);
  return picked;
}

struct Influences {
  std::vector<int> joints;
  std::vector<double> weights;
};
// The skin influences of vertex i from JOINTS_n / WEIGHTS_n.
Influences influences(const Scene& s, const tinygltf::Primitive& p, std::size_t i) {
  Influences out;
  for (int set = 0;; ++set) {
    const AccessorData* j = find(s, p.attributes, "JOINTS_" + std::to_string(set));
    const AccessorData* w = find(s, p.attributes, "WEIGHTS_" + std::to_string(set));
    if (!j || !w || j->components() != 4 || w->components() != 4 || i >= j->count || i >= w->count)
      break;
    for (int c = 0; c < 4; ++c)
      out.joints.push_back(int(j->get(i, c))), out.weights.push_back(w->get(i, c));
  }
  return out;
}

}  // namespace

std::vector<InspectCheck> inspect_animated(const Scene& scene, const curved_space::Root& root,
                                           double tol) {
  const tinygltf::Model& doc = scene.document;
  bool animated = false;
  for (const auto& node : doc.nodes) animated |= node.skin >= 0 && node.mesh >= 0;
  for (const auto& mesh : doc.meshes)
    for (const auto& p : mesh.primitives) animated |= !p.targets.empty();
  if (!animated) return {};
  const Geometry g = root.geometry;
  const double R = root.radius;
  const bool object = root.placement == Placement::object;
  const bool flat = g == Geometry::euclidean;
  Check isometries("skin_isometries",
                   "every curved inverse bind matrix B_j is an isometry (section 8.1)", 1e-9,
                   "relative");
  Check bind("skin_bind_pose",
             "where the fallback's rest pose is its bind pose, the skinned mesh at rest is the "
             "static port C_N F p4",
             tol * R, "source units");
  Check rigid("skin_rigid_parts",
              "vertices weighted 1 to one joint keep their distances on every sampled keyframe",
              tol * R, "source units");
  Check tangent("morph_deltas_tangent",
                "4D position deltas are tangent at the base point: <p4, delta> = 0", tol,
                "relative");
  Check exact("morph_targets_exact",
              "each morph target at weight 1 is the port of the fallback's target position and "
              "normal",
              tol * R, "source units");
  // The declared tolerance at every morph target at weight 1: each triangle of the target pose,
  // measured like the base pose (the drawn target is the port of the target within float).
  Check poses("morph_tolerance",
              "every triangle of every morph target at weight 1 deviates at most the declared "
              "tolerance (the worst pose is named)",
              root.tolerance.value_or(0), "source units");
  const Worlds rest = rest_worlds(doc);
  std::vector<std::vector<Mat4>> frames;
  for (const double t : keyframe_times(scene))
    frames.push_back(curved_space::posed_world_matrices(scene, root, t));
  std::set<int> morphs_done, skins_done;
  for (std::size_t ni = 0; ni < doc.nodes.size(); ++ni) {
    const tinygltf::Node& node = doc.nodes[ni];
    if (node.mesh < 0 || std::size_t(node.mesh) >= doc.meshes.size()) continue;
    const bool first = morphs_done.insert(node.mesh).second;
    const Mat4& C = rest.curved[ni];
    const Mat4& W = rest.euclid[ni];
    const auto& prims = doc.meshes[std::size_t(node.mesh)].primitives;
    // The skin, when the node has one.
    const tinygltf::Skin* skin = node.skin >= 0 && std::size_t(node.skin) < doc.skins.size()
                                     ? &doc.skins[std::size_t(node.skin)]
                                     : nullptr;
    const std::string skin_where = skin ? "skin " + std::to_string(node.skin) : "";
    std::optional<std::vector<Mat4>> B;
    bool rest_is_bind = false;
    if (skin) {
      try {
        B = curved_space::skin_inverse_bind_matrices(*skin, skin_where);
      } catch (const Error& e) {
        isometries.fail(e.what());
      }
      if (!B && root.version >= 3)
        isometries.fail(skin_where + ": no curved inverse bind matrices");
      if (B && skins_done.insert(node.skin).second)
        for (std::size_t j = 0; j < B->size(); ++j) {
          double big = 1;
          for (const double v : (*B)[j].m) big = std::max(big, std::abs(v));
          isometries.record(check_isometry(g, Isometry{(*B)[j]}) / (big * big), 1e-9,
                            [&] { return skin_where + ", joint " + std::to_string(j); });
        }
      if (B) {
        rest_is_bind = true;
        const AccessorData* ibm =
            skin->inverseBindMatrices >= 0 ? &scene.accessor(skin->inverseBindMatrices) : nullptr;
        for (std::size_t j = 0; j < skin->joints.size(); ++j) {
          Mat4 m = Mat4::identity();
          if (ibm && j < ibm->count)
            for (int k = 0; k < 16; ++k) m.m[std::size_t(k)] = ibm->get(j, k);
          const int jn = skin->joints[j];
          if (jn < 0 || std::size_t(jn) >= doc.nodes.size()) rest_is_bind = false;
          // The inverse bind matrices are float: the rest pose is the bind pose to float's
          // precision.
          else
            rest_is_bind &= relative_error(rest.euclid[std::size_t(jn)] * m, W) < 1e-5;
        }
      }
    }
    for (std::size_t pi = 0; pi < prims.size(); ++pi) {
      const tinygltf::Primitive& p = prims[pi];
      const AccessorData* P4 = find(scene, p.attributes, curved_space::kPosition4D);
      const AccessorData* P = find(scene, p.attributes, "POSITION");
      if (!P4 || !P || P4->count != P->count || P4->components() != 4) continue;
      const Mat4 F = curved_space::primitive_frame(p).value_or(Mat4::identity());
      const std::string where =
          "mesh " + std::to_string(node.mesh) + ", primitive " + std::to_string(pi);
      const std::size_t n = P4->count;
      // Morph targets (object placement: once a mesh, the rule is local).
      const Mat4 CF = object ? F : C * F;
      if (!p.targets.empty() && (first || !object)) {
        const AccessorData* N = find(scene, p.attributes, "NORMAL");
        const AccessorData* N4 = find(scene, p.attributes, curved_space::kNormal4D);
        for (std::size_t k = 0; k < p.targets.size(); ++k) {
          const auto& t = p.targets[k];
          const AccessorData* dP = find(scene, t, "POSITION");
          const AccessorData* dN = find(scene, t, "NORMAL");
          const AccessorData* d4 = find(scene, t, curved_space::kPosition4D);
          const AccessorData* n4d = find(scene, t, curved_space::kNormal4D);
          const std::string at = where + ", target " + std::to_string(k);
          if (root.version < 3) continue;  // versions 1 and 2: the base pose is drawn
          if (dP && !d4) {
            exact.fail(at + ": POSITION delta without _POSITION4D");
            continue;
          }
          if (!d4 || d4->count != n || (dP && dP->count != n)) continue;
          if (root.tolerance && dP && (p.mode == TINYGLTF_MODE_TRIANGLES || p.mode < 0)) {
            std::vector<std::uint32_t> idx;
            if (p.indices >= 0) {
              idx = scene.accessor(p.indices).to_indices();
            } else {
              idx.resize(n);
              for (std::size_t i = 0; i < n; ++i) idx[i] = std::uint32_t(i);
            }
            auto target_x = [&](std::uint32_t v) {
              const Vec3 x = vec3_at(*P, v) + vec3_at(*dP, v);
              return object ? x : (W * Vec4{x.x, x.y, x.z, 1}).xyz();
            };
            for (std::size_t tri = 0; tri + 2 < idx.size(); tri += 3) {
              if (idx[tri] >= n || idx[tri + 1] >= n || idx[tri + 2] >= n) continue;
              const double dev =
                  R * triangle_deviation(g, R, target_x(idx[tri]), target_x(idx[tri + 1]),
                                         target_x(idx[tri + 2]));
              poses.record(dev, *root.tolerance * (1 + 1e-6),
                           [&] { return at + ", triangle " + std::to_string(tri / 3); });
            }
          }
          for (std::size_t i = 0; i < n; ++i) {
            const Vec4 p4 = vec4_at(*P4, i), d = vec4_at(*d4, i);
            const double m = std::max(1.0, max_abs(p4));
            const double te = (flat ? std::abs(d.w) : std::abs(metric_dot(g, p4, d))) /
                              (m * std::max(1.0, max_abs(d)));
            tangent.record(te, tol * m, [&] { return at + ", vertex " + std::to_string(i); });
            Vec3 x = vec3_at(*P, i);
            if (dP) x = x + vec3_at(*dP, i);
            const Vec4 xw = object ? Vec4{x.x, x.y, x.z, 1} : W * Vec4{x.x, x.y, x.z, 1};
            const Point4 ideal = exp_map(g, xw.xyz() / R);
            const Point4 got = project_to_geometry(g, CF * (p4 + d));
            exact.record(R * distance(g, got, ideal), R * tol * m * m,
                         [&] { return at + ", vertex " + std::to_string(i); });
            if (N && N4 && n4d && n4d->count == n) {
              Vec3 e = vec3_at(*N, i);
              if (dN) e = e + vec3_at(*dN, i);
              if (!(length(e) > 1e-6)) continue;
              if (!object) {  // the inverse transpose of W, by the cofactor of its 3x3 block
                Mat4 co = Mat4::identity();
                for (int r = 0; r < 3; ++r)
                  for (int c = 0; c < 3; ++c)
                    co(r, c) = W((r + 1) % 3, (c + 1) % 3) * W((r + 2) % 3, (c + 2) % 3) -
                               W((r + 1) % 3, (c + 2) % 3) * W((r + 2) % 3, (c + 1) % 3);
                e = (co * Vec4{e.x, e.y, e.z, 0}).xyz();
              }
              const Tangent4 have = normalized(
                  g, project_to_tangent(g, got, CF * (vec4_at(*N4, i) + vec4_at(*n4d, i))));
              const Tangent4 want = surface_normal(g, xw.xyz() / R, normalize(e));
              exact.record(max_abs(have.v - want.v), tol * 16 * m,
                           [&] { return at + ", vertex " + std::to_string(i) + " normal"; });
            }
          }
        }
      }
      if (!skin || !B || B->size() != skin->joints.size()) continue;
      // Skinned points at rest and on the sampled frames.
      std::vector<Mat4> joint_rest(skin->joints.size());
      for (std::size_t j = 0; j < skin->joints.size(); ++j)
        joint_rest[j] = rest.curved[std::size_t(skin->joints[j])];
      std::vector<std::vector<std::size_t>> rigid_vertices(skin->joints.size());
      for (std::size_t i = 0; i < n; ++i) {
        const Influences inf = influences(scene, p, i);
        if (inf.joints.empty()) break;
        const Vec4 fp = F * vec4_at(*P4, i);
        const double m = std::max(1.0, max_abs(C * fp));
        if (rest_is_bind) {
          const Mat4 S = curved_space::skin_matrix(joint_rest, *B, inf.joints, inf.weights);
          bind.record(
              R * distance(g, project_to_geometry(g, S * fp), project_to_geometry(g, C * fp)),
              R * tol * m * m, [&] { return where + ", vertex " + std::to_string(i); });
        }
        for (std::size_t k = 0; k < inf.joints.size(); ++k)
          if (inf.weights[k] >= 1 - 1e-6 && inf.joints[k] >= 0 &&
              std::size_t(inf.joints[k]) < rigid_vertices.size() &&
              rigid_vertices[std::size_t(inf.joints[k])].size() < kRigidVertices)
            rigid_vertices[std::size_t(inf.joints[k])].push_back(i);
      }
      for (std::size_t j = 0; j < rigid_vertices.size(); ++j) {
        const auto& vs = rigid_vertices[j];
        const int jn = skin->joints[j];
        for (std::size_t a = 0; a + 1 < vs.size(); ++a) {
          const Vec4 fa = F * vec4_at(*P4, vs[a]), fb = F * vec4_at(*P4, vs[a + 1]);
          const Mat4 M0 = joint_rest[j] * (*B)[j];
          const double d0 =
              distance(g, project_to_geometry(g, M0 * fa), project_to_geometry(g, M0 * fb));
          const double m = std::max({1.0, max_abs(C * fa), max_abs(C * fb)});
          for (std::size_t f = 0; f < frames.size(); ++f) {
            const Mat4 Mt = frames[f][std::size_t(jn)] * (*B)[j];
            const double dt =
                distance(g, project_to_geometry(g, Mt * fa), project_to_geometry(g, Mt * fb));
            rigid.record(R * std::abs(dt - d0), R * (1e-5 * d0 + tol * m * m), [&] {
              return where + ", joint " + std::to_string(j) + ", vertices " +
                     std::to_string(vs[a]) + "-" + std::to_string(vs[a + 1]) + ", frame " +
                     std::to_string(f);
            });
          }
        }
      }
    }
  }
  return {isometries.finish(), bind.finish(),  rigid.finish(),
          tangent.finish(),    exact.finish(), poses.finish()};
}

}  // namespace curvify::inspect_detail
