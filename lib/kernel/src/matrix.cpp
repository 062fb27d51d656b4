// Column-major 4x4 matrices (glTF / OpenGL layout: element (row, col) at m[col * 4 + row]).
#include "curvify/kernel.h"

namespace curvify {

Mat4 Mat4::identity() {
  Mat4 r;
  r.m[0] = r.m[5] = r.m[10] = r.m[15] = 1.0;
  return r;
}

Vec4 Mat4::operator*(const Vec4& v) const {
  return {m[0] * v.x + m[4] * v.y + m[8] * v.z + m[12] * v.w,
          m[1] * v.x + m[5] * v.y + m[9] * v.z + m[13] * v.w,
          m[2] * v.x + m[6] * v.y + m[10] * v.z + m[14] * v.w,
          m[3] * v.x + m[7] * v.y + m[11] * v.z + m[15] * v.w};
}

Mat4 Mat4::operator*(const Mat4& b) const {
  Mat4 r;
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      double s = 0.0;
      for (int k = 0; k < 4; ++k) s += (*this)(row, k) * b(k, col);
      r(row, col) = s;
    }
  }
  return r;
}

Mat4 Mat4::transposed() const {
  Mat4 r;
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) r(row, col) = (*this)(col, row);
  return r;
}

}  // namespace curvify
