// Analytic wall geometry (PHYSICS.md section 4): closest points, normals and gaps of the
// bevelled disc (face, bevel, both rim edges, back face), block, box interior and cylinder.
// Exact geometry: tolerances are round-off (1e-12 m).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "furrow/dem/simulation.h"
#include "furrow/dem/wall.h"

using namespace furrow::dem;

namespace {
constexpr double kTol = 1e-12;

std::vector<WallHit> hits(const Wall& w, const Vec3& c, double r, double range = 0.0) {
  std::vector<WallHit> out;
  w.query(c, r, range, out);
  return out;
}
void expect_vec(const Vec3& a, const Vec3& b) {
  EXPECT_NEAR(a.x, b.x, kTol);
  EXPECT_NEAR(a.y, b.y, kTol);
  EXPECT_NEAR(a.z, b.z, kTol);
}
}  // namespace

// Study disc: Rf = 0.1525, Rb = 0.1475, T = 0.0075 (cutting face at z = 0, axis +z to the back).
TEST(DiscGeometry, FaceBevelEdgesAndBack) {
  const double rf = 0.1525, rb = 0.1475, t = 0.0075, r = 0.0025;
  const auto d = make_disc(rf, rb, t);
  // cutting face: centre in front of the face at radius 0.1
  auto h = hits(*d, {0.1, 0, -0.002}, r);
  ASSERT_EQ(h.size(), 1u);
  expect_vec(h[0].point, {0.1, 0, 0});
  expect_vec(h[0].normal, {0, 0, -1});
  EXPECT_NEAR(h[0].gap, 0.002 - r, kTol);
  // back face, at 45 degrees azimuth
  const double a = std::sqrt(0.5);
  h = hits(*d, {0.05 * a, 0.05 * a, t + 0.001}, r);
  ASSERT_EQ(h.size(), 1u);
  expect_vec(h[0].point, {0.05 * a, 0.05 * a, t});
  expect_vec(h[0].normal, {0, 0, 1});
  // bevel: a point off the middle of the cone segment along its outward normal
  const double len = std::hypot(t, rf - rb);
  const double nr = t / len, nz = (rf - rb) / len;
  const double mr = 0.5 * (rf + rb), mz = 0.5 * t;
  h = hits(*d, {0, mr + 0.002 * nr, mz + 0.002 * nz}, r);
  ASSERT_EQ(h.size(), 1u);
  expect_vec(h[0].point, {0, mr, mz});
  expect_vec(h[0].normal, {0, nr, nz});
  EXPECT_NEAR(h[0].gap, 0.002 - r, kTol);
  // cutting edge (rim vertex at z = 0): centre radially out and in front of it
  h = hits(*d, {-(rf + 0.001), 0, -0.001}, r);
  ASSERT_EQ(h.size(), 1u);
  expect_vec(h[0].point, {-rf, 0, 0});
  expect_vec(h[0].normal, {-a, 0, -a});
  EXPECT_NEAR(h[0].gap, std::sqrt(2.0) * 0.001 - r, kTol);
  // back edge (rim vertex at z = t): radially out and behind
  h = hits(*d, {rb + 0.001, 0, t + 0.001}, r);
  ASSERT_EQ(h.size(), 1u);
  expect_vec(h[0].point, {rb, 0, t});
  expect_vec(h[0].normal, {a, 0, a});
  // out of range: nothing
  EXPECT_TRUE(hits(*d, {0, 0, -0.01}, r).empty());
  EXPECT_EQ(hits(*d, {0, 0, -0.01}, r, 0.01).size(), 1u);
}

