// Chung & Ooi (2011) benchmark tests 1-8 for the linear contact model (PHYSICS.md 1, 9).
// The linear model's closed forms: w0 = sqrt(kn/m*), t_c = pi/(w0 sqrt(1-b^2)),
// delta_max = v/w0 (undamped), e = exp(-pi b/sqrt(1-b^2)); rigid-body limits of oblique and
// spinning impacts for contacts that slide throughout.
// Timestep: fixed at t_c/2000 so that w0 dt = 1.6e-3. Contact start and end are resolved to one
// step (duration error <= 2 dt), the leapfrog energy error is O((w0 dt)^2), and the first and
// last steps of a contact are partial (error O(w0 dt) in impulse-derived quantities): the
// tolerances below are those bounds with a factor 2-3 margin.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "furrow/dem/simulation.h"

using namespace furrow::dem;

namespace {

constexpr double kPi = std::numbers::pi;

double beta_for(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(kPi * kPi + l * l);
}

ModelParams elastic(double emod, double beta = 0, double mu = 0) {
  ModelParams p;
  p.gravity = {0, 0, 0};
  p.ball_ball.effective_modulus_pa = emod;
  p.ball_ball.normal_damping_ratio = beta;
  p.ball_ball.friction = mu;
  p.ball_wall = p.ball_ball;
  p.track_energy = false;
  return p;
}

struct Impact {
  double duration = 0, max_overlap = 0, max_force = 0;
};

// Steps until the pair separates; returns measured duration and maximum overlap.
Impact run_pair(Simulation& s, double dt, std::size_t max_steps) {
  Impact r;
  bool touching = false, done = false;
  double t0 = 0;
  for (std::size_t k = 0; k < max_steps && !done; ++k) {
    s.step();
    const std::size_t a = s.index_of(0), b = s.index_of(1);
    const double gap = norm(s.position(b) - s.position(a)) - s.radius(a) - s.radius(b);
    if (gap < 0) {
      if (!touching) t0 = s.time() - dt;
      touching = true;
      r.max_overlap = std::max(r.max_overlap, -gap);
    } else if (touching) {
      r.duration = s.time() - dt - t0;
      done = true;
    }
  }
  return r;
}

}  // namespace

// Test 1: two identical spheres, R = 10 mm, +-10 m/s, elastic (glass E* = 48 GPa).
TEST(ChungOoi, T1NormalImpactTwoSpheres) {
  const double R = 0.01, rho = 2800, v = 10, E = 48e9;
  const double m = rho * 4.0 / 3 * kPi * R * R * R, ms = m / 2;
  const double kn = kPi * R * E / 2, w0 = std::sqrt(kn / ms);
  const double tc = kPi / w0, dmax = 2 * v / w0;
  ModelParams p = elastic(E);
  p.fixed_timestep_s = tc / 2000;
  Simulation s(p);
  s.add_particle({-R - 1e-5, 0, 0}, R, rho, {v, 0, 0});
  s.add_particle({R + 1e-5, 0, 0}, R, rho, {-v, 0, 0});
  const Impact r = run_pair(s, p.fixed_timestep_s, 10000);
  EXPECT_NEAR(r.duration, tc, 2 * p.fixed_timestep_s);
  EXPECT_NEAR(r.max_overlap, dmax, 2 * w0 * p.fixed_timestep_s * dmax);
  // elastic: velocities reversed (energy error O((w0 dt)^2), entry/exit O(w0 dt))
  EXPECT_NEAR(s.velocity(s.index_of(0)).x, -v, 3 * w0 * p.fixed_timestep_s * v);
  EXPECT_NEAR(s.velocity(s.index_of(1)).x, v, 3 * w0 * p.fixed_timestep_s * v);
}

// Test 2: sphere on a rigid plane, R = 0.1 m, 0.2 m/s (Al alloy E* = 70 GPa); kn = pi R E*.
TEST(ChungOoi, T2NormalImpactPlane) {
  const double R = 0.1, rho = 2700, v = 0.2, E = 70e9;
  const double m = rho * 4.0 / 3 * kPi * R * R * R;
  const double kn = kPi * R * E, w0 = std::sqrt(kn / m);
  const double tc = kPi / w0, dmax = v / w0;
  ModelParams p = elastic(E);
  p.fixed_timestep_s = tc / 2000;
  Simulation s(p);
  s.add_particle({0, 0, R + 1e-7}, R, rho, {0, 0, -v});
  s.add_wall(make_plane({0, 0, 1}), {}, {}, p.ball_wall);
  double t0 = -1, t1 = -1, maxd = 0;
  for (int k = 0; k < 20000 && t1 < 0; ++k) {
    s.step();
    const double gap = s.position(0).z - R;
    if (gap < 0 && t0 < 0) t0 = s.time() - p.fixed_timestep_s;
    if (gap < 0) maxd = std::max(maxd, -gap);
    if (gap >= 0 && t0 >= 0) t1 = s.time() - p.fixed_timestep_s;
  }
  EXPECT_NEAR(t1 - t0, tc, 2 * p.fixed_timestep_s);
  EXPECT_NEAR(maxd, dmax, 2 * w0 * p.fixed_timestep_s * dmax);
  EXPECT_NEAR(s.velocity(0).z, v, 3 * w0 * p.fixed_timestep_s * v);
}

