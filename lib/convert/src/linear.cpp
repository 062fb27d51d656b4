// Euclidean 3x3/affine helpers for node transforms, and welding by position.
#include <sys/mman.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <new>

#include "convert_internal.h"

namespace curvify::convert_detail {

Mat3 Mat3::cofactor() const {
  Mat3 c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      c.m[i][j] = m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1];
    }
  return c;
}

Mat4 Affine::to_mat4() const {
  Mat4 r = Mat4::identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = a.m[i][j];
  r(0, 3) = t.x, r(1, 3) = t.y, r(2, 3) = t.z;
  return r;
}

Affine Affine::from_mat4(const Mat4& m) {
  Affine r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.a.m[i][j] = m(i, j);
  r.t = {m(0, 3), m(1, 3), m(2, 3)};
  return r;
}

bool invert(const Affine& x, Affine& inverse) {
  const double det = x.a.determinant();
  if (!(std::abs(det) > 0) || !std::isfinite(det)) return false;
  const Mat3 adj = x.a.cofactor().transposed();
  Mat3 inv;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) inv.m[i][j] = adj.m[i][j] / det;
  inverse.a = inv;
  inverse.t = -(inv * x.t);
  return true;
}

Mat3 rotation_matrix(const Quat& q0) {
  const double n = std::sqrt(q0.x * q0.x + q0.y * q0.y + q0.z * q0.z + q0.w * q0.w);
  if (!(n > 0)) return {};
  const double x = q0.x / n, y = q0.y / n, z = q0.z / n, w = q0.w / n;
  Mat3 r;
  r.m[0][0] = 1 - 2 * (y * y + z * z), r.m[0][1] = 2 * (x * y - z * w),
  r.m[0][2] = 2 * (x * z + y * w);
  r.m[1][0] = 2 * (x * y + z * w), r.m[1][1] = 1 - 2 * (x * x + z * z),
  r.m[1][2] = 2 * (y * z - x * w);
  r.m[2][0] = 2 * (x * z - y * w), r.m[2][1] = 2 * (y * z + x * w),
  r.m[2][2] = 1 - 2 * (x * x + y * y);
  return r;
}

Quat quaternion_of(const Mat3& r) {
  // Shepperd's method: pick the largest of the four squared components for stability.
  const double t = r.m[0][0] + r.m[1][1] + r.m[2][2];
  Quat q;
  if (t > 0) {
    const double s = std::sqrt(t + 1.0) * 2;
    q = {(r.m[2][1] - r.m[1][2]) / s, (r.m[0][2] - r.m[2][0]) / s, (r.m[1][0] - r.m[0][1]) / s,
         0.25 * s};
  } else if (r.m[0][0] > r.m[1][1] && r.m[0][0] > r.m[2][2]) {
    const double s = std::sqrt(1.0 + r.m[0][0] - r.m[1][1] - r.m[2][2]) * 2;
    q = {0.25 * s, (r.m[0][1] + r.m[1][0]) / s, (r.m[0][2] + r.m[2][0]) / s,
         (r.m[2][1] - r.m[1][2]) / s};
  } else if (r.m[1][1] > r.m[2][2]) {
    const double s = std::sqrt(1.0 + r.m[1][1] - r.m[0][0] - r.m[2][2]) * 2;
    q = {(r.m[0][1] + r.m[1][0]) / s, 0.25 * s, (r.m[1][2] + r.m[2][1]) / s,
         (r.m[0][2] - r.m[2][0]) / s};
  } else {
    const double s = std::sqrt(1.0 + r.m[2][2] - r.m[0][0] - r.m[1][1]) * 2;
    q = {(r.m[0][2] + r.m[2][0]) / s, (r.m[1][2] + r.m[2][1]) / s, 0.25 * s,
         (r.m[1][0] - r.m[0][1]) / s};
  }
  if (q.w < 0) q = {-q.x, -q.y, -q.z, -q.w};
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  return {q.x / n, q.y / n, q.z / n, q.w / n};
}

