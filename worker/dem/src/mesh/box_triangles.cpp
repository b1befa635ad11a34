#include "furrow/dem/mesh_io.h"

namespace furrow::dem {

std::vector<Triangle> box_triangles(const Vec3& lo, const Vec3& hi, bool inward) {
  auto corner = [&](int i) {
    return Vec3{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
  };
  // Each face as 4 corner ids counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<Triangle> tris;
  for (const auto& q : quads) {
    const Vec3 a = corner(q[0]), b = corner(q[1]), c = corner(q[2]), d = corner(q[3]);
    if (inward) {
      tris.push_back({a, c, b});
      tris.push_back({a, d, c});
    } else {
      tris.push_back({a, b, c});
      tris.push_back({a, c, d});
    }
  }
  return tris;
}

}  // namespace furrow::dem
