// The candy-wrapper question of curved skinning (docs/format.md, section 8.1; docs/math.md,
// "Skinning blends"): a ring of a tube at a joint, weighted half to a joint that stays and half
// to one that twists about the tube's axis (or bends about the joint) by an angle, blended
//   linear: p = project(sum w_j K_j x)                 (version 3, what the shader draws)
//   log-exp: p = exp(sum w_j log K_j) x                 (the geodesic blend of the isometries)
// in hyperbolic, spherical and Euclidean space, the joint 1.5 curved units from the origin (both
// blends commute with isometries, so the distance does not matter: a run with 0.5 printed the same
// table). Then the CPU cost of each blend per vertex (two influences; the log-exp blend's logs
// are per joint, its exp is per vertex, by a series as a shader would).
// Prints the ring's radius (mean geodesic distance of its points from the blended joint centre)
// and perimeter, relative to the rest ring. Usage: curvify_candy_wrapper (no arguments).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "curvify/kernel.h"

namespace {

using namespace curvify;

Mat4 scaled(const Mat4& a, double s) {
  Mat4 r = a;
  for (double& v : r.m) v *= s;
  return r;
}
Mat4 sum(const Mat4& a, const Mat4& b) {
  Mat4 r = a;
  for (int k = 0; k < 16; ++k) r.m[std::size_t(k)] += b.m[std::size_t(k)];
  return r;
}
double norm(const Mat4& a) {
  double s = 0;
  for (const double v : a.m) s += v * v;
  return std::sqrt(s);
}
// General inverse (Gauss-Jordan with partial pivoting): the square-root iterates below are not
// isometries.
Mat4 general_inverse(Mat4 a) {
  Mat4 inv = Mat4::identity();
  for (int c = 0; c < 4; ++c) {
    int pivot = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::abs(a(r, c)) > std::abs(a(pivot, c))) pivot = r;
    for (int k = 0; k < 4; ++k)
      std::swap(a(c, k), a(pivot, k)), std::swap(inv(c, k), inv(pivot, k));
    const double d = a(c, c);
    for (int k = 0; k < 4; ++k) a(c, k) /= d, inv(c, k) /= d;
    for (int r = 0; r < 4; ++r) {
      if (r == c) continue;
      const double f = a(r, c);
      for (int k = 0; k < 4; ++k) a(r, k) -= f * a(c, k), inv(r, k) -= f * inv(c, k);
    }
  }
  return inv;
}
// exp by scaling and squaring of a Taylor series.
Mat4 matrix_exp(const Mat4& x) {
  int squarings = 0;
  double n = norm(x);
  while (n > 0.25) n /= 2, ++squarings;
  const Mat4 y = scaled(x, std::ldexp(1.0, -squarings));
  Mat4 term = Mat4::identity(), out = Mat4::identity();
  for (int k = 1; k < 20; ++k) {
    term = scaled(term * y, 1.0 / k);
    out = sum(out, term);
  }
  for (int s = 0; s < squarings; ++s) out = out * out;
  return out;
}
// log by inverse scaling and squaring: square roots (Denman-Beavers) until near I, then the
// series of log(I + E).
Mat4 matrix_log(Mat4 a) {
  int roots = 0;
  const Mat4 I = Mat4::identity();
  while (norm(sum(a, scaled(I, -1))) > 0.1 && roots < 40) {
    Mat4 y = a, z = I;
    for (int k = 0; k < 60; ++k) {
      const Mat4 y_next = scaled(sum(y, general_inverse(z)), 0.5);
      z = scaled(sum(z, general_inverse(y)), 0.5);
      y = y_next;
    }
    a = y, ++roots;
  }
  const Mat4 e = sum(a, scaled(I, -1));
  Mat4 power = e, out;  // out starts at zero
  for (int k = 1; k < 40; ++k) {
    out = sum(out, scaled(power, (k % 2 ? 1.0 : -1.0) / k));
    power = power * e;
  }
  return scaled(out, std::ldexp(1.0, roots));
}

struct Ring {
  double radius, perimeter;
};