Mat3 polar_rotation(const Mat3& a0) {
  Mat3 a = a0;
  if (a.determinant() < 0)
    for (auto& row : a.m)
      for (double& v : row) v = -v;
  // Gram-Schmidt on the columns gives a starting rotation even for a singular matrix; the
  // Newton iteration X <- (X + X^-T) / 2 then converges to the polar factor (Higham).
  const double scale = std::abs(a.determinant());
  if (!(scale > 1e-300) || !std::isfinite(scale)) {
    Vec3 c0{a.m[0][0], a.m[1][0], a.m[2][0]}, c1{a.m[0][1], a.m[1][1], a.m[2][1]};
    c0 = normalize(c0);
    if (c0 == Vec3{}) return {};
    c1 = normalize(c1 - c0 * dot(c0, c1));
    if (c1 == Vec3{}) {
      c1 = std::abs(c0.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
      c1 = normalize(c1 - c0 * dot(c0, c1));
    }
    const Vec3 c2 = cross(c0, c1);
    Mat3 r;
    for (int i = 0; i < 3; ++i) {
      const double col[3][3] = {{c0.x, c0.y, c0.z}, {c1.x, c1.y, c1.z}, {c2.x, c2.y, c2.z}};
      for (int j = 0; j < 3; ++j) r.m[j][i] = col[i][j];
    }
    return r;
  }
  Mat3 x = a;
  for (int it = 0; it < 100; ++it) {
    const double det = x.determinant();
    const Mat3 inv_t = x.cofactor();  // det * X^-T
    Mat3 next;
    double change = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        next.m[i][j] = 0.5 * (x.m[i][j] + inv_t.m[i][j] / det);
        change = std::max(change, std::abs(next.m[i][j] - x.m[i][j]));
      }
    x = next;
    if (change < 1e-15) break;
  }
  return x;
}

void* allocate_chunk(std::size_t bytes) {
  const std::size_t align = std::size_t(2) << 20;
  void* p = std::aligned_alloc(align, (bytes + align - 1) / align * align);
  if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  madvise(p, (bytes + align - 1) / align * align, MADV_HUGEPAGE);
#endif
  return p;
}

void free_chunk(void* p) {
  std::free(p);
}

void advise_huge_pages(const void* p, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  const std::uintptr_t align = std::uintptr_t(2) << 20;
  const std::uintptr_t begin = (std::uintptr_t(p) + align - 1) & ~(align - 1);
  const std::uintptr_t end = (std::uintptr_t(p) + bytes) & ~(align - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p, (void)bytes;
#endif
}

namespace {

inline std::uint64_t mix(std::uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}

inline std::uint64_t hash_position(const Vec3& p) {
  return mix(std::bit_cast<std::uint64_t>(p.x) * 0x9e3779b97f4a7c15ULL ^
             mix(std::bit_cast<std::uint64_t>(p.y)) ^
             (std::bit_cast<std::uint64_t>(p.z) * 0xc2b2ae3d27d4eb4fULL));
}

}  // namespace

std::vector<std::uint32_t> weld_positions(std::span<const Vec3> positions,
                                          std::vector<Vec3>& welded) {
  welded.clear();
  std::vector<std::uint32_t> ids(positions.size());
  std::size_t capacity = 16;
  while (capacity < positions.size() * 2) capacity *= 2;
  std::vector<std::uint32_t> table(capacity, UINT32_MAX);
  const std::size_t mask = capacity - 1;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Vec3 p = canonical_zero(positions[i]);
    std::size_t slot = hash_position(p) & mask;
    for (;;) {
      const std::uint32_t id = table[slot];
      if (id == UINT32_MAX) {
        table[slot] = ids[i] = std::uint32_t(welded.size());
        welded.push_back(p);
        break;
      }
      if (welded[id] == p) {
        ids[i] = id;
        break;
      }
      slot = (slot + 1) & mask;
    }
  }
  return ids;
}

}  // namespace curvify::convert_detail
