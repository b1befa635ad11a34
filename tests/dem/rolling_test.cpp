// Rolling resistance, Ai et al. (2011) type C (PHYSICS.md section 3; worker/dem/src/contact/
// rolling.h), for a sphere on a wall. For a ball-wall contact the engine's rolling radius is the
// ball's radius (R_r = R, wall_contacts.cpp), so the limiting moment is M_max = mu_r R F_n with
// F_n the spring part of the normal force.
//
// Rolling without slip on a flat plane (x along the motion, spin w_y = v/R), friction force F
// on the ball at the contact point (lever arm R), rolling moment fully mobilised (-M_max):
//   m a = F,   I alpha = -F R - mu_r R F_n,   a = alpha R,   I = 2/5 m R^2,   F_n = m g
//   => a (I/R + m R) = -mu_r R m g  =>  a = -(5/7) mu_r g,  stopping distance v0^2 / (2|a|).
// At full mobilisation type C has no dashpot moment (f = 0), so the damping ratio eta_r does not
// change a.
// On an incline theta (gravity tilted), at rest: F = m g sin(theta), and the moment balance
// F R <= mu_r R m g cos(theta) holds iff tan(theta) <= mu_r; otherwise the sphere rolls with
// a = (5/7) g (sin(theta) - mu_r cos(theta)), with friction F = m g ((2/7) sin + (5/7) mu_r cos),
// so it needs Coulomb mu >= (2/7) tan(theta) + (5/7) mu_r = 0.11 here (0.5 used).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "furrow/dem/simulation.h"

using namespace furrow::dem;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kR = 0.005, kRho = 2650, kE = 1e7, kMuR = 0.1, kG = 9.81;

struct RollScene {
  ModelParams p;
  double m = 0, kn = 0;
};

RollScene make_scene(double theta) {
  RollScene s;
  s.p.gravity = {kG * std::sin(theta), 0, -kG * std::cos(theta)};
  s.p.ball_wall.effective_modulus_pa = kE;
  s.p.ball_wall.friction = 0.5;
  // Both dashpots damp the start-up transients of the springs (normal sag, and the shear spring
  // picking up the friction force: undamped, it leaves a slip oscillation of amplitude
  // (F/ks) w_s ~ 4e-5 m/s that would swamp a velocity-based deceleration).
  s.p.ball_wall.normal_damping_ratio = 0.5;
  s.p.ball_wall.shear_damping_ratio = 0.5;
  s.p.rolling.coefficient = kMuR;
  s.p.rolling.damping_ratio = 0.3;
  s.p.track_energy = false;
  s.m = kRho * 4.0 / 3 * kPi * kR * kR * kR;
  s.kn = kPi * kR * kE;  // ball-wall: A E / L = pi R^2 E / R
  return s;
}
}  // namespace

// Error budget (kn = pi R E = 1.57e5 N/m, ks = kn, k_r = 2.25 kn mu_r^2 R^2, m = 1.39e-3 kg;
// contact time t_c = pi sqrt(m/kn) = 3.0e-4 s, dt = 1.8e-5 s from the engine's estimate):
// - overlap delta = m g/kn = 8.7e-8 m: the friction lever is R - delta/2, not R: O(delta/R) =
//   1.7e-5 relative in a and in the no-slip check;
// - the rolling spring first loads to M_max over theta_max = m g/(2.25 kn mu_r R) = 7.7e-5 rad,
//   i.e. theta_max R = 3.9e-7 m of rolling, which at v0 = 0.2 m/s takes 2e-6 s: velocity bias
//   (5/7) mu_r g 2e-6 s ~ 1e-6 m/s, negligible; after the stop the spring rebounds by at most
//   theta_max R = 1.4e-5 of the 28.5 mm stopping distance;
// - the shear spring carries F = (5/7) mu_r m g: slip F/ks = 6e-9 m (2e-7 relative);
// - leapfrog integrates a constant deceleration exactly (dt/t_c enters only the transients).
// Sum about 3e-5: deceleration and stopping distance checked to 1e-4 relative. A wrong rolling
// radius (R/2, 2R) or a dashpot moment while fully mobilised would miss by >= 1e-2.
TEST(RollingResistance, FlatPlaneDecelerationAndStoppingDistance) {
  RollScene st = make_scene(0.0);
  Simulation s(st.p);
  const double v0 = 0.2;
  s.add_particle({0, 0, kR - st.m * kG / st.kn}, kR, kRho, {v0, 0, 0});
  s.set_spin(0, {0, v0 / kR, 0});
  s.add_wall(make_plane({0, 0, 1}), {}, {}, st.p.ball_wall);
  const double dt = s.timestep();
  const double t_c = kPi * std::sqrt(st.m / st.kn);
  ASSERT_LT(dt, 0.1 * t_c);
  const double a = 5.0 / 7 * kMuR * kG;
  const double t_stop = v0 / a;  // 0.285 s

  s.step(static_cast<std::size_t>(0.05 / dt));
  const double t1 = s.time(), v1 = s.velocity(0).x;
  s.step(static_cast<std::size_t>(0.15 / dt));
  const double t2 = s.time(), v2 = s.velocity(0).x;
  ASSERT_GT(v2, 0.0);
  EXPECT_NEAR((v1 - v2) / (t2 - t1), a, 1e-4 * a);
  EXPECT_NEAR(s.spin(0).y * kR, v2, 1e-4 * v2);  // still rolling without slip

  s.step(static_cast<std::size_t>((t_stop + 0.1 - s.time()) / dt));
  const double d = v0 * v0 / (2 * a);
  EXPECT_NEAR(s.position(0).x, d, 1e-4 * d);
  EXPECT_LT(std::abs(s.velocity(0).x), 1e-4 * v0);  // at rest, not creeping on
}