// Test 3: restitution from the damping ratio, sphere-plane, R = 2.5 mm, 3.9 m/s (Al oxide).
TEST(ChungOoi, T3RestitutionFromDampingRatio) {
  const double R = 0.0025, rho = 4000, v = 3.9, E = 380e9;
  const double m = rho * 4.0 / 3 * kPi * R * R * R;
  const double w0 = std::sqrt(kPi * R * E / m);
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9, 1.0}) {
    const double b = e < 1 ? beta_for(e) : 0.0;
    ModelParams p = elastic(E, b);
    const double tc = kPi / (w0 * std::sqrt(1 - b * b));
    p.fixed_timestep_s = tc / 2000;
    Simulation s(p);
    s.add_particle({0, 0, R + 1e-7}, R, rho, {0, 0, -v});
    s.add_wall(make_plane({0, 0, 1}), {}, {}, p.ball_wall);
    s.step(4000);
    // The dashpot force jumps to c_n v at first touch: its impulse over the partial first
    // step is O(b w0 dt) of the incoming momentum; with the spring's O(w0 dt): 3 w0 dt.
    EXPECT_NEAR(s.velocity(0).z / v, e, 3 * w0 * p.fixed_timestep_s) << "e = " << e;
  }
}

// Tests 4 and 5: oblique impacts on a plane in the gross-sliding regime (tan theta > 3.5 mu (1+e)):
// v_t' = v_t - mu (1+e) v_n, w R = 2.5 mu (1+e) v_n. The friction impulse is mu times the
// spring's normal impulse, which equals m (1+e) v_n because the dashpot impulse -c_n (gap change)
// is zero over a whole contact.
void oblique(double E, double rho, double R, double mu, double e, double vn, double vt) {
  const double b = beta_for(e);
  const double m = rho * 4.0 / 3 * kPi * R * R * R;
  const double w0 = std::sqrt(kPi * R * E / m);
  ModelParams p = elastic(E, b, mu);
  p.ball_wall.shear_damping_ratio = 0;
  p.fixed_timestep_s = kPi / w0 / 2000;
  Simulation s(p);
  s.add_particle({0, 0, R + 1e-7}, R, rho, {vt, 0, -vn});
  s.add_wall(make_plane({0, 0, 1}), {}, {}, p.ball_wall);
  s.step(4000);
  const double e_meas = s.velocity(0).z / vn;
  EXPECT_NEAR(e_meas, e, 3 * w0 * p.fixed_timestep_s);
  const double jt = mu * (1 + e_meas) * vn;  // per unit mass
  const double tol = 3 * w0 * p.fixed_timestep_s * jt;
  EXPECT_NEAR(s.velocity(0).x, vt - jt, tol);
  // spin about +y: friction along -x at the bottom point gives w_y = -2.5 jt / R
  EXPECT_NEAR(s.spin(0).y * R, 2.5 * jt, 2.5 * tol);
}

TEST(ChungOoi, T4ObliqueAluminaSliding) {
  // mu = 0.092, e = 0.98: threshold 32.5 deg; 60 and 80 deg slide throughout.
  for (double deg : {60.0, 80.0}) {
    const double th = deg * kPi / 180, v = 3.9;
    oblique(380e9, 4000, 0.0025, 0.092, 0.98, v * std::cos(th), v * std::sin(th));
  }
}

TEST(ChungOoi, T5ObliqueSteelPolyethyleneSliding) {
  // v_n = 5 m/s, mu = 0.3, threshold tan theta = 3.5 mu (1+e); take v_t at 2x and 4x it.
  for (double E : {208e9, 1e9}) {
    const double e = 0.9, th = 3.5 * 0.3 * (1 + e);
    for (double f : {2.0, 4.0}) oblique(E, E > 1e10 ? 7850 : 1400, 0.0025, 0.3, e, 5.0, 5.0 * th * f);
  }
}

