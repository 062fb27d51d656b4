// Checks of curved skins and 4D morph targets (docs/format.md, sections 4.1 and 8.1): the curved
// inverse bind matrices are isometries, the skinned mesh at rest is the static port where the
// fallback's rest pose is its bind pose, vertices bound to one joint keep their distances on the
// animations' keyframes, and every morph target's 4D delta is tangent and exact at weight 1.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "curvify/curved_space.h"
#include "curvify/fallback_pose.h"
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

// The triangles of a triangle primitive with `n` vertices (corner indices, 3 a triangle; none
// for other modes).
std::vector<std::uint32_t> triangle_indices(const Scene& s, const tinygltf::Primitive& p,
                                            std::size_t n) {
  std::vector<std::uint32_t> idx;
  if (!(p.mode == TINYGLTF_MODE_TRIANGLES || p.mode < 0)) return idx;
  if (p.indices >= 0) {
    idx = s.accessor(p.indices).to_indices();
  } else {
    idx.resize(n);
    for (std::size_t i = 0; i < n; ++i) idx[i] = std::uint32_t(i);
  }
  idx.resize(idx.size() / 3 * 3);
  return idx;
}

// The checks of one animated file, filled node by node (inspect_animated): per mesh node its
// skin, then per primitive its morph targets, its skinned poses and its skinned points.
class AnimatedInspection {
 public:
  AnimatedInspection(const Scene& scene, const curved_space::Root& root, double tol)
      : scene_(scene),
        doc_(scene.document),
        root_(root),
        tol_(tol),
        g_(root.geometry),
        R_(root.radius),
        object_(root.placement == Placement::object),
        isometries_("skin_isometries",
                    "every curved inverse bind matrix B_j is an isometry (section 8.1)", 1e-9,
                    "relative"),
        bind_("skin_bind_pose",
              "where the fallback's rest pose is its bind pose, the skinned mesh at rest is the "
              "static port C_N F p4",
              tol * R_, "source units"),
        rigid_("skin_rigid_parts",
               "vertices weighted 1 to one joint keep their distances on every sampled keyframe",
               tol * R_, "source units"),
        tangent_("morph_deltas_tangent",
                 "4D position deltas are tangent at the base point: <p4, delta> = 0", tol,
                 "relative"),
        exact_("morph_targets_exact",
               "each morph target at weight 1 is the port of the fallback's target position and "
               "normal",
               tol * R_, "source units"),
        // The declared tolerance at every morph target at weight 1: each triangle of the target
        // pose, measured like the base pose (the drawn target is the port of the target within
        // float).
        poses_("morph_tolerance",
               "every triangle of every morph target at weight 1 deviates at most the declared "
               "tolerance (the worst pose is named)",
               root.tolerance.value_or(0), "source units"),
        // The declared tolerance at the sampled skinned poses (section 6): the fallback skinned
        // by glTF's rules, each animation alone at its keyframes (at most kPosesPerAnimation of
        // them). Within 0.1%: the converter refined the source's poses, the fallback holds them
        // in float keys and inverse bind matrices.
        skin_poses_("skin_tolerance",
                    "every triangle of every skinned mesh deviates at most the declared tolerance "
                    "at the sampled poses of every animation (the worst pose is named)",
                    root.tolerance.value_or(0) * 1.001, "source units"),
        rest_(rest_worlds(doc_)) {
    if (root.tolerance && root.version >= 3) samples_ = pose_samples(scene, kPosesPerAnimation);
    for (const PoseSample& pose : samples_)
      fallback_frames_.push_back(posed_fallback_world_matrices(scene, pose));
    for (const double t : keyframe_times(scene))
      frames_.push_back(curved_space::posed_world_matrices(scene, root, t));
  }

  void node(std::size_t ni) {
    const tinygltf::Node& node = doc_.nodes[ni];
    if (node.mesh < 0 || std::size_t(node.mesh) >= doc_.meshes.size()) return;
    const bool first = morphs_done_.insert(node.mesh).second;
    const Skin skin = read_skin(node, rest_.euclid[ni]);
    const auto& prims = doc_.meshes[std::size_t(node.mesh)].primitives;
    for (std::size_t pi = 0; pi < prims.size(); ++pi) {
      const tinygltf::Primitive& p = prims[pi];
      const AccessorData* P4 = find(scene_, p.attributes, curved_space::kPosition4D);
      const AccessorData* P = find(scene_, p.attributes, "POSITION");
      if (!P4 || !P || P4->count != P->count || P4->components() != 4) continue;
      const Primitive prim{
          p,
          *P,
          *P4,
          curved_space::primitive_frame(p).value_or(Mat4::identity()),
          "mesh " + std::to_string(node.mesh) + ", primitive " + std::to_string(pi),
          rest_.curved[ni],
          rest_.euclid[ni]};
      // Morph targets (object placement: once a mesh, the rule is local).
      if (!p.targets.empty() && (first || !object_))
        for (std::size_t k = 0; k < p.targets.size(); ++k) morph_target(prim, k);
      if (skin.skin && skin.B && skin.B->size() == skin.skin->joints.size()) {
        skinned_poses(prim, *skin.skin);
        skinned_points(prim, skin);
      }
    }
  }

