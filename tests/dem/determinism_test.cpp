// Determinism (PHYSICS.md section 7; STYLE.md 7): a bonded bed of 10,000 particles with a
// moving plate and a spinning disc, run with 1, 2 and 3 OpenMP threads, must give bit-identical
// wall load histories, bond counts and final positions (per-contact force slots and a
// fixed-order gather: no result may depend on the thread count).
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <random>

#include "furrow/dem/simulation.h"

using namespace furrow::dem;

namespace {

struct Result {
  std::vector<double> history;  // wall forces and moments, every step
  std::vector<Vec3> positions;  // by stable id
  BondCounts bonds;
  std::size_t rebuilds = 0;
};

Result run(int threads) {
  omp_set_num_threads(threads);
  const double R = 0.0025;
  ModelParams p;
  p.ball_ball.effective_modulus_pa = 1e7;
  p.ball_ball.normal_damping_ratio = 0.2;
  p.ball_ball.shear_damping_ratio = 0.2;
  p.bond.effective_modulus_pa = 1e7;
  p.bond.tensile_strength_pa = 2e4;
  p.bond.cohesion_pa = 2e4;
  p.bond.friction_angle_deg = 20;
  p.local_damping = 0.1;
  Simulation s(p);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> j(-0.02 * R, 0.02 * R);
  const int nx = 25, ny = 20, nz = 20;
  for (int k = 0; k < nz; ++k)
    for (int b = 0; b < ny; ++b)
      for (int a = 0; a < nx; ++a)
        s.add_particle(
            {(2 * a + 1) * R + j(gen), (2 * b + 1) * R + j(gen), (2 * k + 1) * R + j(gen)}, R,
            2650);
  s.add_wall(make_box_interior({-0.0001, -0.0001, -0.0001},
                               {2 * nx * R + 0.0001, 2 * ny * R + 0.0001, 1}, true),
             {}, {}, p.ball_wall);
  s.install_bonds(0.05 * R);
  WallPose plate;
  plate.origin = {0.02, 0.05, 0.09};
  WallMotion mp;
  mp.velocity = {3.0, 0, -1.0};
  s.add_wall(make_block({0.0025, 0.02, 0.03}), plate, mp, p.ball_wall);
  WallPose disc;
  disc.origin = {0.09, 0.03, 0.11};
  disc.axis_x = {0, 1, 0};
  disc.axis_y = {0, 0, 1};  // disc axis = world x
  WallMotion md;
  md.velocity = {0, 0, -2.0};
  md.spin_axis = {1, 0, 0};
  md.spin_rate = 30;
  s.add_wall(make_disc(0.03, 0.028, 0.004), disc, md, p.ball_wall);
  Result r;
  for (int step = 0; step < 200; ++step) {
    s.step();
    for (std::size_t w = 0; w < s.wall_count(); ++w) {
      const WallLoad l = s.wall_load(w, {0, 0, 0});
      for (double v : {l.force.x, l.force.y, l.force.z, l.moment.x, l.moment.y, l.moment.z})
        r.history.push_back(v);
    }
  }
  for (std::size_t id = 0; id < s.size(); ++id) r.positions.push_back(s.position(s.index_of(id)));
  r.bonds = s.bonds();
  r.rebuilds = s.stats().neighbour_rebuilds;
  return r;
}

void expect_identical(const Result& a, const Result& b) {
  ASSERT_EQ(a.history.size(), b.history.size());
  EXPECT_EQ(std::memcmp(a.history.data(), b.history.data(), a.history.size() * sizeof(double)), 0);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  EXPECT_EQ(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(Vec3)),
            0);
  EXPECT_EQ(a.bonds.broken_tension, b.bonds.broken_tension);
  EXPECT_EQ(a.bonds.broken_shear, b.bonds.broken_shear);
  EXPECT_EQ(a.rebuilds, b.rebuilds);
}

}  // namespace

// Three threads split the particles and pairs unevenly (the rebuild's parallel bucket sorts and
// the contact pass see ranges of different lengths than with two).
TEST(Determinism, BondedBedOneTwoAndThreeThreadsBitIdentical) {
  const Result a = run(1), b = run(2), c = run(3);
  expect_identical(a, b);
  expect_identical(a, c);
  // the run did exercise contacts, bonds, breakage and rebuilds
  EXPECT_GT(a.bonds.installed, 20000u);
  EXPECT_GT(a.bonds.broken_tension + a.bonds.broken_shear, 0u);
  EXPECT_GT(a.rebuilds, 2u);
  double fmax = 0;
  for (double v : a.history) fmax = std::max(fmax, std::abs(v));
  EXPECT_GT(fmax, 0.0);
}