// Incline with tan(theta) = 0.8 mu_r (holds) and 1.2 mu_r (rolls).
// Held: the sphere only deflects the springs, x_static = theta_el R + F/ks with theta_el =
// m g sin(theta) R / k_r (3.1e-7 + 7e-9 m); a linear step response with damping ratios >= 0.3
// peaks below twice its static value, so |x| < 3 x_static at all times (margin for the coupling
// of the rolling and shear springs through the contact point), and the velocity is 0.
// Rolls: starting from rest, the rolling spring is elastic (moment below M_max) until it has
// turned by theta_max: that start-up adds a velocity offset of order (5/7) mu_r g cos(theta)
// sqrt(2 theta_max R / (5/7 g sin(theta))) ~ 4e-4 m/s (a property of the type C model, so
// x(T) is not 1/2 a T^2 to better than ~2 %). The acceleration after it is checked instead,
// from the velocities at 0.05 and 0.2 s: the O(delta/R) = 1.7e-5 lever terms enter drive and
// resistance, amplified by (sin + mu_r cos)/(sin - mu_r cos) = 11: 2e-4; checked to 5e-4.
TEST(RollingResistance, InclineHoldsBelowAndRollsAboveTanThetaEqualsMuR) {
  for (double ratio : {0.8, 1.2}) {
    const double th = std::atan(ratio * kMuR);
    RollScene st = make_scene(th);
    Simulation s(st.p);
    s.add_particle({0, 0, kR - st.m * kG * std::cos(th) / st.kn}, kR, kRho);
    s.add_wall(make_plane({0, 0, 1}), {}, {}, st.p.ball_wall);
    const double dt = s.timestep();
    const double kr = 2.25 * st.kn * kMuR * kMuR * kR * kR;
    const double f = st.m * kG * std::sin(th);
    const double x_static = f * kR / kr * kR + f / st.kn;
    const double a = 5.0 / 7 * kG * (std::sin(th) - kMuR * std::cos(th));
    const auto chunk = static_cast<std::size_t>(0.005 / dt);
    double x_max = 0, t1 = 0, v1 = 0;
    for (int k = 0; k < 40; ++k) {
      s.step(chunk);
      x_max = std::max(x_max, std::abs(s.position(0).x));
      if (k == 9) {
        t1 = s.time();
        v1 = s.velocity(0).x;
      }
    }
    const double t2 = s.time(), v2 = s.velocity(0).x;
    if (ratio < 1) {
      EXPECT_LT(x_max, 3 * x_static) << "tan/mu_r " << ratio;
      EXPECT_LT(std::abs(v2), 1e-6 * kG * std::sin(th) * t2);
    } else {
      EXPECT_NEAR((v2 - v1) / (t2 - t1), a, 5e-4 * a);
      EXPECT_NEAR(s.spin(0).y * kR, v2, 1e-4 * v2);
    }
  }
}
