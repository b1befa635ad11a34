// Measurement rules on constructed particle sets with known answers.
#include "furrow/scenarios/measure.h"

#include <gtest/gtest.h>

namespace furrow::scenarios {
namespace {

// A clump of 5 touching particles at lateral distance x0 (bulk) and one lone outlier further.
Snapshot throw_scene(double x0, double outlier_x) {
  Snapshot s;
  const double d = 0.01;
  for (int i = 0; i < 5; ++i) {
    s.positions.push_back({x0 - i * d, 0.2, 0.1});
    s.radii.push_back(d / 2);
  }
  s.positions.push_back({outlier_x, 0.2, 0.1});
  s.radii.push_back(d / 2);
  return s;
}

TEST(Measure, NeighbourRuleSkipsOutliers) {
  const Snapshot after = throw_scene(0.15, 0.30);
  const std::vector<bool> moved(after.positions.size(), true);
  ThrowSettings t;
  t.stations_y_m = {0.2};
  t.particle_diameter_m = 0.01;
  // Rule k = 3 within 2.5 d: the outermost clump particle has 2 neighbours (d and 2d away),
  // the next one in has 3, so the edge is x0 - d.
  const ThrowResult r = lateral_throw(after, moved, t, EdgeRule{3, 2.5, 0});
  EXPECT_NEAR(r.right_m_mean, 0.14, 1e-12);
  EXPECT_NEAR(r.left_m_mean, 0.0, 1e-12);
  EXPECT_NEAR(lateral_throw(after, moved, t, EdgeRule{2, 2.5, 0}).right_m_mean, 0.15, 1e-12);
  // Percentile rule (nearest rank): 6 distances, p50 -> 3rd smallest = 0.13.
  EXPECT_NEAR(lateral_throw(after, moved, t, EdgeRule{3, 2.5, 50}).right_m_mean, 0.13, 1e-12);
}

TEST(Measure, DisturbedThresholdAndArea) {
  Snapshot a = throw_scene(0.15, 0.30), b = a;
  b.positions[0].x += 0.006;  // > 5 mm
  b.positions[1].x += 0.004;  // < 5 mm
  const auto m = disturbed(a, b, 0.005);
  EXPECT_TRUE(m[0]);
  EXPECT_FALSE(m[1]);
  // One sphere of 10 mm in a 0.1 m long section at solid fraction 0.5.
  const double v = 4.0 / 3.0 * 3.14159265358979323846 * 0.005 * 0.005 * 0.005;
  EXPECT_NEAR(disturbed_area(a, m, 0.15, 0.25, 0.5), v / (0.1 * 0.5), 1e-15);
}

TEST(Measure, SurfaceChangeSeesAFurrow) {
  Snapshot a, b;
  for (int i = 0; i < 10; ++i) {
    a.positions.push_back({-0.045 + 0.01 * i, 0.005, 0.1});
    a.radii.push_back(0.005);
  }
  b = a;
  b.positions[4].z -= 0.03;  // x = -0.005: a 30 mm deep furrow in one column
  const Profile p = surface_change(a, b, -0.05, 0.05, 0.0, 0.01, 0.01);
  ASSERT_EQ(p.x_m.size(), 10u);
  EXPECT_NEAR(p.dz_m[4], -0.03, 1e-12);
  EXPECT_NEAR(p.dz_m[3], 0.0, 1e-12);
}

// A heap ahead of the tool: one layer of 10 mm grains over x in [-0.03, 0.03] and y in
// [0, 0.05]; ahead of y_front = 0.01 a second grain rides on the first in the cells of the
// first two bins, on half of the x cells in the third, none further.
TEST(Measure, SurfaceRiseAheadOfTheTool) {
  Snapshot a;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 5; ++j) {
      a.positions.push_back({-0.025 + 0.01 * i, 0.005 + 0.01 * j, 0.1});
      a.radii.push_back(0.005);
    }
  Snapshot b = a;
  auto heap = [&b](double x, double y) {
    b.positions.push_back({x, y, 0.11});
    b.radii.push_back(0.005);
  };
  for (int i = 0; i < 6; ++i) {
    heap(-0.025 + 0.01 * i, 0.015);  // bin 0: y in [0.01, 0.02]
    heap(-0.025 + 0.01 * i, 0.025);  // bin 1
    if (i % 2 == 0) heap(-0.025 + 0.01 * i, 0.035);  // bin 2: half the cells
  }
  const std::vector<double> rise = surface_rise_ahead(a, b, -0.03, 0.03, 0.01, 0.01, 4);
  ASSERT_EQ(rise.size(), 4u);
  EXPECT_NEAR(rise[0], 0.01, 1e-12);
  EXPECT_NEAR(rise[1], 0.01, 1e-12);
  EXPECT_NEAR(rise[2], 0.005, 1e-12);
  EXPECT_NEAR(rise[3], 0.0, 1e-12);
}

}  // namespace
}  // namespace furrow::scenarios
