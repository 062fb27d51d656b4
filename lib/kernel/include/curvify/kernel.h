// curvify kernel: curved-space math for porting Euclidean scenes into elliptic, spherical and
// hyperbolic space (Szirmay-Kalos & Magdics 2021, "Adapting game engines to curved spaces").
//
// Conventions (docs/math.md): column vectors, column-major matrices (p' = M p), embedding
// coordinates (x, y, z, w), geometry origin g = (0, 0, 0, 1), curvature sign L (+1 elliptic and
// spherical, -1 hyperbolic, 0 Euclidean) and metric J = diag(1, 1, 1, L), <u, v> = u^T J v.
// Points satisfy <p, p> = L (hyperbolic also w > 0; Euclidean w = 1), a tangent vector v at p
// satisfies <p, v> = 0 (Euclidean w = 0). All lengths are in curved units: the curvature radius
// R is 1, so source (asset) lengths must be divided by R before they are passed in.
// The paper writes row vectors; every matrix of the paper is transposed here.
//
// STL only, double precision, no I/O. Functions never throw and never print; preconditions are
// stated per function. Elliptic space is S^3 with p and -p identified: functions that measure
// (distance, direction, lerp, plane distances) pick the nearer representative, functions that
// map (exp, log, translation) treat p and -p as distinct vectors, exactly like spherical.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <span>
#include <string_view>

namespace curvify {

// The space a scene lives in. Elliptic is S^3 with antipodes identified, spherical all of S^3,
// hyperbolic the sheet w > 0 of the hyperboloid <p, p> = -1, Euclidean the flat case.
enum class Geometry { euclidean, elliptic, spherical, hyperbolic };

// Returns the curvature sign L: +1 for elliptic and spherical, -1 for hyperbolic, 0 for
// Euclidean.
double curvature_sign(Geometry g);

// Returns the lower-case name: "euclidean", "elliptic", "spherical" or "hyperbolic".
std::string_view geometry_name(Geometry g);

// Parses a name as written by geometry_name (exact, lower case); nullopt for anything else.
std::optional<Geometry> parse_geometry(std::string_view name);

// ---------------------------------------------------------------------------------------------
// Vector and matrix types

// A Euclidean 3D vector or point (source space, or a tangent vector at the origin).
struct Vec3 {
  double x = 0, y = 0, z = 0;
  friend bool operator==(const Vec3&, const Vec3&) = default;
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3 operator-(const Vec3& a, const Vec3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Vec3 operator-(const Vec3& a) {
  return {-a.x, -a.y, -a.z};
}
inline Vec3 operator*(const Vec3& a, double s) {
  return {a.x * s, a.y * s, a.z * s};
}
inline Vec3 operator*(double s, const Vec3& a) {
  return a * s;
}
inline Vec3 operator/(const Vec3& a, double s) {
  return {a.x / s, a.y / s, a.z / s};
}
inline double dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// Euclidean length.
inline double length(const Vec3& a) {
  return std::sqrt(dot(a, a));
}
// Returns a / |a|; the zero vector is returned unchanged.
inline Vec3 normalize(const Vec3& a) {
  const double l = length(a);
  return l > 0 ? a / l : a;
}

// A raw 4D embedding-space vector, with no meaning attached (see Point4 and Tangent4).
struct Vec4 {
  double x = 0, y = 0, z = 0, w = 0;
  Vec3 xyz() const { return {x, y, z}; }
  friend bool operator==(const Vec4&, const Vec4&) = default;
};

inline Vec4 operator+(const Vec4& a, const Vec4& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w};
}
inline Vec4 operator-(const Vec4& a, const Vec4& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w};
}
inline Vec4 operator-(const Vec4& a) {
  return {-a.x, -a.y, -a.z, -a.w};
}
inline Vec4 operator*(const Vec4& a, double s) {
  return {a.x * s, a.y * s, a.z * s, a.w * s};
}
inline Vec4 operator*(double s, const Vec4& a) {
  return a * s;
}
inline Vec4 operator/(const Vec4& a, double s) {
  return {a.x / s, a.y / s, a.z / s, a.w / s};
}
// The plain (Euclidean 4D) dot product, for plane covectors and tests; see metric_dot.
inline double dot4(const Vec4& a, const Vec4& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}

// Distinct types so that a point is never normalized like a vector.
// A point of the geometry in embedding coordinates: <p, p> = L (Euclidean: w = 1).
struct Point4 {
  Vec4 v;
};
// A tangent vector at some point p: <p, v> = 0 (Euclidean: w = 0).
struct Tangent4 {
  Vec4 v;
};

// A rotation quaternion in glTF order (x, y, z, w); the identity is (0, 0, 0, 1).
struct Quat {
  double x = 0, y = 0, z = 0, w = 1;
};

// A 4x4 matrix, column-major like glTF and OpenGL: element (row, col) is m[col * 4 + row].
struct Mat4 {
  std::array<double, 16> m{};  // all zero; see identity()

