// Energy bookkeeping (PHYSICS.md section 6): a bouncing bed of 64 spheres in a closed box under
// gravity, 1e5 steps at dt = t_c/100 (w0 dt = 0.031).
// Undamped and frictionless, kinetic + gravitational + spring energy is conserved by leapfrog up
// to (i) the contact onset/exit error, at most ~2 (w0 dt)^2 = 2e-3 of one collision's energy
// per collision with random sign (a few hundred collisions per particle: sqrt-growth, < 0.01 of
// the energy scale in total), and (ii) the half-step velocity offset m v g dt/2 (1e-5). Bound:
// |E - E0| < 0.01 E_scale, E_scale = the potential energy above the floor at the start.
// With friction and dashpots the audit E + dissipated (friction slip work, dashpot work) obeys
// the same bound while the dissipation itself is a large part of E_scale.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "furrow/dem/simulation.h"

using namespace furrow::dem;

namespace {

double total(const EnergyReport& e) {
  return e.kinetic + e.gravitational + e.contact_strain + e.bond_strain + e.dissipated_friction +
         e.dissipated_dashpots + e.dissipated_local_damping - e.work_by_walls;
}

void bouncing_bed(double mu, double beta, double* drift, double* dissipated, double* scale) {
  const double R = 0.0025, rho = 2650, E = 1e6;
  ModelParams p;
  p.ball_ball.effective_modulus_pa = E;
  p.ball_ball.friction = mu;
  p.ball_ball.normal_damping_ratio = beta;
  p.ball_ball.shear_damping_ratio = beta;
  p.ball_wall = p.ball_ball;
  p.ball_wall.effective_modulus_pa = E / 2;  // same kn as ball-ball
  const double m = rho * 4.0 / 3 * std::numbers::pi * R * R * R;
  const double w0 = std::sqrt(std::numbers::pi * R * E / 2 / (m / 2));
  p.fixed_timestep_s = std::numbers::pi / w0 / 100;
  Simulation s(p);
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        s.add_particle({0.008 + 0.011 * i, 0.008 + 0.011 * j, 0.01 + 0.011 * k}, R, rho,
                       {u(gen), u(gen), u(gen)});
  s.add_wall(make_box_interior({0, 0, 0}, {0.05, 0.05, 0.1}, false), {}, {}, p.ball_wall);
  *scale = 0;
  for (std::size_t i = 0; i < s.size(); ++i) *scale += s.mass(i) * 9.81 * (s.position(i).z - R);
  const double e0 = total(s.energy());
  *drift = 0;
  for (int block = 0; block < 100; ++block) {
    s.step(1000);
    *drift = std::max(*drift, std::abs(total(s.energy()) - e0));
  }
  const EnergyReport e = s.energy();
  *dissipated = e.dissipated_friction + e.dissipated_dashpots;
}

}  // namespace

TEST(Energy, UndampedFrictionlessBedConserves) {
  double drift, diss, scale;
  bouncing_bed(0.0, 0.0, &drift, &diss, &scale);
  std::printf("undamped: max |E - E0| / E_scale = %.3g\n", drift / scale);
  EXPECT_LT(drift, 0.01 * scale);
  EXPECT_NEAR(diss, 0.0, 1e-12 * scale);
}

TEST(Energy, DissipationAccountedWithFrictionAndDashpots) {
  double drift, diss, scale;
  bouncing_bed(0.5, 0.05, &drift, &diss, &scale);
  std::printf("damped: max |audit - E0| / E_scale = %.3g, dissipated / E_scale = %.3g\n",
              drift / scale, diss / scale);
  EXPECT_LT(drift, 0.01 * scale);
  EXPECT_GT(diss, 0.2 * scale);
}