  std::vector<InspectCheck> finish() {
    return {isometries_.finish(), bind_.finish(),  rigid_.finish(),     tangent_.finish(),
            exact_.finish(),      poses_.finish(), skin_poses_.finish()};
  }

 private:
  // A node's skin: its curved inverse bind matrices B (checked once a skin), and whether the
  // fallback's rest pose is its bind pose.
  struct Skin {
    const tinygltf::Skin* skin = nullptr;
    std::optional<std::vector<Mat4>> B;
    bool rest_is_bind = false;
  };
  // A primitive with 4D positions as drawn by a node (C, W: the node's curved and Euclidean rest
  // worlds).
  struct Primitive {
    const tinygltf::Primitive& p;
    const AccessorData &P, &P4;
    Mat4 F;
    std::string where;
    const Mat4 &C, &W;
  };

  Skin read_skin(const tinygltf::Node& node, const Mat4& W) {
    Skin out;
    if (node.skin < 0 || std::size_t(node.skin) >= doc_.skins.size()) return out;
    out.skin = &doc_.skins[std::size_t(node.skin)];
    const tinygltf::Skin& skin = *out.skin;
    const std::string skin_where = "skin " + std::to_string(node.skin);
    try {
      out.B = curved_space::skin_inverse_bind_matrices(skin, skin_where);
    } catch (const Error& e) {
      isometries_.fail(e.what());
    }
    if (!out.B && root_.version >= 3)
      isometries_.fail(skin_where + ": no curved inverse bind matrices");
    if (!out.B) return out;
    const std::vector<Mat4>& B = *out.B;
    if (skins_done_.insert(node.skin).second)
      for (std::size_t j = 0; j < B.size(); ++j) {
        double big = 1;
        for (const double v : B[j].m) big = std::max(big, std::abs(v));
        isometries_.record(check_isometry(g_, Isometry{B[j]}) / (big * big), 1e-9,
                           [&] { return skin_where + ", joint " + std::to_string(j); });
      }
    out.rest_is_bind = true;
    const AccessorData* ibm =
        skin.inverseBindMatrices >= 0 ? &scene_.accessor(skin.inverseBindMatrices) : nullptr;
    for (std::size_t j = 0; j < skin.joints.size(); ++j) {
      Mat4 m = Mat4::identity();
      if (ibm && j < ibm->count)
        for (int k = 0; k < 16; ++k) m.m[std::size_t(k)] = ibm->get(j, k);
      const int jn = skin.joints[j];
      if (jn < 0 || std::size_t(jn) >= doc_.nodes.size()) out.rest_is_bind = false;
      // The inverse bind matrices are float: the rest pose is the bind pose to float's
      // precision.
      else
        out.rest_is_bind &= relative_error(rest_.euclid[std::size_t(jn)] * m, W) < 1e-5;
    }
    return out;
  }

  void morph_target(const Primitive& prim, std::size_t k) {
    const tinygltf::Primitive& p = prim.p;
    const auto& t = p.targets[k];
    const AccessorData* dP = find(scene_, t, "POSITION");
    const AccessorData* d4 = find(scene_, t, curved_space::kPosition4D);
    const std::string at = prim.where + ", target " + std::to_string(k);
    if (root_.version < 3) return;  // versions 1 and 2: the base pose is drawn
    if (dP && !d4) {
      exact_.fail(at + ": POSITION delta without _POSITION4D");
      return;
    }
    const std::size_t n = prim.P4.count;
    if (!d4 || d4->count != n || (dP && dP->count != n)) return;
    if (root_.tolerance && dP) target_pose_deviation(prim, *dP, at);
    target_vertices(prim, t, dP, *d4, at);
  }

  // Each triangle of the target pose at weight 1 against the declared tolerance.
  void target_pose_deviation(const Primitive& prim, const AccessorData& dP, const std::string& at) {
    const std::size_t n = prim.P4.count;
    const std::vector<std::uint32_t> idx = triangle_indices(scene_, prim.p, n);
    auto target_x = [&](std::uint32_t v) {
      const Vec3 x = vec3_at(prim.P, v) + vec3_at(dP, v);
      return object_ ? x : (prim.W * Vec4{x.x, x.y, x.z, 1}).xyz();
    };
    for (std::size_t tri = 0; tri + 2 < idx.size(); tri += 3) {
      if (idx[tri] >= n || idx[tri + 1] >= n || idx[tri + 2] >= n) continue;
      const double dev = R_ * triangle_deviation(g_, R_, target_x(idx[tri]), target_x(idx[tri + 1]),
                                                 target_x(idx[tri + 2]));
      poses_.record(dev, *root_.tolerance * (1 + 1e-6),
                    [&] { return at + ", triangle " + std::to_string(tri / 3); });
    }
  }

