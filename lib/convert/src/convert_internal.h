// Types and helpers shared by the convert sources (not installed).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "curvify/convert.h"

namespace curvify::convert_detail {

// ---------------------------------------------------------------------------------------------
// Small linear algebra for Euclidean node transforms (double, row-major 3x3).

struct Mat3 {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  static Mat3 zero() {
    Mat3 r;
    for (auto& row : r.m)
      for (double& v : row) v = 0;
    return r;
  }
  static Mat3 diagonal(const Vec3& d) {
    Mat3 r = zero();
    r.m[0][0] = d.x, r.m[1][1] = d.y, r.m[2][2] = d.z;
    return r;
  }
  Vec3 operator*(const Vec3& v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  Mat3 operator*(const Mat3& b) const {
    Mat3 r = zero();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) r.m[i][j] += m[i][k] * b.m[k][j];
    return r;
  }
  Mat3 transposed() const {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.m[i][j] = m[j][i];
    return r;
  }
  double determinant() const {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  }
  // The cofactor matrix: det(M) M^-T for invertible M, and still the right normal map (up to
  // scale) for a rank-2 M (a mesh flattened onto a plane).
  Mat3 cofactor() const;
  bool operator==(const Mat3& b) const { return std::memcmp(m, b.m, sizeof m) == 0; }
  bool is_identity() const { return *this == Mat3{}; }
};

// A Euclidean affine map x -> a x + t.
struct Affine {
  Mat3 a;
  Vec3 t;
  Vec3 apply(const Vec3& x) const { return a * x + t; }
  Affine operator*(const Affine& b) const { return {a * b.a, a * b.t + t}; }
  bool operator==(const Affine& b) const { return a == b.a && t == b.t; }
  bool is_identity() const { return a.is_identity() && t == Vec3{}; }
  // As a glTF column-major 4x4 matrix, and back.
  Mat4 to_mat4() const;
  static Affine from_mat4(const Mat4& m);
};

// Returns the inverse of an invertible affine map (an empty optional for a singular one).
bool invert(const Affine& x, Affine& inverse);

// The rotation matrix of a quaternion (glTF order x, y, z, w), normalized first.
Mat3 rotation_matrix(const Quat& q);
// The quaternion of a proper rotation matrix (w >= 0).
Quat quaternion_of(const Mat3& r);
// The proper rotation Q of the polar decomposition of a (of -a when det a < 0), so that
// a = Q S with S = Q^T a. Singular matrices give the rotation of their non-degenerate part,
// or the identity.
Mat3 polar_rotation(const Mat3& a);

// ---------------------------------------------------------------------------------------------
// Reading accessor data quickly: float data is read directly, anything else through get().

inline Vec3 read_vec3(const AccessorData& d, std::size_t i) {
  if (d.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT) {
    float f[3];
    std::memcpy(f, d.bytes.data() + i * std::size_t(d.components()) * 4, sizeof f);
    return {f[0], f[1], f[2]};
  }
  return {d.get(i, 0), d.get(i, 1), d.get(i, 2)};
}

inline Vec4 read_vec4(const AccessorData& d, std::size_t i) {
  if (d.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT) {
    float f[4];
    std::memcpy(f, d.bytes.data() + i * std::size_t(d.components()) * 4, sizeof f);
    return {f[0], f[1], f[2], f[3]};
  }
  return {d.get(i, 0), d.get(i, 1), d.get(i, 2), d.get(i, 3)};
}

// The threads for a step over `elements` values: 1 below a size where starting threads would
// cost more than they save (a thread start is some 10 to 50 microseconds).
inline unsigned threads_for(unsigned threads, std::size_t elements) {
  return elements >= (std::size_t(1) << 14) ? threads : 1;
}

// The first element of a FLOAT accessor with a value that is not finite (-1 when none or not
// FLOAT), looked for on up to `threads` threads.
std::ptrdiff_t first_non_finite(const AccessorData& d, unsigned threads = 1);

// An empty FLOAT accessor of `count` elements of `type`, ready to be written through float_data.
inline AccessorData float_accessor(int type, std::size_t count) {
  AccessorData d;
  d.component_type = TINYGLTF_COMPONENT_TYPE_FLOAT;
  d.type = type;
  d.count = count;
  d.bytes.resize(count * std::size_t(d.components()) * 4);
  return d;
}
inline float* float_data(AccessorData& d) {
  return reinterpret_cast<float*>(d.bytes.data());
}

// ---------------------------------------------------------------------------------------------
// Numbers

// double(float(x)), through a volatile so that the optimizer cannot drop the rounding: GCC 12.2
// at -O2 vectorizes round_to_float(Vec3) and leaves x and y unrounded (z rounded). The refiner
// then measured new vertices the file never holds, and certification failed by ~1e-4 of the
// tolerance on far floors (RoundToFloat.BlendedPositionsAreFloats).
inline double round_to_float(double x) {
  const volatile float f = float(x);
  return f;
}
inline Vec3 round_to_float(const Vec3& v) {
  return {round_to_float(v.x), round_to_float(v.y), round_to_float(v.z)};
}
// Adds 0.0 so that -0.0 becomes +0.0 (welding compares bit patterns).
inline Vec3 canonical_zero(const Vec3& v) {
  return {v.x + 0.0, v.y + 0.0, v.z + 0.0};
}

inline std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

// ---------------------------------------------------------------------------------------------
// A growable array in 2 MB chunks: elements never move (no reallocation copies while
// refinement appends millions of faces) and each chunk asks for transparent huge pages, so
// first touches fault once per 2 MB instead of once per 4 KB.

void* allocate_chunk(std::size_t bytes);  // 2 MB aligned; madvise(MADV_HUGEPAGE)
void free_chunk(void* p);
// Marks the whole 2 MB pages inside [p, p + bytes) for huge pages: for an output array that
// refinement fills at once (reserved, then written front to back). With the default allocator
// its 4 KB first-touch faults were 7% of BM_RefineFloor/adaptive's time; the curvify tool's own
// operator new already aligns and marks large blocks.
void advise_huge_pages(const void* p, std::size_t bytes);

// A std::allocator whose large blocks are 2 MB aligned and ask for huge pages (as chunks do),
// for the refinement's big temporary arrays.
template <typename T>
struct HugeAllocator {
  using value_type = T;
  HugeAllocator() = default;
  template <typename U>
  HugeAllocator(const HugeAllocator<U>&) {}
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= (std::size_t(2) << 20)) return static_cast<T*>(allocate_chunk(bytes));
    return std::allocator<T>{}.allocate(n);
  }
  void deallocate(T* p, std::size_t n) {
    if (n * sizeof(T) >= (std::size_t(2) << 20))
      free_chunk(p);
    else
      std::allocator<T>{}.deallocate(p, n);
  }
  template <typename U>
  bool operator==(const HugeAllocator<U>&) const {
    return true;
  }
};
template <typename T>
using HugeVector = std::vector<T, HugeAllocator<T>>;

