// The vectorized porting paths (AVX2, AVX-512, SLEEF) against the scalar one (libm): close to
// it over wide random inputs and the special cases (P = 0, the series branch, the antipode,
// overflow, zero vectors), as accurate against long double, and results that do not depend on
// where a batch is cut. On a CPU (or a build)
// without a path its tests are skipped, and the scalar path is what the library runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "port_paths.h"

namespace curvify {
namespace {

using detail::PortPath;
using detail::PortRule;

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Inputs {
  std::vector<Vec3> positions, vectors;
};

Vec3 random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  for (;;) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    if (dot(v, v) > 1e-6) return v / std::sqrt(dot(v, v));
  }
}

// Random positions with |P| log-uniform over [1e-300, reach] (so the series branch, the
// antipode's neighbourhood and far points all come up), random vectors of random length
// (some zero, some along P), then the special cases.
Inputs make_inputs(Geometry g, int count) {
  std::mt19937_64 rng(20 + static_cast<int>(g));
  const double reach = g == Geometry::hyperbolic ? 800.0 : g == Geometry::euclidean ? 1e6 : 40.0;
  std::uniform_real_distribution<double> u(0, 1), log_d(-300, std::log10(reach));
  Inputs in;
  for (int i = 0; i < count; ++i) {
    const Vec3 dir = random_direction(rng);
    const double d = i % 4 == 0 ? u(rng) * reach / 8 : std::pow(10.0, log_d(rng));
    const Vec3 P = dir * d;
    Vec3 E = random_direction(rng) * std::pow(10.0, 4 * u(rng) - 2);
    if (i % 17 == 0) E = {};
    if (i % 13 == 0) E = dir * (0.5 + u(rng));
    in.positions.push_back(P), in.vectors.push_back(E);
  }
  const Vec3 axis{1, 0, 0}, diag = Vec3{2, -3, 6} / 7.0;
  const double specials[] = {0,       1e-320, 1e-160, 1e-9,    1e-4,  2e-3 * (1 - 1e-15),
                             2e-3,    2.1e-3, 1,      kPi / 2, kPi,   2 * kPi,
                             3 * kPi, 30,     100,    700,     709.5, 710,
                             1000,    1419,   1420,   1e5,     1e300, kInf};
  for (double d : specials) {
    for (const Vec3& dir : {axis, diag}) {
      for (const Vec3& E :
           {Vec3{}, dir, Vec3{0, 1, 0}, dir * -3.0 + Vec3{0, 0, 1e-9}, Vec3{0.3, -0.4, 0.5}}) {
        in.positions.push_back(dir * d), in.vectors.push_back(E);
      }
    }
  }
  return in;
}

struct Output {
  std::vector<Vec4> points, vectors;
};

Output port(PortPath path, Geometry g, PortRule rule, const Inputs& in) {
  Output out{std::vector<Vec4>(in.positions.size()), std::vector<Vec4>(in.positions.size())};
  detail::port_on(path, g, rule, in.positions, in.vectors, out.points, out.vectors);
  return out;
}

// The distance of a from b in units of the last place of b's largest component: the 4D
// point's or vector's own scale. A component that cancels to near zero (cos d at d ~ pi/2, a
// normal's small components) carries the rounding of the scale it cancelled from in the
// scalar path too, so ulps of the component itself would measure that cancellation.
double ulps(const Vec4& a, const Vec4& b) {
  const double scale = std::max({std::abs(b.x), std::abs(b.y), std::abs(b.z), std::abs(b.w)});
  const double ulp =
      scale > 0 ? std::nextafter(scale, kInf) - scale : std::numeric_limits<double>::denorm_min();
  double worst = 0;
  for (int k = 0; k < 4; ++k) {
    const double x = (&a.x)[k], y = (&b.x)[k];
    if (std::isnan(x) || std::isnan(y) || std::isinf(x) || std::isinf(y)) {
      // Overflow (far hyperbolic points): the same infinity, or NaN on both.
      if (!(std::isnan(x) && std::isnan(y)) && x != y) return kInf;
      continue;
    }
    worst = std::max(worst, std::abs(x - y) / ulp);
  }
  return worst;
}

struct Case {
  PortPath path;
  Geometry g;
  PortRule rule;
};