  static Mat4 identity();
  // Element access by (row, col), both in 0..3 (unchecked).
  double& operator()(int row, int col) { return m[col * 4 + row]; }
  double operator()(int row, int col) const { return m[col * 4 + row]; }
  Vec4 operator*(const Vec4& v) const;  // M v
  Mat4 operator*(const Mat4& b) const;  // M B: applies B first
  Mat4 transposed() const;
};

// An isometry of a geometry: a 4x4 matrix M with M^T J M = J (Euclidean: a rigid affine
// matrix, last row (0, 0, 0, 1)). Composition is matrix product: (A * B) applies B first.
struct Isometry {
  Mat4 m = Mat4::identity();

  Point4 operator*(const Point4& p) const { return {m * p.v}; }
  Tangent4 operator*(const Tangent4& t) const { return {m * t.v}; }
  Isometry operator*(const Isometry& b) const { return {m * b.m}; }
};

// ---------------------------------------------------------------------------------------------
// Metric and projections

// Returns <a, b> = a^T J b; Euclidean: the dot product of xyz only.
double metric_dot(Geometry g, const Vec4& a, const Vec4& b);

// Returns the metric length sqrt(<v, v>) of a tangent vector (space-like in every geometry);
// a non-positive <v, v> (only possible for a vector that is not tangent) gives 0.
double metric_norm(Geometry g, const Tangent4& v);

// Returns the geometry origin g = (0, 0, 0, 1), which lies in every geometry.
Point4 origin();

// Projects an embedding vector back onto the geometry (Eq. 36, p* = p / sqrt(|<p, p>|); the
// paper's "P" there means the 4D p). Hyperbolic: the sheet w > 0 is chosen; a point already on
// the hyperboloid to within rounding, or a vector that is not time-like, keeps its xyz and gets
// w = sqrt(1 + |xyz|^2) instead (far from the origin <p, p> cancels catastrophically, so the
// Eq. 36 scale would be noise). Euclidean: divides by w (w = 0 keeps xyz and sets w = 1).
// Precondition: p is not the zero vector; the zero vector gives origin().
Point4 project_to_geometry(Geometry g, const Vec4& p);

// Projects a vector into the tangent space at p (Eq. 36): v - L <p, v> p; Euclidean: sets w = 0.
Tangent4 project_to_tangent(Geometry g, const Point4& p, const Vec4& v);

// Returns v / sqrt(<v, v>), unit in the metric (Euclidean: xyz length 1). A vector with
// <v, v> <= 0 gives the zero vector.
Tangent4 normalized(Geometry g, const Tangent4& v);

// ---------------------------------------------------------------------------------------------
// Exponential map, distances, directions

// The exponential map at the origin (Eq. 29), X in curved units, d = |X|: spherical and elliptic
// (sin d X/d, cos d), hyperbolic (sinh d X/d, cosh d), Euclidean (X, 1). Accurate to rounding
// for every d, including d -> 0 (series of sin d / d, no cut-off). Hyperbolic d must be below
// about 709 (cosh overflows).
Point4 exp_map(Geometry g, const Vec3& X);

// The inverse of exp_map: the tangent vector X at the origin with exp_map(X) = p. Hyperbolic
// d = asinh(|xyz|); spherical and elliptic d = atan2(|xyz|, w), so |X| is in [0, pi]
// (log(exp(X)) = X for |X| < pi; the antipode -g gives (pi, 0, 0)); Euclidean xyz / w.
Vec3 log_map(Geometry g, const Point4& p);

// Geodesic distance between two points, in curved units. Chord forms, accurate for small d:
// spherical 2 atan2(|p - q|, |p + q|) (= 2 asin(|p - q| / 2)), elliptic the minimum over q and
// -q (at most pi / 2), hyperbolic 2 asinh(sqrt(<p - q, p - q>) / 2) when the points are close and
// acosh(-<p, q>) when far (there the chord cancels), Euclidean |p - q|.
double distance(Geometry g, const Point4& p, const Point4& q);

// The tangent vector at `from` pointing along the geodesic toward `to` (Eq. 31 corrected,
// erratum 1): to - L <from, to> from; Euclidean to - from. Not unit: its metric length is
// sin d (S), sinh d (H) or d (E). Elliptic aims at the nearer of to and -to.
Tangent4 direction(Geometry g, const Point4& from, const Point4& to);

// The attenuation <dir, dir> of a point source (corrected Eq. 32, erratum 4: |1 - <p, q>^2|):
// sin^2 d (S and elliptic), sinh^2 d (H), d^2 (E), d the distance.
double attenuation(Geometry g, const Point4& from, const Point4& to);

// The geodesic from p with initial velocity v, at time 1 (Eq. 13 and 15 with d = |v|):
// p cos d + v sin d / d (S), p cosh d + v sinh d / d (H), p + v (E). v must be tangent at p.
// exp_at(g, origin(), {X, 0}) agrees with exp_map(g, X) to rounding.
Point4 exp_at(Geometry g, const Point4& p, const Tangent4& v);

// ---------------------------------------------------------------------------------------------
// Isometries

// The translation T(q) that takes the origin to q along the geodesic and carries vectors
// parallel (Eq. 25 transposed): T = | I - L qv qv^T / (1 + qw)   qv |
//                                   | -L qv^T                    qw |.
// Euclidean: the ordinary translation by q.xyz (q.w must be 1). Spherical and elliptic with
// qw < 0 use the equal form I - (1 - qw) u u^T, u = qv / |qv|, which stays accurate as qw -> -1;
// at the antipode qw = -1 exactly it returns diag(-1, 1, 1, -1), the rotation by pi in the
// xw-plane (the limit approaching along x). Precondition: q lies on the geometry.
Isometry translation(Geometry g, const Point4& q);

// The rotation by a quaternion (glTF order): the usual 3x3 block, w untouched. A non-unit
// quaternion is normalized; the zero quaternion gives the identity.
Isometry rotation(const Quat& r);

// The inverse isometry J M^T J (Euclidean: the rigid affine inverse). Precondition: M is an
// isometry of g.
Isometry inverse(Geometry g, const Isometry& M);

// A glTF node's placement as an isometry: T(exp(t / R)) * Rot(r), with t in source units and
// R = radius > 0 the curvature radius in source units (Euclidean too, for consistency with
// ported vertices). Scale cannot be an isometry: bake it into the mesh.
Isometry node_isometry(Geometry g, const Vec3& translation, const Quat& rotation, double radius);

// Carries a vector V given at the origin to q by parallel transport (Eq. 30): T(q) * (V, 0),
// in closed form. The result is tangent at q with the same metric length as V.
Tangent4 transport_from_origin(Geometry g, const Point4& q, const Vec3& V);

// The exponential map is not conformal: its differential at X (d = |X|) keeps the radial part
// of a vector (along X) and scales the perpendicular part by sigma = sin d / d (spherical,
// elliptic), sinh d / d (hyperbolic), 1 (Euclidean), then carries the result to exp(X) by
// T(exp X) (math.md, "Porting"). Hence, for a surface through X (curved units):
// - surface_tangent maps a tangent direction T of the surface by the differential:
//   T(exp X) normalize(T_radial + sigma T_perp);
// - surface_normal maps its Euclidean normal N by the inverse transpose of the differential:
//   T(exp X) normalize(N_radial + N_perp / sigma), the normal of the ported surface (the
//   paper's Eq. 30, plain parallel transport, is off by tens of degrees far from the origin).
// Both results are unit in the metric and tangent at exp(X); they are equal to parallel
// transport where the vector is radial or X = 0. A zero vector gives the zero vector. Where
// sigma = 0 (the antipode, d = pi) the normal is the perpendicular part, the tangent the radial.
Tangent4 surface_normal(Geometry g, const Vec3& X, const Vec3& N);
Tangent4 surface_tangent(Geometry g, const Vec3& X, const Vec3& T);

// Returns max |(M^T J M - J)_ij|, 0 for an exact isometry. Euclidean: the larger of
// max |A^T A - I| for the 3x3 block A and the deviation of the last row from (0, 0, 0, 1).
// Entries scale with the matrix: far hyperbolic translations have entries ~ e^d, so compare
// against a tolerance relative to the squared largest entry there.
double check_isometry(Geometry g, const Isometry& M);

// ---------------------------------------------------------------------------------------------
// Geodesics and planes

// The point at parameter t in [0, 1] of the geodesic segment from p (t = 0) to q (t = 1)
// (Eq. 13 and 17, slerp form): p sin((1-t)d)/sin d + q sin(td)/sin d, sinh for hyperbolic,
// linear for Euclidean; stable as d -> 0. Elliptic uses the nearer of q and -q (so t = 1 may
// give -q). Precondition (spherical): p and q are not antipodal.
Point4 geodesic_lerp(Geometry g, const Point4& p, const Point4& q, double t);

// The midpoint of the geodesic segment pq: geodesic_lerp(g, p, q, 0.5).
Point4 geodesic_midpoint(Geometry g, const Point4& p, const Point4& q);

// The plane through three points as a unit normal n with <n, p> = <n, a> = <n, b> = 0 (Eq. 18:
// the 4D cross product of the rows p, a, b with the last column times L) and <n, n> = 1.
// The sign is chosen so that n.xyz points along (a - p) x (b - p) for a small triangle in every
// geometry; this is Eq. 18 times L. Euclidean: n = (N, -N.p) with N = (a-p) x (b-p) unit; there
// the plane equation is the plain 4D dot: dot4(n, x) = 0 for x = (X, 1) (metric_dot drops w).
// Collinear points give the zero vector.
Vec4 plane_through(Geometry g, const Point4& p, const Point4& a, const Point4& b);

// The signed geodesic distance of x from a plane given by its normal (as from plane_through; it
// need not be unit): asin(<x, n^>) (S, elliptic), asinh(<x, n^>) (H), n^.x (E, plain dot),
// n^ = n / sqrt(<n, n>). Positive on the side n points to. Elliptic: the sign flips with the
// representative of x; the magnitude is the distance.
double point_plane_distance(Geometry g, const Point4& x, const Vec4& plane);

// The geodesic distance from x to the geodesic segment ab (its interior or an endpoint).
// Elliptic: the segment is the shorter one, and x and -x are both tried.
// Precondition (spherical): a and b are not antipodal.
double point_segment_distance(Geometry g, const Point4& x, const Point4& a, const Point4& b);

// ---------------------------------------------------------------------------------------------
// Deviation of drawn geodesic triangles from their ideal surface (math.md, "Refinement")

// The deviation (curved units) of the segment ab (Euclidean source positions, radius in source
// units): the distance of exp((a + b) / 2R) from the geodesic segment between exp(a / R) and
// exp(b / R); beyond the injective radius of elliptic and spherical space the quarter points are
// measured too and the fitted peak taken.
double segment_deviation(Geometry g, double radius, const Vec3& a, const Vec3& b);

// The deviation (curved units) of the triangle abc: the largest of its three segment deviations
// and of its interior's distance from the geodesic plane through the three ported vertices (a
// cubic fitted to the centroid and edge midpoints; for collinear vertices: the nearest of the
// three segments). Within 2% of a dense measurement (tests/kernel/deviation_measure_test.cpp).
double triangle_deviation(Geometry g, double radius, const Vec3& a, const Vec3& b, const Vec3& c);

// The same measures for a hot path (refinement, inspection): it works with s2 = sin^2 (S) or
// sinh^2 (H) of a distance, which the metric gives without any inverse trigonometric function,
// and compares it with the same function of a tolerance; points are ported once by the caller.
struct DeviationMeasure {
  DeviationMeasure() = default;
  // For geometry g at curvature radius `radius`; tolerance and max_edge in source units.
  DeviationMeasure(Geometry geometry, double radius, double tolerance_source = 0,
                   double max_edge_source = INFINITY)
      : g(geometry),
        inv_radius(1 / radius),
        tolerance(tolerance_source / radius),
        max_edge(max_edge_source / radius) {
    init();
  }
  Geometry g = Geometry::hyperbolic;
  double inv_radius = 1;
  double tolerance = 0;        // curved units
  double max_edge = INFINITY;  // curved units

