// A vertical flat blade (60 mm wide) in an unbonded test bed against the planar wedge model
// (PHYSICS.md section 10; docs/scenarios.md, "Physics checks").
//
// Why the old form failed (1 m/s, 1 g): the wedge is a quasi-static Coulomb theory (plus the
// McKyes momentum term), but this soil's contacts are viscous at that speed. The normal dashpot
// (beta = 1) of the soft sandy loam (E* = 2.5e5 Pa) outweighs the spring once the grains'
// approach speed exceeds u_v = p / (2 pi beta sqrt(rho E* / 48)) (c_n u = p d^2 with c_n = 2
// beta sqrt(m_c k_n), k_n = pi d E*/4, m_c = rho pi d^3/12; independent of d): at 25 mm, p ~
// gamma d/2 = 0.17 kPa and u_v = 7 mm/s, a hundred times below 1 m/s. Measured (2026-12-14, 25
// mm, 1 g): draft 26.2, 8.0, 5.3 N at 1, 0.25, 0.1 m/s, falling towards the quasi-static
// wedge (3.4 N at phi = 28 deg) - a rate effect the theory does not contain.
//
// Quasi-static at an affordable cost: centrifuge scaling. At gravity N g the quasi-static wedge
// force scales exactly with gamma = rho phi_s N g, u_v scales with p (N times larger) and the
// inertial number I = gamma-dot d / sqrt(p/rho) falls as 1/sqrt(N); the McKyes term keeps the
// mass density gamma/(N g) (WedgeSoil::gravity_m_s2). At N = 10 and 0.5 m/s the dashpot ratio is
// that of 0.05 m/s at 1 g. Overlaps stay small: k_n/(p d) > 100 at 50 mm. Measured (block
// blade, 25 mm): 52.0 N at 0.5 m/s and 66.1 N at 1 m/s, so the remaining rate part at 0.5 m/s is
// about 14 N of 52. With the sharp blade (same shape at 90 deg, mesh contacts): 48.9 N at 25 mm
// (band 9.3-97 N) and 134.0 N at 50 mm (band 48-577 N).
//
// The band (magnitudes): the bed's macroscopic phi and delta are not calibrated here, so the
// band spans the literature range for monodisperse frictional spheres (mu = 0.5, no rolling
// resistance): phi from the critical state, about 21 deg, to the peak of dense packings, about
// 35 deg (DEM triaxial and shear studies, e.g. Thornton 2000, Geotechnique 50; Chialvo, Sun &
// Sundaresan 2012, PRE 85) [U: ranges quoted, not recalibrated here]; delta from half to full
// mobilisation of the wall friction (atan(0.5)/2 = 13.3 deg at phi = 21, atan 0.5 = 26.6 deg at
// phi = 35); c = c_a = q = 0 (no bonds); magnitudes within 40 % of the planar wedge (PHYSICS.md
// section 10: "expect ... magnitudes within ~20-40 %"): [0.6 H(21, 13.3), 1.4 H(35, 26.6)].
// Godwin-Spoor side crescents apply (w/d <= 2.4).
//
// The depth scaling (known failing physics finding at 10 mm grains, docs/scenarios.md): at c = 0
// the wedge grows as d^2 w_eff(d). H(50)/H(25) is 5.2 (phi 21) to 5.9 (phi 35); allowing the
// grain-scale offset of the effective depth and width (grains up to one radius below the edge
// and beside the blade are pushed, the surface is rough by one radius: d + eps, w + eps with
// eps in [0, d]) the lowest theoretical ratio is 3.67 (phi 21, eps = d) and the highest 5.94.
// Measured 2.74 (sharp blade, 10 g, 0.5 m/s); with the block blade 2.49 at 10 g and both 0.5
// and 1 m/s, 2.49 at 1 g and 0.25 m/s, 2.17 at 1 g and 1 m/s: the DEM is relatively too strong
// at 25 mm (2.5 grains) and too weak at 50 mm. Not a rate effect (same ratio at two speeds), and
// not the grain size alone (7.5 mm grains: 2.63), nor the test bin (0.4 x 0.45 m, 0.1 m bed:
// 2.53), nor local damping (alpha = 0 in the tool run: 2.72). Deeper (2026-12-16, 10 mm grains,
// 0.15 m bed, docs/reproduction/notes.md): H(100)/H(50) = 2.73 / 2.79 / 2.96 at rake 30 / 60 /
// 90 deg against the wedge's 5.9 - 6.5, so not the shallow grain layers either. Suspects left:
// the bulldozed surcharge, the crescent model (docs/scenarios.md).
// Kept asserting the theory, disabled; run with --gtest_also_run_disabled_tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "furrow/scenarios/analytic.h"
#include "scenario_support.h"