// The bevel band alone (make_cone_band): the disc's bevel contact from outside, the same
// surface from inside (normal flipped), the rim edge, and nothing where the faces were.
TEST(ConeBandGeometry, BevelFromBothSidesNoFaces) {
  const double rf = 0.1525, rb = 0.1475, t = 0.0075, r = 0.0025;
  const auto band = make_cone_band(rf, rb, t);
  const auto disc = make_disc(rf, rb, t);
  const double len = std::hypot(t, rf - rb);
  const double nr = t / len, nz = (rf - rb) / len;
  const double mr = 0.5 * (rf + rb), mz = 0.5 * t;
  // outside, off the middle of the bevel: the disc's contact exactly
  const Vec3 out{0, mr + 0.002 * nr, mz + 0.002 * nz};
  auto h = hits(*band, out, r);
  auto hd = hits(*disc, out, r);
  ASSERT_EQ(h.size(), 1u);
  ASSERT_EQ(hd.size(), 1u);
  expect_vec(h[0].point, hd[0].point);
  expect_vec(h[0].normal, hd[0].normal);
  EXPECT_NEAR(h[0].gap, hd[0].gap, kTol);
  // inside, the same distance off the bevel: the same point, the normal reversed
  h = hits(*band, {0, mr - 0.002 * nr, mz - 0.002 * nz}, r);
  ASSERT_EQ(h.size(), 1u);
  expect_vec(h[0].point, {0, mr, mz});
  expect_vec(h[0].normal, {0, -nr, -nz});
  EXPECT_NEAR(h[0].gap, 0.002 - r, kTol);
  // in front of the cutting edge: the rim vertex, as the disc's
  h = hits(*band, {-(rf + 0.001), 0, -0.001}, r);
  ASSERT_EQ(h.size(), 1u);
  expect_vec(h[0].point, {-rf, 0, 0});
  // where the disc has its faces, the band has nothing: in front, behind, in between
  EXPECT_EQ(hits(*disc, {0.1, 0, -0.002}, r).size(), 1u);
  EXPECT_TRUE(hits(*band, {0.1, 0, -0.002}, r).empty());
  EXPECT_TRUE(hits(*band, {0.05, 0.05, t + 0.001}, r).empty());
  EXPECT_TRUE(hits(*band, {0.1, 0, 0.5 * t}, r).empty());
  EXPECT_THROW(make_cone_band(0, rb, t), std::invalid_argument);
}

TEST(BlockGeometry, FaceEdgeCornerOneContact) {
  const auto b = make_block({0.01, 0.02, 0.03});
  auto h = hits(*b, {0.012, 0, 0}, 0.003);
  ASSERT_EQ(h.size(), 1u);
  expect_vec(h[0].normal, {1, 0, 0});
  EXPECT_NEAR(h[0].gap, -0.001, kTol);
  h = hits(*b, {0.011, 0.021, 0}, 0.002);  // edge
  ASSERT_EQ(h.size(), 1u);
  expect_vec(h[0].point, {0.01, 0.02, 0});
  h = hits(*b, {0.011, 0.021, 0.031}, 0.002);  // corner
  ASSERT_EQ(h.size(), 1u);
  expect_vec(h[0].point, {0.01, 0.02, 0.03});
  EXPECT_NEAR(h[0].gap, std::sqrt(3.0) * 0.001 - 0.002, kTol);
}

TEST(BoxGeometry, ConcaveCornerGivesOneContactPerFace) {
  const auto b = make_box_interior({0, 0, 0}, {1, 1, 1}, true);
  auto h = hits(*b, {0.002, 0.002, 0.002}, 0.003);
  EXPECT_EQ(h.size(), 3u);  // x, y and z faces, three distinct normals
  h = hits(*b, {0.5, 0.5, 0.999}, 0.003);
  EXPECT_TRUE(h.empty());  // open top
}

TEST(CylinderGeometry, SideAndBottom) {
  const auto c = make_cylinder_interior(0.05, 0.1);
  auto h = hits(*c, {0.049, 0, 0.05}, 0.002);
  ASSERT_EQ(h.size(), 1u);
  expect_vec(h[0].point, {0.05, 0, 0.05});
  expect_vec(h[0].normal, {-1, 0, 0});
  EXPECT_NEAR(h[0].gap, -0.001, kTol);
  h = hits(*c, {0.049, 0, 0.001}, 0.002);
  EXPECT_EQ(h.size(), 2u);
}

