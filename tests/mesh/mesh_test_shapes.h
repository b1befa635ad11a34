#pragma once
// Closed test meshes built from exact lattice coordinates (shared vertices are bit-identical).
#include <cmath>
#include <numbers>
#include <vector>

#include "furrow/dem/mesh_io.h"

namespace furrow::dem::test {

// Orients triangle (a, b, c) so that its normal has a positive component along `want`.
inline Triangle oriented(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& want) {
  return dot(cross(b - a, c - a), want) >= 0 ? Triangle{a, b, c} : Triangle{a, c, b};
}

// Box [lo, hi] with every face split into n x n quads (2 n^2 triangles per face); normals
// outward, or into the box when `inward`.
inline std::vector<Triangle> subdivided_box(const Vec3& lo, const Vec3& hi, int n, bool inward) {
  std::vector<Triangle> tris;
  const double L[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
  const double o[3] = {lo.x, lo.y, lo.z};
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      auto point = [&](int i, int j) {
        double p[3];
        p[axis] = side ? o[axis] + L[axis] : o[axis];
        p[u] = o[u] + L[u] * i / n;
        p[v] = o[v] + L[v] * j / n;
        return Vec3{p[0], p[1], p[2]};
      };
      double w[3] = {0, 0, 0};
      w[axis] = (side ? 1.0 : -1.0) * (inward ? -1.0 : 1.0);
      const Vec3 want{w[0], w[1], w[2]};
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          tris.push_back(oriented(point(i, j), point(i + 1, j), point(i + 1, j + 1), want));
          tris.push_back(oriented(point(i, j), point(i + 1, j + 1), point(i, j + 1), want));
        }
    }
  return tris;
}

// Hexagonal prism of circumradius r between z = 0 and z = h: each cap is a fan of 6 coplanar
// triangles around its centre vertex, so the top centre (0, 0, h) is shared by 6 facets.
inline std::vector<Triangle> hex_prism(double r, double h) {
  std::vector<Triangle> tris;
  auto rim = [&](int k, double z) {
    const double t = 2 * std::numbers::pi * k / 6;
    return Vec3{r * std::cos(t), r * std::sin(t), z};
  };
  for (int k = 0; k < 6; ++k) {
    tris.push_back(oriented({0, 0, h}, rim(k, h), rim(k + 1, h), {0, 0, 1}));
    tris.push_back(oriented({0, 0, 0}, rim(k, 0), rim(k + 1, 0), {0, 0, -1}));
    const Vec3 out = rim(k, 0) + rim(k + 1, 0);
    tris.push_back(oriented(rim(k, 0), rim(k + 1, 0), rim(k + 1, h), out));
    tris.push_back(oriented(rim(k, 0), rim(k + 1, h), rim(k, h), out));
  }
  return tris;
}

}  // namespace furrow::dem::test
