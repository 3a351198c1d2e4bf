// kinema — 3x3 float matrix for rotation matrices.
//
// Row-major: m[row][col], so element a_ij of the seed document (appendix,
// "Euler Angles <=> Rotation Matrix") is m[i-1][j-1]. Plain aggregate: no heap,
// no exceptions, trivially copyable.
#pragma once

#include "engine/vec3.hpp"

namespace kinema {

struct Mat3 {
  static constexpr int kDim = 3;
  float m[kDim][kDim] = {{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}};

  static constexpr Mat3 identity() { return {}; }

  /// Matrix whose rows are r0, r1, r2.
  static constexpr Mat3 from_rows(const Vec3& r0, const Vec3& r1, const Vec3& r2) {
    Mat3 a;
    const Vec3 rows[kDim] = {r0, r1, r2};
    for (int i = 0; i < kDim; ++i) {
      a.m[i][0] = rows[i].x;
      a.m[i][1] = rows[i].y;
      a.m[i][2] = rows[i].z;
    }
    return a;
  }

  constexpr Vec3 row(int i) const { return {m[i][0], m[i][1], m[i][2]}; }
  constexpr Vec3 col(int j) const { return {m[0][j], m[1][j], m[2][j]}; }

  constexpr Vec3 operator*(const Vec3& v) const { return {row(0).dot(v), row(1).dot(v), row(2).dot(v)}; }

  constexpr Mat3 operator*(const Mat3& b) const {
    Mat3 c;
    for (int i = 0; i < kDim; ++i) {
      for (int j = 0; j < kDim; ++j) c.m[i][j] = row(i).dot(b.col(j));
    }
    return c;
  }

  /// For a rotation matrix the transpose is the inverse (seed, "Properties of
  /// Rotation Matrix").
  constexpr Mat3 transposed() const { return from_rows(col(0), col(1), col(2)); }

  /// +1 for a proper rotation.
  constexpr float determinant() const { return row(0).dot(row(1).cross(row(2))); }
};

}  // namespace kinema