// Test 6: spinning sphere on a plane, v_n = 0.2 m/s, R = 0.1 m, mu = 0.4, e = 0.5; sliding
// throughout when w0 R > 3.5 mu (1+e) v_n: v_t' = mu (1+e) v_n, w' = w0 - 2.5 mu (1+e) v_n / R.
TEST(ChungOoi, T6SpinningSpherePlane) {
  for (double E : {70e9, 2.5e9}) {
    const double R = 0.1, rho = E > 1e10 ? 2700 : 1000, vn = 0.2, mu = 0.4, e = 0.5;
    const double m = rho * 4.0 / 3 * kPi * R * R * R;
    const double w0r = std::sqrt(kPi * R * E / m);
    for (double spin : {10.0, 21.0}) {  // w R = 1, 2.1 m/s > 0.42 m/s
      ModelParams p = elastic(E, beta_for(e), mu);
      p.fixed_timestep_s = kPi / w0r / 2000;
      Simulation s(p);
      s.add_particle({0, 0, R + 1e-7}, R, rho, {0, 0, -vn});
      s.set_spin(0, {0, spin, 0});
      s.add_wall(make_plane({0, 0, 1}), {}, {}, p.ball_wall);
      s.step(4000);
      const double e_meas = s.velocity(0).z / vn;
      const double jt = mu * (1 + e_meas) * vn, tol = 3 * w0r * p.fixed_timestep_s * jt;
      EXPECT_NEAR(e_meas, e, 3 * w0r * p.fixed_timestep_s);
      EXPECT_NEAR(s.velocity(0).x, jt, tol);
      EXPECT_NEAR(s.spin(0).y, spin - 2.5 * jt / R, 2.5 * tol / R);
    }
  }
}

// Tests 7 and 8: two spheres, v_n = 0.2 m/s, sphere 1 spinning about z, sliding throughout:
// J_n = m* (1+e) v_n, J_t = mu J_n along +y on sphere 2, -y on sphere 1; spins change by
// -R_k J_t / I_k about z on both (PHYSICS.md section 9, general rigid-body check).
void two_sphere_spin(double R1, double R2, double rho1, double rho2) {
  const double E = 70e9, vn = 0.2, mu = 0.4, e = 0.5;
  const double m1 = rho1 * 4.0 / 3 * kPi * R1 * R1 * R1, m2 = rho2 * 4.0 / 3 * kPi * R2 * R2 * R2;
  const double ms = m1 * m2 / (m1 + m2), I1 = 0.4 * m1 * R1 * R1, I2 = 0.4 * m2 * R2 * R2;
  const double rmin = std::min(R1, R2), kn = kPi * rmin * rmin * E / (R1 + R2);
  const double w0 = std::sqrt(kn / ms);
  const double jn_est = ms * (1 + e) * vn;
  // slip stops if the initial slip speed <= mu J_n (1/m1 + 1/m2 + R1^2/I1 + R2^2/I2): take 3x
  const double slip = 3 * mu * jn_est * (1 / m1 + 1 / m2 + R1 * R1 / I1 + R2 * R2 / I2);
  const double spin = slip / R1;
  ModelParams p = elastic(E, beta_for(e), mu);
  p.fixed_timestep_s = kPi / w0 / 2000;
  Simulation s(p);
  s.add_particle({-R1 - 1e-7, 0, 0}, R1, rho1, {vn, 0, 0});
  s.add_particle({R2, 0, 0}, R2, rho2, {0, 0, 0});
  s.set_spin(0, {0, 0, spin});
  s.step(4000);
  const std::size_t a = s.index_of(0), b = s.index_of(1);
  const double jn = m2 * s.velocity(b).x;  // measured normal impulse
  const double jt = mu * jn, h = w0 * p.fixed_timestep_s;
  EXPECT_NEAR(jn, jn_est, 3 * h * jn_est);
  EXPECT_NEAR(s.velocity(b).y, jt / m2, 3 * h * jt / m2);
  EXPECT_NEAR(s.velocity(a).y, -jt / m1, 3 * h * jt / m1);
  EXPECT_NEAR(s.spin(a).z, spin - R1 * jt / I1, 3 * h * R1 * jt / I1);
  EXPECT_NEAR(s.spin(b).z, -R2 * jt / I2, 3 * h * R2 * jt / I2);
}

TEST(ChungOoi, T7TwoIdenticalSpheresSpinning) { two_sphere_spin(0.1, 0.1, 2700, 2700); }
TEST(ChungOoi, T8UnequalSpheresSpinning) { two_sphere_spin(0.02, 0.1, 2700, 2700 * 1e3); }
