// Voronoi-region classification of the closest point on a triangle, against answers computed by
// hand for the right triangle a = (0,0,0), b = (1,0,0), c = (0,1,0) in the plane z = 0.
#include "closest_point.h"

#include <gtest/gtest.h>

namespace furrow::dem::mesh {
namespace {

const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};

void expect_point(const ClosestPoint& cp, Feature f, const Vec3& p) {
  EXPECT_EQ(cp.feature, f);
  // Exact arithmetic on these small binary fractions: only rounding of the division remains.
  EXPECT_NEAR(cp.point.x, p.x, 1e-15);
  EXPECT_NEAR(cp.point.y, p.y, 1e-15);
  EXPECT_NEAR(cp.point.z, p.z, 1e-15);
}

TEST(ClosestPoint, FaceInteriorIsTheFootOfThePerpendicular) {
  expect_point(closest_point_on_triangle({0.25, 0.25, 0.7}, a, b, c), Feature::kFace,
               {0.25, 0.25, 0});
  expect_point(closest_point_on_triangle({0.1, 0.5, -0.3}, a, b, c), Feature::kFace, {0.1, 0.5, 0});
}

TEST(ClosestPoint, EdgeRegionsProjectOntoTheEdge) {
  // Below edge ab (y < 0, 0 < x < 1): foot on ab.
  expect_point(closest_point_on_triangle({0.5, -0.5, 0.2}, a, b, c), Feature::kEdge0, {0.5, 0, 0});
  // Beyond the hypotenuse bc: (1,1,h) projects to its midpoint (0.5, 0.5).
  expect_point(closest_point_on_triangle({1, 1, 0.3}, a, b, c), Feature::kEdge1, {0.5, 0.5, 0});
  // Left of edge ca (x < 0).
  expect_point(closest_point_on_triangle({-0.4, 0.25, 0}, a, b, c), Feature::kEdge2, {0, 0.25, 0});
}

TEST(ClosestPoint, VertexRegions) {
  expect_point(closest_point_on_triangle({-1, -1, 0.5}, a, b, c), Feature::kVertex0, a);
  expect_point(closest_point_on_triangle({2, -0.5, 0}, a, b, c), Feature::kVertex1, b);
  expect_point(closest_point_on_triangle({-0.5, 2, 1}, a, b, c), Feature::kVertex2, c);
  // (2, 0.5): beyond b along ab and past the bc normal at b -> vertex b.
  expect_point(closest_point_on_triangle({2, 0.5, 0}, a, b, c), Feature::kVertex1, b);
}

}  // namespace
}  // namespace furrow::dem::mesh