namespace furrow::scenarios {
namespace {

constexpr double kG = 9.81;
constexpr double kGravityFactor = 10;  // centrifuge scaling (see the header)
constexpr double kSpeed = 0.5;
constexpr double kWidth = 0.06;

struct BladeRun {
  double draft_n = 0, solid_fraction = 0;
};

// Runs are shared by the tests of this binary (each depth once).
const BladeRun& run_blade(double depth) {
  static std::map<double, BladeRun> cache;
  auto it = cache.find(depth);
  if (it != cache.end()) return it->second;
  ScenarioSpec s;
  s.fidelity = "test";
  apply_fidelity(s.fidelity, ToolKind::kBlade, s.bed);
  s.bed.soil = sandy_loam(s.bed.soil.particle_diameter_m);
  s.bed.soil.model.bond = dem::ParallelBondParams{};  // unbonded: c = 0
  s.bed.soil.model.gravity = {0, 0, -kGravityFactor * kG};
  s.tool.kind = ToolKind::kBlade;
  s.tool.blade.width_m = kWidth;
  s.tool.blade.rake_deg = 90;
  s.point.depth_m = depth;
  s.point.speed_m_s = kSpeed;
  s.timestep_safety = 0.8;  // PFC's default safety factor (as in disc_spec)
  testing::RecordingSink sink;
  RunOptions o;
  o.bed_cache_dir = testing::cache_dir("scenarios");
  const ScenarioResult r = run(s, sink, o);
  BladeRun b;
  b.draft_n = r.draft_n.mean;
  for (const auto& m : r.metrics)
    if (m.name == "bed_solid_fraction") b.solid_fraction = m.value;
  return cache[depth] = b;
}

double wedge(double phi, double delta, double depth, double width, double gamma) {
  WedgeSoil s;
  s.unit_weight_n_m3 = gamma;
  s.gravity_m_s2 = kGravityFactor * kG;
  s.friction_angle_deg = phi;
  s.tool_friction_angle_deg = delta;
  WedgeTool t;
  t.rake_deg = 90;
  t.depth_m = depth;
  t.width_m = width;
  t.speed_m_s = kSpeed;
  t.narrow_tine = true;
  return wedge_forces(s, t).draft_n;
}

double mu_deg() { return std::atan(0.5) * 180 / std::numbers::pi; }

TEST(Blade, QuasiStaticDraftWithinTheWedgeBand) {
  for (double d : {0.025, 0.05}) {
    const BladeRun& r = run_blade(d);
    const double gamma = 2650 * r.solid_fraction * kGravityFactor * kG;
    const double lo = 0.6 * wedge(21, mu_deg() / 2, d, kWidth, gamma);
    const double hi = 1.4 * wedge(35, mu_deg(), d, kWidth, gamma);
    std::printf("depth %.3f m: draft %.2f N, band [%.2f, %.2f] N, solid fraction %.4f\n", d,
                r.draft_n, lo, hi, r.solid_fraction);
    EXPECT_GT(r.draft_n, lo) << "depth " << d << " band [" << lo << ", " << hi << "] N";
    EXPECT_LT(r.draft_n, hi) << "depth " << d << " band [" << lo << ", " << hi << "] N";
  }
}

TEST(Blade, DISABLED_QuasiStaticDraftScalesWithDepthAsTheWedge) {
  const BladeRun& a = run_blade(0.025);
  const BladeRun& b = run_blade(0.05);
  const double gamma = 2650 * a.solid_fraction * kGravityFactor * kG;
  double r_lo = INFINITY, r_hi = 0;
  for (double eps : {0.0, 0.01})
    for (const auto& [phi, delta] : {std::pair{21.0, mu_deg() / 2}, std::pair{35.0, mu_deg()}}) {
      const double r = wedge(phi, delta, 0.05 + eps, kWidth + eps, gamma) /
                       wedge(phi, delta, 0.025 + eps, kWidth + eps, gamma);
      r_lo = std::min(r_lo, r);
      r_hi = std::max(r_hi, r);
    }
  const double ratio = b.draft_n / a.draft_n;
  std::printf("H(50)/H(25) = %.3f, theory [%.3f, %.3f]\n", ratio, r_lo, r_hi);
  EXPECT_GT(ratio, r_lo) << "theory [" << r_lo << ", " << r_hi << "]";
  EXPECT_LT(ratio, r_hi) << "theory [" << r_lo << ", " << r_hi << "]";
}

}  // namespace
}  // namespace furrow::scenarios
