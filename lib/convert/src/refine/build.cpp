// The Refiner's input: welded vertices, faces, neighbour links and shared edges (refiner.h).

#include "refiner.h"

namespace curvify::refine_detail {

Refiner::Refiner(std::span<const Patch> patches, const RefineParams& params, bool compact)
    : params_(params),
      compact_(compact),
      ctx_(convert_detail::deviation_measure(params)),
      patches_(patches) {
  std::vector<Vec3> all;
  for (const Patch& p : patches) {
    wedge_base_.push_back(std::uint32_t(all.size()));
    all.insert(all.end(), p.positions.begin(), p.positions.end());
  }
  original_wedges_ = std::uint32_t(all.size());
  {
    std::vector<Vec3> welded;
    const std::vector<std::uint32_t> ids = convert_detail::weld_positions(all, welded);
    for (const std::uint32_t id : ids) wedge_vertex_.push_back(id);
    for (const Vec3& p : welded) pos_.push_back(p), p4_.push_back(ctx_.port(p));
    original_vertices_ = std::uint32_t(welded.size());
  }
  all = decltype(all)();  // freed (`= {}` would keep the capacity)
  std::uint32_t origin = 0;
  std::map<std::array<std::uint32_t, 3>, std::uint32_t> triples;  // sorted vertices -> origin
  for (std::size_t pi = 0; pi < patches.size(); ++pi) {
    face_base_.push_back(origin);
    const auto& idx = patches[pi].indices;
    const std::uint32_t base = wedge_base_[pi];
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3, ++origin) {
      Face f{};
      for (int k = 0; k < 3; ++k) {
        f.w[k] = base + idx[t + k];
        f.v[k] = wedge_vertex_[f.w[k]];
      }
      f.origin = origin;
      {
        const Vec3 a = pos_[f.v[0]], e0 = pos_[f.v[1]] - a, e1 = pos_[f.v[2]] - a;
        const Vec3 n = cross(e0, e1);
        const double l2 = std::max(dot(e0, e0), dot(e1, e1));
        has_area_.push_back(dot(n, n) > 1e-12 * l2 * l2);
      }
      if (!is_degenerate(f)) {
        std::array<std::uint32_t, 3> key = {f.v[0], f.v[1], f.v[2]};
        std::sort(key.begin(), key.end());
        const auto [it, fresh] = triples.emplace(key, origin);
        duplicate_faces_ += !fresh;
        if (!fresh && params.follow_duplicates) {
          followers_.push_back({origin, it->second, {f.w[0], f.w[1], f.w[2]}});
          continue;
        }
      }
      faces_.push_back(f);
    }
  }
  face_base_.push_back(origin);

  // Neighbours: pair the two faces of each welded edge; anything else is a shared edge.
  struct Use {
    std::uint64_t key;
    std::uint32_t face;
    std::uint32_t slot;
  };
  convert_detail::HugeVector<Use> uses;
  uses.reserve(faces_.size() * 3);
  std::vector<char> special(faces_.size(), 0);  // degenerate faces: all edges shared
  for (std::uint32_t f = 0; f < faces_.size(); ++f) {
    const Face& x = faces_[f];
    if (is_degenerate(x)) special[f] = 1, ++degenerate_faces_;
    for (std::uint32_t i = 0; i < 3; ++i)
      if (x.v[i] != x.v[(i + 1) % 3]) uses.push_back({edge_key(x.v[i], x.v[(i + 1) % 3]), f, i});
  }
  std::sort(uses.begin(), uses.end(), [](const Use& a, const Use& b) {
    return a.key != b.key ? a.key < b.key : a.face != b.face ? a.face < b.face : a.slot < b.slot;
  });
  for (std::size_t f = 0; f < faces_.size(); ++f)
    for (Face& x = faces_[f]; int i : {0, 1, 2})
      x.nb[i] = x.v[i] == x.v[(i + 1) % 3] ? kZero : kBoundary;
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    bool plain = j - i == 2 && uses[i].face != uses[i + 1].face && !special[uses[i].face] &&
                 !special[uses[i + 1].face];
    if (plain) {
      // Two faces with the same three vertices (a reversed or repeated triangle) would give
      // two distinct edges between the same vertices after a split: keep them shared.
      const Face &a = faces_[uses[i].face], &b = faces_[uses[i + 1].face];
      const std::uint32_t oa = a.v[(uses[i].slot + 2) % 3], ob = b.v[(uses[i + 1].slot + 2) % 3];
      plain = oa != ob;
    }
    if (plain) {
      faces_[uses[i].face].nb[uses[i].slot] = uses[i + 1].face;
      faces_[uses[i + 1].face].nb[uses[i + 1].slot] = uses[i].face;
    } else if (j - i > 1 || special[uses[i].face]) {
      if (j - i > 2) ++nonmanifold_edges_;
      auto& list = shared_[uses[i].key];
      for (std::size_t k = i; k < j; ++k) {
        faces_[uses[k].face].nb[uses[k].slot] = kShared;
        list.push_back(uses[k].face);
      }
    }
    i = j;
  }
}

}  // namespace curvify::refine_detail