std::string case_name(const testing::TestParamInfo<Case>& info) {
  const char* path = info.param.path == PortPath::avx2 ? "avx2" : "avx512";
  const char* rule = info.param.rule == PortRule::none     ? "points"
                     : info.param.rule == PortRule::normal ? "normals"
                                                           : "tangents";
  return std::string(path) + "_" + std::string(geometry_name(info.param.g)) + "_" + rule;
}

class PortPaths : public testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    if (!detail::port_path_supported(GetParam().path))
      GTEST_SKIP() << "this build or CPU lacks the path";
  }
};

// The scalar path's formulas in long double (11 more bits): point and vector, as 4 + 4 values.
// Both paths round the same formulas in double, so this measures how far each is from what
// they compute; false where the rule's direction vanishes (the antipode's special case).
// sh_scale and ch_scale perturb sin h and cos h (or sinh, cosh) to measure the conditioning.
bool reference(Geometry g, PortRule rule, const Vec3& P, const Vec3& E, long double out[8],
               long double sh_scale = 1, long double ch_scale = 1) {
  using LD = long double;
  const bool hyperbolic = g == Geometry::hyperbolic, flat = g == Geometry::euclidean;
  const LD L = hyperbolic ? -1 : flat ? 0 : 1;
  const LD p[3] = {P.x, P.y, P.z}, e[3] = {E.x, E.y, E.z};
  const LD d2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2], h = std::sqrt(d2) / 2;
  const LD sh = (hyperbolic ? std::sinh(h) : std::sin(h)) * sh_scale;
  const LD ch = (hyperbolic ? std::cosh(h) : std::cos(h)) * ch_scale;
  const LD sc = h < 1e-6L ? 1 - L * h * h / 6 : sh / h;
  const LD S = flat ? 1 : sc * ch, C = flat ? 1 : 1 - L * 2 * sh * sh, K = flat ? 0 : sc * sc / 2;
  for (int k = 0; k < 3; ++k) out[k] = p[k] * S;
  out[3] = C;
  if (rule == PortRule::none) return true;
  LD v[3] = {e[0], e[1], e[2]};
  if (d2 > 0 && S != 1) {
    const LD pe = (p[0] * e[0] + p[1] * e[1] + p[2] * e[2]) / d2, sign = S < 0 ? -1 : 1;
    for (int k = 0; k < 3; ++k)
      v[k] = rule == PortRule::normal ? e[k] * sign + p[k] * pe * (std::abs(S) - sign)
                                      : e[k] * S + p[k] * pe * (1 - S);
  }
  const LD vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (!(vv > 0)) return false;
  for (LD& x : v) x /= std::sqrt(vv);
  const LD pv = p[0] * v[0] + p[1] * v[1] + p[2] * v[2], k = L * K * pv;
  for (int c = 0; c < 3; ++c) out[4 + c] = v[c] - k * p[c];
  out[7] = -L * S * pv;
  return true;
}

// The largest difference of a from b, in ulps of b's largest component.
double ulps_from(const Vec4& a, const long double b[4]) {
  long double scale = 0;
  for (int k = 0; k < 4; ++k) scale = std::max(scale, std::abs(b[k]));
  const double s = static_cast<double>(scale);
  const double ulp =
      s > 0 ? std::nextafter(s, kInf) - s : std::numeric_limits<double>::denorm_min();
  long double worst = 0;
  for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs((&a.x)[k] - b[k]));
  return static_cast<double>(worst / ulp);
}