template <typename T>
class ChunkedArray {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  static constexpr std::size_t kChunkBytes = std::size_t(2) << 20;
  static constexpr std::size_t kShift = [] {
    std::size_t s = 0;
    while ((std::size_t(2) << s) * sizeof(T) <= kChunkBytes) ++s;
    return s;
  }();
  static constexpr std::size_t kPerChunk = std::size_t(1) << kShift;

  ChunkedArray() = default;
  ChunkedArray(const ChunkedArray&) = delete;
  ChunkedArray& operator=(const ChunkedArray&) = delete;
  ~ChunkedArray() {
    for (T* c : chunks_) free_chunk(c);
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T& operator[](std::size_t i) { return chunks_[i >> kShift][i & (kPerChunk - 1)]; }
  const T& operator[](std::size_t i) const { return chunks_[i >> kShift][i & (kPerChunk - 1)]; }
  void push_back(const T& v) {
    if ((size_ >> kShift) == chunks_.size())
      chunks_.push_back(static_cast<T*>(allocate_chunk(kPerChunk * sizeof(T))));
    (*this)[size_++] = v;
  }
  T& back() { return (*this)[size_ - 1]; }
  // Frees every chunk: the array is empty again.
  void release() {
    for (T* c : chunks_) free_chunk(c);
    chunks_ = {};
    size_ = 0;
  }

 private:
  std::vector<T*> chunks_;
  std::size_t size_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Welding by exact position

// Returns, for each position, the index of its welded vertex; `welded` receives one position
// per welded vertex, in order of first appearance. Positions compare by value (-0 == +0).
std::vector<std::uint32_t> weld_positions(std::span<const Vec3> positions,
                                          std::vector<Vec3>& welded);

// ---------------------------------------------------------------------------------------------
// Deviation: the kernel's DeviationMeasure, set up for a refinement's limits.

using DeviationContext = DeviationMeasure;
inline DeviationMeasure deviation_measure(const RefineParams& p) {
  return DeviationMeasure(p.geometry, p.radius, p.tolerance, p.max_edge);
}

// The error of a refinement that would pass RefineParams::max_triangles: "<what> needs more than
// <limit> <unit>", a budget error of Limit::triangles (convert_scene names the cap's origin).
[[noreturn]] void throw_over_triangle_budget(const std::string& what, std::size_t limit,
                                             const char* unit);

// ---------------------------------------------------------------------------------------------
// Primitive vertex data handled as a whole: every attribute and morph-target attribute.

struct VertexData {
  struct Attribute {
    std::string name;
    AccessorData data;
  };
  std::vector<Attribute> attributes;            // the primitive's attributes
  std::vector<std::vector<Attribute>> targets;  // morph targets
  const AccessorData* find(std::string_view name) const;
  AccessorData* find(std::string_view name);
  std::size_t count() const;
};

// The input of interpolate_vertices: the primitive's accessors, not copied.
struct VertexSource {
  struct Attribute {
    std::string name;
    const AccessorData* data;
  };
  std::vector<Attribute> attributes;
  std::vector<std::vector<Attribute>> targets;
};

// Builds vertex data for a refined primitive: output vertex i < kept.size() is input vertex
// kept[i]; vertex kept.size() + k follows recipes[k] (parents are output indices). Positions of
// new vertices come from `new_positions` (POSITION must agree with the refinement bit for bit);
// normals and tangents are renormalized, JOINTS_n/WEIGHTS_n merged into the largest influences,
// integer attributes take the nearest parent, everything else is linear. Attributes
// interpolate in parallel on up to `threads` threads (the same data for every count).
VertexData interpolate_vertices(const VertexSource& in, std::span<const std::uint32_t> kept,
                                std::span<const VertexRecipe> recipes,
                                std::span<const Vec3> new_positions, unsigned threads = 1);

}  // namespace curvify::convert_detail
