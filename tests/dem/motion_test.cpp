// Law of motion checks (PHYSICS.md sections 1, 6, 9): PFC local damping in free flight, and a
// sphere on an incline (rolling without slip at 5/7 g sin(theta), sliding at g(sin - mu cos)).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "furrow/dem/simulation.h"

using namespace furrow::dem;

namespace {
constexpr double kPi = std::numbers::pi;
}

// Free flight with local damping alpha: F = m g, so a = -(1+alpha) g while rising and
// -(1-alpha) g while falling. Leapfrog integrates a constant acceleration exactly in velocity,
// so the only error is round-off (1e-12 relative).
TEST(LocalDamping, FreeFlightRisingAndFalling) {
  ModelParams p;
  p.local_damping = 0.5;
  p.fixed_timestep_s = 1e-4;
  p.track_energy = false;
  const double g = 9.81, v0 = 2.0, a = p.local_damping;
  Simulation s(p);
  s.add_particle({0, 0, 0}, 0.0025, 2650, {0.3, 0, v0});
  // rising: 1000 steps = 0.1 s, apex at v0/((1+a) g) = 0.136 s
  s.step(1000);
  EXPECT_NEAR(s.velocity(0).z, v0 - (1 + a) * g * 0.1, 1e-12 * v0 * 1000);
  EXPECT_DOUBLE_EQ(s.velocity(0).x, 0.3);  // horizontal force 0: undamped
  s.step(1000);                            // passes the apex (one mixed step)
  const double vz = s.velocity(0).z;
  ASSERT_LT(vz, 0);
  s.step(1000);
  EXPECT_NEAR(s.velocity(0).z - vz, -(1 - a) * g * 0.1, 1e-9);
}

// Sphere on a plane with gravity tilted by theta (equivalent to an incline). Rolls without slip
// if mu >= (2/7) tan(theta): x(T) = 1/2 (5/7) g sin(theta) T^2. The shear spring takes the
// initial stick transient: x error ~ (2/7) g sin(theta)/w_s^2 with w_s^2 = 3.5 ks/m, i.e.
// relative (4/5)/(w_s T)^2 < 1e-4 here; the normal spring sags by mg cos/kn (static). 1e-3.
TEST(Incline, RollsWithoutSlipAndSlides) {
  const double th = 20 * kPi / 180, g = 9.81, R = 0.005, rho = 2650, T = 0.2;
  for (double mu : {0.5, 0.05}) {
    ModelParams p;
    p.gravity = {g * std::sin(th), 0, -g * std::cos(th)};
    p.ball_wall.effective_modulus_pa = 1e9;
    p.ball_wall.friction = mu;
    p.ball_wall.normal_damping_ratio = 0.5;  // settles the normal contact (no effect on x)
    p.track_energy = false;
    Simulation s(p);
    const double m = rho * 4.0 / 3 * kPi * R * R * R, kn = kPi * R * 1e9;
    s.add_particle({0, 0, R - m * g * std::cos(th) / kn}, R, rho);
    s.add_wall(make_plane({0, 0, 1}), {}, {}, p.ball_wall);
    const double dt = s.timestep();
    const auto n = static_cast<std::size_t>(T / dt);
    s.step(n);
    const double t = s.time();
    const bool rolls = mu >= 2.0 / 7 * std::tan(th);
    const double acc = rolls ? 5.0 / 7 * g * std::sin(th) : g * (std::sin(th) - mu * std::cos(th));
    EXPECT_NEAR(s.position(0).x, 0.5 * acc * t * t, 1e-3 * 0.5 * acc * t * t) << "mu " << mu;
    if (rolls) {
      EXPECT_NEAR(s.spin(0).y * R, s.velocity(0).x, 1e-3 * s.velocity(0).x);
    }
  }
}