// The ring of n points at curved distance r from the joint centre c = exp((0, y0, 0)), in the
// plane orthogonal to the axis, moved by `blend` (a point -> its blended image).
template <typename Blend>
Ring ring(Geometry g, double y0, double r, const Blend& blend) {
  constexpr int n = 64;
  const Isometry to_joint = translation(g, exp_map(g, {0, y0, 0}));
  const Point4 centre = blend(to_joint * origin());
  Ring out{0, 0};
  Point4 first, previous;
  for (int i = 0; i < n; ++i) {
    const double phi = 2 * std::numbers::pi * i / n;
    const Point4 p = blend(to_joint * exp_map(g, {r * std::cos(phi), 0, r * std::sin(phi)}));
    out.radius += distance(g, p, centre) / n;
    if (i == 0)
      first = p;
    else
      out.perimeter += distance(g, previous, p);
    previous = p;
  }
  out.perimeter += distance(g, previous, first);
  return out;
}

}  // namespace

int main() {
  const double r = 0.2;
  std::printf(
      "ring radius %.2f curved units, weights 1/2 : 1/2; radius and perimeter relative "
      "to the rest ring\n",
      r);
  std::printf("%-10s %-6s %-5s %5s | %-15s | %-15s\n", "geometry", "motion", "y0", "angle",
              "linear r / perim", "log-exp r / perim");
  for (const Geometry g : {Geometry::hyperbolic, Geometry::spherical, Geometry::euclidean})
    for (const char* motion : {"twist", "bend"})
      for (const double y0 : {1.5})
        for (const double degrees : {45.0, 90.0, 135.0, 170.0}) {
          const double a = degrees * std::numbers::pi / 180;
          const Isometry to_joint = translation(g, exp_map(g, {0, y0, 0}));
          const Vec3 axis = motion[0] == 't' ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
          const Vec3 s = axis * std::sin(a / 2);
          const Isometry turn = rotation(Quat{s.x, s.y, s.z, std::cos(a / 2)});
          const Mat4 K1 = (to_joint * turn * inverse(g, to_joint)).m;
          const Mat4 half = matrix_exp(scaled(matrix_log(K1), 0.5));
          auto linear = [&](const Point4& x) {
            return project_to_geometry(g, scaled(sum(Mat4::identity(), K1), 0.5) * x.v);
          };
          auto log_exp = [&](const Point4& x) { return project_to_geometry(g, half * x.v); };
          const Ring rest = ring(g, y0, r, [](const Point4& x) { return x; });
          const Ring lin = ring(g, y0, r, linear), le = ring(g, y0, r, log_exp);
          std::printf("%-10s %-6s %-5.1f %5.0f | %6.3f / %6.3f | %6.3f / %6.3f\n",
                      std::string(geometry_name(g)).c_str(), motion, y0, degrees,
                      lin.radius / rest.radius, lin.perimeter / rest.perimeter,
                      le.radius / rest.radius, le.perimeter / rest.perimeter);
        }
  // Cost per vertex: the linear blend (a weighted sum of two matrices, a product, a projection)
  // against the log-exp blend (the joints' logs once, then per vertex the weighted sum of logs,
  // its exp by 3 squarings of an 8-term series, a product).
  const Geometry g = Geometry::hyperbolic;
  const Mat4 K1 =
      (translation(g, exp_map(g, {0, 1.5, 0})) * rotation(Quat{0, 0, std::sin(0.6), std::cos(0.6)}))
          .m;
  const Mat4 L1 = matrix_log(K1);
  constexpr int kVertices = 200000;
  double check = 0;
  auto seconds = [](auto f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const double linear = seconds([&] {
    for (int i = 0; i < kVertices; ++i) {
      const double w = double(i) / kVertices;
      const Mat4 s = sum(scaled(Mat4::identity(), 1 - w), scaled(K1, w));
      check += project_to_geometry(g, s * Vec4{0.1, 0.2, 0.3, 1}).v.x;
    }
  });
  const double log_exp = seconds([&] {
    for (int i = 0; i < kVertices; ++i) {
      const Mat4 x = scaled(L1, double(i) / kVertices * 0.125);
      Mat4 term = Mat4::identity(), e = Mat4::identity();
      for (int k = 1; k <= 8; ++k) term = scaled(term * x, 1.0 / k), e = sum(e, term);
      for (int s = 0; s < 3; ++s) e = e * e;
      check += project_to_geometry(g, e * Vec4{0.1, 0.2, 0.3, 1}).v.x;
    }
  });
  std::printf("CPU per vertex: linear %.1f ns, log-exp %.1f ns (%.1fx) [checksum %.3f]\n",
              1e9 * linear / kVertices, 1e9 * log_exp / kVertices, log_exp / linear, check);
  return 0;
}