bool finite(const Vec4& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

// SLEEF's sin, cos and expm1 and libm's are each within 1 ulp of the exact value, so they differ
// by 1 ulp (rarely 2) in a few percent of arguments. The formulas square and multiply them
// (C = 1 - 2 sin^2 h, S = sin h cos h / h, K = S^2 / (1 + C)), which takes a 1-ulp difference of
// sin h to 4 ulp of C where sin h ~ 1 (d ~ pi), 6 in the hyperbolic C = 1 + 2 sinh^2 h; and
// the vector rules subtract nearly equal terms where S is far from 1 (E S - P^ (P^ . E)(S - 1)),
// where a 1-ulp change of sin h or cos h moves the vector by many ulps. So: points within
// kPointUlps of the scalar path; vectors within kVectorUlps times the rule's cancellation, plus
// twice what 1 ulp of sin h and of cos h move them by (measured on the long double evaluation);
// the same infinities and NaNs (overflow beyond d ~ 709) everywhere.
constexpr double kPointUlps = 6, kVectorUlps = 8;

TEST_P(PortPaths, CloseToTheScalarPath) {
  const auto [path, g, rule] = GetParam();
  const Inputs in = make_inputs(g, 200000);
  const Output want = port(PortPath::scalar, g, rule, in), got = port(path, g, rule, in);
  double worst_point = 0, worst_vector = 0;
  size_t differ = 0, over_2 = 0, ill_conditioned = 0;
  for (size_t i = 0; i < in.positions.size(); ++i) {
    const double d = std::sqrt(dot(in.positions[i], in.positions[i]));
    const double up = ulps(got.points[i], want.points[i]);
    ASSERT_LE(up, kPointUlps) << "point " << i << " |P| = " << d;
    worst_point = std::max(worst_point, up);
    differ += std::memcmp(&got.points[i], &want.points[i], sizeof(Vec4)) != 0;
    double uv = 0;
    if (rule != PortRule::none) {
      uv = ulps(got.vectors[i], want.vectors[i]);
      ASSERT_EQ(finite(got.vectors[i]), finite(want.vectors[i])) << "vector " << i;
      long double ref[8], ref_sh[8], ref_ch[8];
      const long double u = 0x1p-52L;
      const Vec3 &P = in.positions[i], &E = in.vectors[i];
      if (finite(want.vectors[i]) && reference(g, rule, P, E, ref) &&
          reference(g, rule, P, E, ref_sh, 1 + u, 1) &&
          reference(g, rule, P, E, ref_ch, 1, 1 + u)) {
        Vec4 r;
        for (int k = 0; k < 4; ++k) (&r.x)[k] = static_cast<double>(ref[4 + k]);
        const double sensitivity = ulps_from(r, ref_sh + 4) + ulps_from(r, ref_ch + 4);
        // The rule's cancellation: E S - P^ (P^ . E)(S - 1) loses |S| (tangents), the normal's
        // E - P^ (P^ . E)(1 - |S|) loses 1 / |S|, of the rounding of its terms.
        const double S = std::abs(static_cast<double>(ref[0] / P.x));
        const double loss = P.x == 0 || !(S > 0) ? 1 : rule == PortRule::tangent ? S : 1 / S;
        const double allowed = kVectorUlps * std::max(1.0, 4 * loss) + 2 * sensitivity;
        // Beyond a loss of 1e12 (hyperbolic tangents past d ~ 30) neither path keeps 4 digits.
        if (!(allowed < kInf) || loss > 1e12) {
          ++ill_conditioned;
          continue;
        }
        ASSERT_LE(uv, allowed) << "vector " << i << " |P| = " << d << " sensitivity " << sensitivity
                               << " loss " << loss;
        worst_vector = std::max(worst_vector, uv - (allowed - kVectorUlps));
      }
      differ += std::memcmp(&got.vectors[i], &want.vectors[i], sizeof(Vec4)) != 0;
    }
    over_2 += std::max(up, uv) > 2;
  }
  // Not vacuous: SLEEF and libm round differently somewhere; Euclidean has no such function.
  if (g != Geometry::euclidean) {
    EXPECT_GT(differ, 0u);
  } else {
    EXPECT_EQ(differ, 0u);
  }
  std::printf(
      "  worst %.3g ulp (points), %.3g ulp (vectors, beyond their conditioning; %zu "
      "left out); of "
      "%zu elements %zu differ, %zu by more than 2 ulp\n",
      worst_point, worst_vector, ill_conditioned, in.positions.size(), differ, over_2);
}

// Within reach of a scene (|P| < 12): against long double the vector path's worst error is the
// scalar path's, to 2 ulp.
TEST_P(PortPaths, AsAccurateAsTheScalarPath) {
  const auto [path, g, rule] = GetParam();
  if (g == Geometry::euclidean) {
    // No transcendental function: the same operations in the same order, so the same bits.
    const Inputs in = make_inputs(g, 20000);
    const Output want = port(PortPath::scalar, g, rule, in), got = port(path, g, rule, in);
    EXPECT_EQ(std::memcmp(want.points.data(), got.points.data(), got.points.size() * sizeof(Vec4)),
              0);
    EXPECT_EQ(
        std::memcmp(want.vectors.data(), got.vectors.data(), got.vectors.size() * sizeof(Vec4)), 0);
    return;
  }
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  Inputs in;
  for (int i = 0; i < 100000; ++i)
    in.positions.push_back(random_direction(rng) * (12 * u(rng))),
        in.vectors.push_back(random_direction(rng));
  const Output scalar = port(PortPath::scalar, g, rule, in), simd = port(path, g, rule, in);
  double worst[2][2] = {};  // [point, vector][scalar, vector path]
  for (size_t i = 0; i < in.positions.size(); ++i) {
    long double ref[8];
    if (!reference(g, rule, in.positions[i], in.vectors[i], ref)) continue;
    for (int what = 0; what < (rule == PortRule::none ? 1 : 2); ++what) {
      const Vec4& a = what ? scalar.vectors[i] : scalar.points[i];
      const Vec4& b = what ? simd.vectors[i] : simd.points[i];
      worst[what][0] = std::max(worst[what][0], ulps_from(a, ref + 4 * what));
      worst[what][1] = std::max(worst[what][1], ulps_from(b, ref + 4 * what));
    }
  }
  std::printf(
      "  worst error against long double: points %.3g (scalar) %.3g (vector path) ulp, "
      "vectors %.3g %.3g ulp\n",
      worst[0][0], worst[0][1], worst[1][0], worst[1][1]);
  EXPECT_LE(worst[0][1], worst[0][0] + 2);
  EXPECT_LE(worst[1][1], worst[1][0] + 2);
}

// The converter ports a primitive in pieces on threads: any cut gives the same bytes, because
// every element goes through a full vector (the last few zero-padded).
TEST_P(PortPaths, ResultsDoNotDependOnWhereTheBatchIsCut) {
  const auto [path, g, rule] = GetParam();
  const Inputs in = make_inputs(g, 3000);
  const Output whole = port(path, g, rule, in);
  std::mt19937_64 rng(7);
  const size_t n = in.positions.size();
  Output pieces{std::vector<Vec4>(n), std::vector<Vec4>(n)};
  for (size_t start = 0; start < n;) {
    const size_t len = std::min<size_t>(n - start, 1 + rng() % 23);
    detail::port_on(path, g, rule, std::span(in.positions).subspan(start, len),
                    std::span(in.vectors).subspan(start, len),
                    std::span(pieces.points).subspan(start, len),
                    std::span(pieces.vectors).subspan(start, len));
    start += len;
  }
  EXPECT_EQ(std::memcmp(whole.points.data(), pieces.points.data(), n * sizeof(Vec4)), 0);
  if (rule != PortRule::none) {
    EXPECT_EQ(std::memcmp(whole.vectors.data(), pieces.vectors.data(), n * sizeof(Vec4)), 0);
  }
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (PortPath path : {PortPath::avx2, PortPath::avx512})
    for (Geometry g :
         {Geometry::euclidean, Geometry::elliptic, Geometry::spherical, Geometry::hyperbolic})
      for (PortRule rule : {PortRule::none, PortRule::normal, PortRule::tangent})
        cases.push_back({path, g, rule});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Paths, PortPaths, testing::ValuesIn(all_cases()), case_name);

// The public batched functions take the widest path this CPU has.
TEST(PortPathChoice, BatchedFunctionsUseTheDefaultPath) {
  const Inputs in = make_inputs(Geometry::hyperbolic, 500);
  const Output want = port(detail::default_port_path(), Geometry::hyperbolic, PortRule::normal, in);
  Output got{std::vector<Vec4>(in.positions.size()), std::vector<Vec4>(in.positions.size())};
  port_points_and_normals(Geometry::hyperbolic, in.positions, in.vectors, got.points, got.vectors);
  EXPECT_EQ(std::memcmp(want.points.data(), got.points.data(), got.points.size() * sizeof(Vec4)),
            0);
  EXPECT_EQ(std::memcmp(want.vectors.data(), got.vectors.data(), got.vectors.size() * sizeof(Vec4)),
            0);
  EXPECT_TRUE(detail::port_path_supported(PortPath::scalar));
}

}  // namespace
}  // namespace curvify
