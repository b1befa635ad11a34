// The planar wedge against the sanity values of PHYSICS.md section 10 (phi = 35, delta = 20,
// c = c_a = q = 0): beta* and N_gamma sin(alpha + delta). The reference values are quoted to
// 3 significant figures (beta to 0.1 deg), so the tolerance is half a unit of the last digit
// plus the 0.01 deg beta search resolution.
#include "furrow/scenarios/analytic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace furrow::scenarios {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

struct Sanity {
  double alpha, beta, ng_sin;
};

TEST(Analytic, SanityValuesPhi35Delta20) {
  const Sanity cases[] = {
      {30, 35.6, 1.31}, {45, 32.8, 1.46}, {60, 28.1, 1.79}, {75, 22.4, 2.44}, {90, 16.2, 3.91}};
  for (const Sanity& c : cases) {
    WedgeSoil s;
    s.unit_weight_n_m3 = 1;
    s.friction_angle_deg = 35;
    s.tool_friction_angle_deg = 20;
    WedgeTool t;
    t.rake_deg = c.alpha;
    t.depth_m = 1;
    t.width_m = 1;
    const WedgeForces f = wedge_forces(s, t);
    EXPECT_NEAR(f.factors.beta_deg, c.beta, 0.06) << "alpha " << c.alpha;
    EXPECT_NEAR(f.factors.n_gamma * std::sin((c.alpha + 20) * kDeg), c.ng_sin, 0.0051)
        << "alpha " << c.alpha;
    // With unit gamma, d, w the horizontal force is N_gamma sin(alpha + delta) exactly.
    EXPECT_NEAR(f.draft_n, f.factors.n_gamma * std::sin((c.alpha + 20) * kDeg), 1e-12);
  }
}

// Coulomb's passive coefficient for a vertical wall with wall friction d and horizontal
// backfill: K_p = cos^2 phi / (cos d [1 - sqrt(sin(phi+d) sin phi / cos d)]^2).
double coulomb_kp(double phi, double d) {
  const double root = std::sqrt(std::sin(phi + d) * std::sin(phi) / std::cos(d));
  return std::pow(std::cos(phi), 2) / (std::cos(d) * std::pow(1 - root, 2));
}

TEST(Analytic, VerticalBladeEqualsCoulombPassive) {
  // alpha = 90: N_gamma = K_p/2 with Coulomb's K_p.
  const double kp = coulomb_kp(35 * kDeg, 20 * kDeg);
  WedgeSoil s;
  s.unit_weight_n_m3 = 1;
  WedgeTool t;
  t.depth_m = 1;
  t.width_m = 1;
  const WedgeForces f = wedge_forces(s, t);
  // Coulomb: P = gamma H^2 K_p / 2, inclined at delta, i.e. N_gamma = K_p / 2 (the minimum over
  // planar wedges is the same mechanism, so only the beta search resolution is left).
  EXPECT_NEAR(f.factors.n_gamma, kp / 2, 1e-4 * kp);
}

TEST(Analytic, UniformHeapIsCoulombPassiveUnderSurcharge) {
  // A heap of uniform height h over the whole wedge is a surcharge q = gamma h; at alpha = 90
  // N_q = 2 N_gamma, so P = (gamma d^2 / 2 + q d) K_p, Coulomb's passive force under a uniform
  // surcharge (same failure plane: both terms share the factor).
  const double kp = coulomb_kp(35 * kDeg, 20 * kDeg);
  WedgeSoil s;
  s.unit_weight_n_m3 = 15e3;
  WedgeTool t;
  t.depth_m = 0.05;
  t.width_m = 0.06;
  const double h = 0.02;
  const std::vector<double> heap(40, h);  // 40 bins of 5 mm: 0.2 m, past the wedge's 0.17 m
  const WedgeForces f = wedge_forces_with_heap(s, t, heap, 0.005);
  EXPECT_NEAR(f.surcharge_pa, s.unit_weight_n_m3 * h, 1e-9);
  const double p = (s.unit_weight_n_m3 * t.depth_m * t.depth_m / 2 + f.surcharge_pa * t.depth_m) *
                   kp * t.width_m;
  EXPECT_NEAR(f.p_n, p, 1e-4 * p);
  // No heap: the plain wedge; a heap that ends at the tool's front bin only counts its share
  // of the wedge's surface length d cot beta.
  EXPECT_NEAR(wedge_forces_with_heap(s, t, {}, 0.005).p_n, wedge_forces(s, t).p_n, 1e-12);
  const WedgeForces one_bin = wedge_forces_with_heap(s, t, {h}, 0.005);
  const double length = t.depth_m / std::tan(one_bin.factors.beta_deg * kDeg);
  EXPECT_NEAR(one_bin.surcharge_pa, s.unit_weight_n_m3 * h * 0.005 / length, 1e-6);
}

TEST(Analytic, DepthScaling) {
  // c = 0: H proportional to d^2 (exact); with cohesion only: H proportional to d.
  WedgeSoil s;
  WedgeTool t;
  t.rake_deg = 60;
  t.depth_m = 0.05;
  const double h1 = wedge_forces(s, t).draft_n;
  t.depth_m = 0.1;
  const double h2 = wedge_forces(s, t).draft_n;
  EXPECT_NEAR(h2 / h1, 4.0, 1e-9);
  WedgeSoil c;
  c.unit_weight_n_m3 = 0;
  c.cohesion_pa = 1e4;
  const double c2 = wedge_forces(c, t).draft_n;
  t.depth_m = 0.05;
  const double c1 = wedge_forces(c, t).draft_n;
  EXPECT_NEAR(c2 / c1, 2.0, 1e-9);
}

TEST(Analytic, NarrowTineWidensAndRakeRaisesDraft) {
  WedgeSoil s;
  WedgeTool t;
  t.width_m = 0.0254;
  t.depth_m = 0.038;
  const double plain = wedge_forces(s, t).draft_n;
  t.narrow_tine = true;
  EXPECT_GT(wedge_forces(s, t).draft_n, plain);
  t.narrow_tine = false;
  t.rake_deg = 45;
  EXPECT_LT(wedge_forces(s, t).draft_n, plain);
}

// The McKyes inertia term is rho v^2 with rho = gamma / g: scaling gamma and g together by N (a
// centrifuge) scales P exactly by N at v = 0 and keeps the momentum term rho v^2 d w N_acc
// unchanged, i.e. P(N gamma, N g, v) = N P(gamma, g, v / sqrt(N)) (the N_acc term then carries
// N rho (v^2 / N)); both sides minimise the same function of beta, so equal to rounding.
TEST(Analytic, InertiaUsesTheMassDensityAtAnyGravity) {
  WedgeSoil s;
  WedgeTool t;
  t.speed_m_s = 2.0;
  t.narrow_tine = true;
  const double one = wedge_forces(s, t).p_n;
  s.unit_weight_n_m3 *= 10;
  s.gravity_m_s2 *= 10;
  t.speed_m_s = 2.0 * std::sqrt(10.0);
  EXPECT_NEAR(wedge_forces(s, t).p_n / one, 10.0, 1e-9);
  s.gravity_m_s2 = 0;
  EXPECT_THROW(wedge_forces(s, t), std::invalid_argument);
}

TEST(Analytic, RejectsBadInput) {
  WedgeSoil s;
  WedgeTool t;
  t.depth_m = -1;
  EXPECT_THROW(wedge_forces(s, t), std::invalid_argument);
}

}  // namespace
}  // namespace furrow::scenarios