  // Each vertex's 4D delta: tangent at the base point, and the port of the target's position
  // and normal at weight 1.
  void target_vertices(const Primitive& prim, const std::map<std::string, int>& t,
                       const AccessorData* dP, const AccessorData& d4, const std::string& at) {
    const std::size_t n = prim.P4.count;
    const AccessorData* N = find(scene_, prim.p.attributes, "NORMAL");
    const AccessorData* N4 = find(scene_, prim.p.attributes, curved_space::kNormal4D);
    const AccessorData* dN = find(scene_, t, "NORMAL");
    const AccessorData* n4d = find(scene_, t, curved_space::kNormal4D);
    const Mat4& W = prim.W;
    const Mat4 CF = object_ ? prim.F : prim.C * prim.F;
    const bool flat = g_ == Geometry::euclidean;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec4 p4 = vec4_at(prim.P4, i), d = vec4_at(d4, i);
      const double m = std::max(1.0, max_abs(p4));
      const double te = (flat ? std::abs(d.w) : std::abs(metric_dot(g_, p4, d))) /
                        (m * std::max(1.0, max_abs(d)));
      tangent_.record(te, tol_ * m, [&] { return at + ", vertex " + std::to_string(i); });
      Vec3 x = vec3_at(prim.P, i);
      if (dP) x = x + vec3_at(*dP, i);
      const Vec4 xw = object_ ? Vec4{x.x, x.y, x.z, 1} : W * Vec4{x.x, x.y, x.z, 1};
      const Point4 ideal = exp_map(g_, xw.xyz() / R_);
      const Point4 got = project_to_geometry(g_, CF * (p4 + d));
      exact_.record(R_ * distance(g_, got, ideal), R_ * tol_ * m * m,
                    [&] { return at + ", vertex " + std::to_string(i); });
      if (!(N && N4 && n4d && n4d->count == n)) continue;
      Vec3 e = vec3_at(*N, i);
      if (dN) e = e + vec3_at(*dN, i);
      if (!(length(e) > 1e-6)) continue;
      if (!object_) {  // the inverse transpose of W, by the cofactor of its 3x3 block
        Mat4 co = Mat4::identity();
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            co(r, c) = W((r + 1) % 3, (c + 1) % 3) * W((r + 2) % 3, (c + 2) % 3) -
                       W((r + 1) % 3, (c + 2) % 3) * W((r + 2) % 3, (c + 1) % 3);
        e = (co * Vec4{e.x, e.y, e.z, 0}).xyz();
      }
      const Tangent4 have =
          normalized(g_, project_to_tangent(g_, got, CF * (vec4_at(*N4, i) + vec4_at(*n4d, i))));
      const Tangent4 want = surface_normal(g_, xw.xyz() / R_, normalize(e));
      exact_.record(max_abs(have.v - want.v), tol_ * 16 * m,
                    [&] { return at + ", vertex " + std::to_string(i) + " normal"; });
    }
  }

  // Each triangle of the fallback skinned by glTF's rules at every sampled pose against the
  // declared tolerance (in the node's frame under object placement).
  void skinned_poses(const Primitive& prim, const tinygltf::Skin& skin) {
    const std::size_t n = prim.P4.count;
    const std::vector<std::uint32_t> tris =
        samples_.empty() ? std::vector<std::uint32_t>{} : triangle_indices(scene_, prim.p, n);
    if (tris.empty()) return;
    std::vector<Influences> inf(n);
    for (std::size_t i = 0; i < n; ++i) inf[i] = vertex_influences(scene_, prim.p, i);
    const Mat4 to_node =
        object_ ? inverse(Geometry::euclidean, Isometry{prim.W}).m : Mat4::identity();
    std::vector<Vec3> x(n);
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      const std::vector<Mat4> J = fallback_joint_matrices(scene_, skin, fallback_frames_[k]);
      for (std::size_t i = 0; i < n; ++i) {
        const Vec3 w = skin_point(J, inf[i], vec3_at(prim.P, i));
        x[i] = (to_node * Vec4{w.x, w.y, w.z, 1}).xyz();
      }
      for (std::size_t t = 0; t < tris.size(); t += 3) {
        if (tris[t] >= n || tris[t + 1] >= n || tris[t + 2] >= n) continue;
        skin_poses_.record(
            R_ * triangle_deviation(g_, R_, x[tris[t]], x[tris[t + 1]], x[tris[t + 2]]),
            *root_.tolerance * 1.001, [&] {
              return prim.where + ", triangle " + std::to_string(t / 3) + ", " +
                     pose_name(scene_, samples_[k]);
            });
      }
    }
  }

  // Skinned points at rest (the static port, where rest is bind) and on the sampled frames
  // (vertices bound to one joint keep their distances).
  void skinned_points(const Primitive& prim, const Skin& skin) {
    const tinygltf::Skin& sk = *skin.skin;
    const std::vector<Mat4>& B = *skin.B;
    const Mat4& C = prim.C;
    std::vector<Mat4> joint_rest(sk.joints.size());
    for (std::size_t j = 0; j < sk.joints.size(); ++j)
      joint_rest[j] = rest_.curved[std::size_t(sk.joints[j])];
    std::vector<std::vector<std::size_t>> rigid_vertices(sk.joints.size());
    for (std::size_t i = 0; i < prim.P4.count; ++i) {
      const Influences inf = vertex_influences(scene_, prim.p, i);
      if (inf.joints.empty()) break;
      const Vec4 fp = prim.F * vec4_at(prim.P4, i);
      const double m = std::max(1.0, max_abs(C * fp));
      if (skin.rest_is_bind) {
        const Mat4 S = curved_space::skin_matrix(joint_rest, B, inf.joints, inf.weights);
        bind_.record(
            R_ * distance(g_, project_to_geometry(g_, S * fp), project_to_geometry(g_, C * fp)),
            R_ * tol_ * m * m, [&] { return prim.where + ", vertex " + std::to_string(i); });
      }
      for (std::size_t k = 0; k < inf.joints.size(); ++k)
        if (inf.weights[k] >= 1 - 1e-6 && inf.joints[k] >= 0 &&
            std::size_t(inf.joints[k]) < rigid_vertices.size() &&
            rigid_vertices[std::size_t(inf.joints[k])].size() < kRigidVertices)
          rigid_vertices[std::size_t(inf.joints[k])].push_back(i);
    }
    for (std::size_t j = 0; j < rigid_vertices.size(); ++j) {
      const auto& vs = rigid_vertices[j];
      const int jn = sk.joints[j];
      for (std::size_t a = 0; a + 1 < vs.size(); ++a) {
        const Vec4 fa = prim.F * vec4_at(prim.P4, vs[a]), fb = prim.F * vec4_at(prim.P4, vs[a + 1]);
        const Mat4 M0 = joint_rest[j] * B[j];
        const double d0 =
            distance(g_, project_to_geometry(g_, M0 * fa), project_to_geometry(g_, M0 * fb));
        const double m = std::max({1.0, max_abs(C * fa), max_abs(C * fb)});
        for (std::size_t f = 0; f < frames_.size(); ++f) {
          const Mat4 Mt = frames_[f][std::size_t(jn)] * B[j];
          const double dt =
              distance(g_, project_to_geometry(g_, Mt * fa), project_to_geometry(g_, Mt * fb));
          rigid_.record(R_ * std::abs(dt - d0), R_ * (1e-5 * d0 + tol_ * m * m), [&] {
            return prim.where + ", joint " + std::to_string(j) + ", vertices " +
                   std::to_string(vs[a]) + "-" + std::to_string(vs[a + 1]) + ", frame " +
                   std::to_string(f);
          });
        }
      }
    }
  }

  const Scene& scene_;
  const tinygltf::Model& doc_;
  const curved_space::Root& root_;
  const double tol_;
  const Geometry g_;
  const double R_;
  const bool object_;
  Check isometries_, bind_, rigid_, tangent_, exact_, poses_, skin_poses_;
  const Worlds rest_;
  std::vector<PoseSample> samples_;
  std::vector<std::vector<Mat4>> fallback_frames_;  // per sample: the fallback's world matrices
  std::vector<std::vector<Mat4>> frames_;
  std::set<int> morphs_done_, skins_done_;
};

}  // namespace

std::vector<InspectCheck> inspect_animated(const Scene& scene, const curved_space::Root& root,
                                           double tol) {
  const tinygltf::Model& doc = scene.document;
  bool animated = false;
  for (const auto& node : doc.nodes) animated |= node.skin >= 0 && node.mesh >= 0;
  for (const auto& mesh : doc.meshes)
    for (const auto& p : mesh.primitives) animated |= !p.targets.empty();
  if (!animated) return {};
  AnimatedInspection inspection(scene, root, tol);
  for (std::size_t ni = 0; ni < doc.nodes.size(); ++ni) inspection.node(ni);
  return inspection.finish();
}

}  // namespace curvify::inspect_detail