  // Called by the constructors; call again after changing the fields above.
  void init();
  double L = -1;
  double tolerance_s2 = 0;       // s2 of the tolerance
  double max_chord2 = INFINITY;  // <p - q, p - q> of an edge of length max_edge

  // exp(source / R), accurate to a few ulps (the decisions do not need the kernel's last bit).
  Point4 port(const Vec3& source) const;
  // s2 of the deviation of segment ab (source positions and their ported points). The caller
  // passes the endpoints in a canonical order so that both sides agree bit for bit.
  double segment_s2(const Vec3& a, const Vec3& b, const Point4& pa, const Point4& pb) const;
  // s2 of the distance of ported point m from the geodesic segment between pa and pb.
  double point_segment_s2(const Point4& m, const Point4& pa, const Point4& pb) const;
  // s2 of the interior deviation of the triangle abc: the largest distance of the ideal surface
  // from the geodesic plane, from its centroid and edge midpoints by a fitted cubic (see there).
  double centroid_s2(const Vec3& a, const Vec3& b, const Vec3& c, const Point4& pa,
                     const Point4& pb, const Point4& pc) const;
  bool too_long(const Point4& pa, const Point4& pb) const;
  // The distance (curved units) whose s2 is given.
  double distance_of(double s2) const;

  // The deviation (curved units) of a segment and of a triangle (its edges and its interior).
  double segment(const Vec3& a, const Vec3& b, const Point4& pa, const Point4& pb) const {
    return distance_of(segment_s2(a, b, pa, pb));
  }
  double triangle_s2(const Vec3& a, const Vec3& b, const Vec3& c, const Point4& pa,
                     const Point4& pb, const Point4& pc) const {
    return std::max({segment_s2(a, b, pa, pb), segment_s2(b, c, pb, pc), segment_s2(c, a, pc, pa),
                     centroid_s2(a, b, c, pa, pb, pc)});
  }
  // True when the segment must be split (deviation or length); `deviation` receives its s2.
  bool segment_fails(const Vec3& a, const Vec3& b, const Point4& pa, const Point4& pb,
                     double& deviation_s2) const {
    deviation_s2 = segment_s2(a, b, pa, pb);
    return deviation_s2 > tolerance_s2 || too_long(pa, pb);
  }
};

// ---------------------------------------------------------------------------------------------
// Camera

// The view matrix V = C^-1 of a camera isometry C whose columns are right, up, back and the eye
// point (Eq. 26 is the row form). V takes the eye to the origin, looking along -z.
Mat4 view_matrix(Geometry g, const Isometry& camera);

// The perspective matrix (Eq. 28 transposed) for OpenGL clip space: x_clip = x / sx,
// y_clip = y / sy, z_clip = a z + b w, w_clip = -z, with sy = tan(fovy / 2), sx = aspect * sy;
// a, b put the point at geodesic distance near_curved on the axis at depth -1 and far_curved at
// +1 (Euclidean a = -(n+f)/(f-n), b = -2nf/(f-n); hyperbolic sinh in place of the lengths;
// spherical and elliptic sin). Hyperbolic: overflow-free for any far plane (far = 1e300 gives
// the infinite-far matrix a = -e^2n, b = -2 sinh(n) e^n). Preconditions: 0 < fovy < pi,
// aspect > 0, 0 < near < far (spherical and elliptic: far - near < pi and far < pi;
// hyperbolic: near below 350, where e^2n overflows).
Mat4 perspective(Geometry g, double fovy_radians, double aspect, double near_curved,
                 double far_curved);

// The perspective for a floating-point depth buffer with the clip range [0, 1]
// (glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE)) and depth reversed: the point at near_curved on
// the axis at depth 1, far_curved at 0 (depth test GREATER, cleared to 0). Along the axis the
// depth is -A + B c(t) / s(t) (c / s = 1/t, coth t, cot t); hyperbolic, it falls like e^-2t
// toward the far plane, where float keeps its relative precision, so distance is resolved to
// about 2^-24 cosh^2 rho curved units at any distance, rho the point's geodesic distance from
// the view axis (the standard form: 2^-24 sinh^2 t / (sinh(n) e^n)). Compose it with the view in
// double: the clip z of a far point is a small difference of large camera-space coordinates.
// Same clip x, y and w as perspective(); same preconditions.
Mat4 perspective_reversed(Geometry g, double fovy_radians, double aspect, double near_curved,
                          double far_curved);

// A camera isometry at eye looking at target: columns right, up, back, eye, orthonormal in the
// metric (Gram-Schmidt with metric_dot), back = -direction(eye, target) normalized, up the
// tangent part of `up` orthogonal to back, right completing a right-handed frame
// (right = up x back at the origin). Precondition: eye != target; if up is parallel to the view
// direction another axis is used.
Isometry look_at(Geometry g, const Point4& eye, const Point4& target, const Tangent4& up);

// ---------------------------------------------------------------------------------------------
// Dynamics (Sect. 6)

// The unit tangent vector at `at` toward `source` (Eq. 31); zero when the points coincide.
Tangent4 field_direction(Geometry g, const Point4& at, const Point4& source);

// The strength of a point source's field at `at`: charge / attenuation(at, source)
// (1 / sin^2 d, 1 / sinh^2 d, 1 / d^2). Infinite when the points coincide.
double field_strength(Geometry g, const Point4& at, const Point4& source, double charge);

// A point mass for integrate_step: its position on the geometry and its velocity (curved units
// per unit time).
struct Particle {
  Point4 position;
  Tangent4 velocity;  // tangent at position
};

// One explicit step of length dt: the velocity is kicked by the acceleration (projected to the
// tangent space), then the particle moves along the geodesic with that velocity for dt and the
// velocity is carried parallel to the new point (exact for free motion); finally position and
// velocity are projected back (Eq. 36). The result stays on the manifold.
Particle integrate_step(Geometry g, const Particle& p, const Tangent4& acceleration, double dt);

// The center of mass (Eq. 37 to 39): the weighted sum of the points projected back onto the
// geometry. weights must be empty (all 1) or have points.size() elements, all positive.
// Elliptic flips each point to the representative nearer the first point. If the weighted sum
// vanishes (e.g. two antipodal points on S^3) or points is empty, returns origin().
Point4 center_of_mass(Geometry g, std::span<const Point4> points, std::span<const double> weights);

// ---------------------------------------------------------------------------------------------
// Batched porting, the converter's hot path (Sect. 5)

// Ports vertex positions to the geometry: out[i] = exp_map(g, positions_curved_units[i]) (Eq. 29).
// Positions must already be divided by the curvature radius. out must have at least
// positions.size() elements; only that many are written.
void port_points(Geometry g, std::span<const Vec3> positions_curved_units, std::span<Vec4> out);

// Ports positions and their normals: out_points[i] = exp_map(g, positions[i]) and
// out_normals[i] = surface_normal(g, positions[i], normals[i]), so <p, n> = 0 and <n, n> = 1.
// A zero normal gives the zero vector. normals must have positions.size() elements and both
// outputs at least that many; only positions.size() elements are written.
void port_points_and_normals(Geometry g, std::span<const Vec3> positions,
                             std::span<const Vec3> normals, std::span<Vec4> out_points,
                             std::span<Vec4> out_normals);

// The same for surface tangents: out_tangents[i] = surface_tangent(g, positions[i],
// tangents[i]).
void port_points_and_tangents(Geometry g, std::span<const Vec3> positions,
                              std::span<const Vec3> tangents, std::span<Vec4> out_points,
                              std::span<Vec4> out_tangents);

}  // namespace curvify