TEST(WallFactories, RejectBadSizes) {
  EXPECT_THROW(make_disc(0.1, -1, 0.01), std::invalid_argument);
  EXPECT_THROW(make_block({0, 1, 1}), std::invalid_argument);
  EXPECT_THROW(make_plane({0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(make_box_interior({0, 0, 0}, {1, -1, 1}, false), std::invalid_argument);
}

// A sphere dropped onto a disc face and onto the same face as a plane gives the same rebound
// (the disc face is exact): same bounce height to round-off.
TEST(DiscContact, FaceImpactMatchesPlane) {
  ModelParams p;
  p.track_energy = false;
  p.fixed_timestep_s = 1e-6;
  double z[2];
  for (int k = 0; k < 2; ++k) {
    Simulation s(p);
    s.add_particle({0.05, 0, 0.0026}, 0.0025, 2650, {0, 0, -0.5});
    WallPose pose;
    pose.axis_x = {1, 0, 0};
    pose.axis_y = {0, -1, 0};  // body z = -world z: cutting face up at world z = 0
    if (k == 0)
      s.add_wall(make_disc(0.1525, 0.1475, 0.0075), pose, {}, p.ball_wall);
    else
      s.add_wall(make_plane({0, 0, 1}), {}, {}, p.ball_wall);
    s.step(3000);
    z[k] = s.velocity(0).z;
  }
  EXPECT_NEAR(z[0], z[1], 1e-12);
  EXPECT_GT(z[0], 0);
}

// Simulation::wall_particle_forces splits a wall's load by particle: one entry per touching
// particle (none for a particle out of reach), each pushing the wall the way its overlap does,
// and they sum to wall_load's force (same terms, another order: round-off).
TEST(WallLoadSplit, ParticleForcesSumToTheWallLoad) {
  ModelParams p;
  p.track_energy = false;
  p.fixed_timestep_s = 1e-6;
  p.gravity = {0, 0, 0};
  Simulation s(p);
  const double r = 0.0025;
  s.add_particle({-0.02, 0, 0.01 + r - 1e-5}, r, 2650, {});  // on the top face, overlapping
  s.add_particle({0.02, 0, 0.01 + r - 2e-5}, r, 2650, {});   // the same, twice the overlap
  s.add_particle({0.05 + r - 1e-5, 0, 0}, r, 2650, {});      // on the +x face
  s.add_particle({0, 0, 0.1}, r, 2650, {});                  // out of reach
  const std::size_t w = s.add_wall(make_block({0.05, 0.05, 0.01}), {}, {}, p.ball_wall);
  s.step(1);
  const auto split = s.wall_particle_forces(w);
  ASSERT_EQ(split.size(), 3u);
  Vec3 sum{};
  int down = 0, sideways = 0;
  for (const auto& pf : split) {
    sum += pf.force;
    const Vec3 x = s.position(pf.particle);
    EXPECT_LT(x.z, 0.05) << "the particle out of reach has no entry";
    if (x.z > 0.005) {
      EXPECT_LT(pf.force.z, 0);
      ++down;
    } else {
      EXPECT_LT(pf.force.x, 0);
      ++sideways;
    }
  }
  EXPECT_EQ(down, 2);
  EXPECT_EQ(sideways, 1);
  const Vec3 total = s.wall_load(w, {}).force;
  const double scale = norm(total);
  EXPECT_NEAR(sum.x, total.x, 1e-12 * scale);
  EXPECT_NEAR(sum.y, total.y, 1e-12 * scale);
  EXPECT_NEAR(sum.z, total.z, 1e-12 * scale);
  EXPECT_THROW(s.wall_particle_forces(7), std::out_of_range);
}

// Simulation::set_wall_material: the linear force is absolute (kn = pi R E* for a ball on a
// wall, times the overlap), so a ball resting in the same overlap pushes with the new modulus
// from the next step on: ten times the modulus, ten times the normal force (no damping, no
// gravity; the ball moves by round-off in the two steps).
TEST(WallMaterial, NewModulusActsOnTheOverlapAtOnce) {
  ModelParams p;
  p.track_energy = false;
  p.fixed_timestep_s = 1e-9;
  p.gravity = {0, 0, 0};
  p.local_damping = 0;
  p.ball_wall.normal_damping_ratio = 0;
  Simulation s(p);
  const double r = 0.0025, overlap = 1e-5;
  s.add_particle({0, 0, r - overlap}, r, 2650, {});
  const std::size_t w = s.add_wall(make_plane({0, 0, 1}), {}, {}, p.ball_wall);
  s.step(1);
  const double f0 = s.wall_load(w, {}).force.z;
  const double kn = std::numbers::pi * r * p.ball_wall.effective_modulus_pa;
  EXPECT_NEAR(-f0, kn * overlap, 1e-6 * kn * overlap);
  LinearContactParams stiff = p.ball_wall;
  stiff.effective_modulus_pa *= 10;
  s.set_wall_material(w, stiff);
  EXPECT_EQ(s.wall_material(w).effective_modulus_pa, stiff.effective_modulus_pa);
  s.step(1);
  EXPECT_NEAR(s.wall_load(w, {}).force.z / f0, 10, 1e-3);
  stiff.effective_modulus_pa = -1;
  EXPECT_THROW(s.set_wall_material(w, stiff), std::invalid_argument);
  EXPECT_THROW(s.set_wall_material(7, p.ball_wall), std::out_of_range);
}
