// The disc at the test fidelity (10 mm spheres, 0.24 x 0.30 m bin): physics checks, not fits.
// "Significantly" below means by more than 3 standard errors (block averages), so a check
// fails only when the DEM noise cannot explain the result.
#include <gtest/gtest.h>

#include <cmath>

#include "scenario_support.h"

namespace furrow::scenarios {
namespace {

using testing::RecordingSink;

ScenarioResult run_disc(double gang, double depth, RecordingSink& sink) {
  ScenarioSpec s = testing::disc_spec(gang, depth);
  RunOptions o;
  o.bed_cache_dir = testing::cache_dir("scenarios");
  return run(s, sink, o);
}

// Whether (u, z) lies inside the closed outline given as unordered segments u0, z0, u1, z1, ...
// (crossings of a ray towards +u: odd means inside).
bool inside_outline(const std::vector<float>& seg, double u, double z) {
  int crossings = 0;
  for (std::size_t k = 0; k + 3 < seg.size(); k += 4) {
    const double u0 = seg[k], z0 = seg[k + 1], u1 = seg[k + 2], z1 = seg[k + 3];
    if ((z0 > z) == (z1 > z)) continue;
    if (u0 + (z - z0) / (z1 - z0) * (u1 - u0) > u) ++crossings;
  }
  return crossings % 2 == 1;
}

double combined_se(const Stat& a, const Stat& b) {
  return std::sqrt(a.standard_error * a.standard_error + b.standard_error * b.standard_error);
}

TEST(Disc, GangAngleTurnsTheLateralForce) {
  RecordingSink s0, s30;
  const ScenarioResult r0 = run_disc(0, 0.0375, s0);
  const ScenarioResult r30 = run_disc(30, 0.0375, s30);
  // Draft resists travel at both angles.
  EXPECT_GT(r0.draft_n.mean - 3 * r0.draft_n.standard_error, 0) << r0.draft_n.mean;
  EXPECT_GT(r30.draft_n.mean - 3 * r30.draft_n.standard_error, 0) << r30.draft_n.mean;
  // At 30 deg the soil thrown to +x pushes the disc to -x: lateral significantly > 0. At 0 deg
  // only the bevel on the back (-x) face meets the soil, pushing the disc to +x (lateral <= 0;
  // the study: -6.43 N at 0 deg, 101.64 N at 30 deg). At the test fidelity the 0 deg value is
  // within noise of zero (two beds gave -8.0 +- 1.8 N and +0.6 +- 1.0 N), so the check is that
  // it is not significantly positive, and that the lateral force rises significantly.
  EXPECT_GT(r30.lateral_n.mean - 3 * r30.lateral_n.standard_error, 0) << r30.lateral_n.mean;
  EXPECT_LT(r0.lateral_n.mean - 3 * r0.lateral_n.standard_error, 0)
      << r0.lateral_n.mean << " +- " << r0.lateral_n.standard_error;
  EXPECT_GT(r30.lateral_n.mean - r0.lateral_n.mean, 3 * combined_se(r0.lateral_n, r30.lateral_n));
  EXPECT_GT(r30.draft_n.mean - r0.draft_n.mean, 3 * combined_se(r0.draft_n, r30.draft_n));
  // The throw goes to the +x side at 30 deg.
  ASSERT_TRUE(r30.throw_right_m && r30.throw_left_m);
  EXPECT_GT(*r30.throw_right_m, *r30.throw_left_m);
  // Bookkeeping: fidelity recorded, history in step order, progress complete, same bed.
  EXPECT_EQ(r30.fidelity, "test");
  EXPECT_EQ(r0.bed_hash, r30.bed_hash);
  EXPECT_TRUE(r30.bed_from_cache);
  ASSERT_GT(s30.history.size(), 100u);
  for (std::size_t i = 1; i < s30.history.size(); ++i)
    ASSERT_GT(s30.history[i].step, s30.history[i - 1].step);
  EXPECT_DOUBLE_EQ(s30.last_progress, 1.0);
  // Imposed spin v / R.
  EXPECT_NEAR(s30.history.back().spin_rad_s, 2.22 / 0.1525, 1e-9);
  // The running section (the study's figure 34): the slab along the furrow line holds the
  // disc's outline, whose lowest point is the tool's reference point at working depth (to the
  // 72-gon's chord error, 0.15 mm, and the float storage), and no particle centre lies inside
  // the disc: a centre inside would mean an overlap deeper than a radius (the disc is 7.5 mm
  // thick, under one 10 mm grain).
  const ParticleSection& run = r30.running_section;
  ASSERT_FALSE(run.u_m.empty());
  ASSERT_FALSE(run.tool_segments_m.empty());
  double lowest_z = INFINITY, lowest_u = 0;
  for (std::size_t k = 0; k + 1 < run.tool_segments_m.size(); k += 2)
    if (run.tool_segments_m[k + 1] < lowest_z) {
      lowest_z = run.tool_segments_m[k + 1];
      lowest_u = run.tool_segments_m[k];
    }
  EXPECT_NEAR(lowest_z, run.tool_tip_z_m, 3e-4);
  EXPECT_NEAR(lowest_u, run.tool_y_m, 0.01);  // the lowest point moves with the tool
  EXPECT_NEAR(run.tool_tip_z_m, r30.surface_z_m - 0.0375, 1e-12);
  int inside = 0;
  for (std::size_t i = 0; i < run.u_m.size(); ++i)
    inside += inside_outline(run.tool_segments_m, run.u_m[i], run.z_m[i]) ? 1 : 0;
  EXPECT_EQ(inside, 0) << "of " << run.u_m.size() << " particles in the slab";
  // The after section (figure 32) lies across the furrow, mid-way along the throw stations.
  const ParticleSection& after = r30.after_section;
  ASSERT_FALSE(after.u_m.empty());
  EXPECT_EQ(after.plane_axis, 1);
  EXPECT_NEAR(after.plane_m, (r30.profile_y_lo_m + r30.profile_y_hi_m) / 2, 0.01);
}

TEST(Disc, AllForcesRiseWithDepth) {
  RecordingSink a, b;
  const ScenarioResult shallow = run_disc(10, 0.0125, a);
  const ScenarioResult deep = run_disc(10, 0.05, b);
  EXPECT_GT(deep.draft_n.mean - shallow.draft_n.mean,
            3 * combined_se(deep.draft_n, shallow.draft_n));
  EXPECT_GT(std::abs(deep.vertical_n.mean) - std::abs(shallow.vertical_n.mean),
            3 * combined_se(deep.vertical_n, shallow.vertical_n));
  EXPECT_GT(deep.lateral_n.mean - shallow.lateral_n.mean,
            3 * combined_se(deep.lateral_n, shallow.lateral_n));
}

TEST(Disc, CancellationStopsTheRun) {
  RecordingSink s;
  s.cancel_after_samples = 50;
  EXPECT_THROW(run_disc(10, 0.0375, s), Cancelled);
}

TEST(Disc, BadSpecNamesTheField) {
  RecordingSink s;
  ScenarioSpec spec = testing::disc_spec(10, 0.0375);
  spec.point.gang_angle_deg = 80;
  try {
    run(spec, s, RunOptions{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gang_angle_deg"), std::string::npos);
  }
}

}  // namespace
}  // namespace furrow::scenarios
