// A sphere rebounding in a closed STL box and in the analytic box interior, and off an STL
// block and the analytic block: the same trajectories (no double counting at edges and corners,
// PHYSICS.md section 4 and 9).
//
// Tolerance: both walls give the same contact point, normal and gap up to rounding (the mesh
// computes the foot as c - h n with h = (c - a).n, the analytic walls subtract coordinates), so
// the two runs differ by a few ulps per contact step. A single sphere has no chaotic
// amplification; over N ~ 6e4 steps the difference stays below N x 1e-16 relative of the 0.2 m
// box, about 1e-12 m. We assert 1e-9 m and 1e-9 m/s, far below any double-counting effect: a
// second copy of a contact doubles the contact force and changes the rebound by O(v).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "furrow/dem/mesh_io.h"
#include "furrow/dem/simulation.h"

namespace furrow::dem {
namespace {

constexpr double kPosTol = 1e-9, kVelTol = 1e-9;
constexpr double kDt = 1e-5;

// Undamped linear spring, leapfrog: the rebound speed is exact to the modified-energy error of
// the harmonic oscillator, at most (omega dt)^2 / 2 relative, omega = sqrt(kn / m) with
// kn = pi R E* (ball-wall deformability: A = pi R^2, L = R). Here omega dt = 0.17.
double restitution_tolerance(double radius, double density, double modulus) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double kn = std::numbers::pi * radius * modulus;
  const double wdt = std::sqrt(kn / m) * kDt;
  return 0.5 * wdt * wdt;
}

ModelParams params(double friction, double damping, const Vec3& gravity) {
  ModelParams p;
  p.ball_wall.effective_modulus_pa = 1e8;
  p.ball_wall.friction = friction;
  p.ball_wall.normal_damping_ratio = damping;
  p.ball_wall.shear_damping_ratio = damping;
  p.gravity = gravity;
  p.fixed_timestep_s = kDt;  // both runs on the same step (t_c ~ 1.9e-4 s: 19 steps)
  return p;
}

struct State {
  Vec3 x, v, w;
};

State run(std::unique_ptr<Wall> wall, const ModelParams& p, const Vec3& x0, const Vec3& v0,
          std::size_t steps) {
  Simulation sim(p);
  sim.add_particle(x0, 0.01, 2650, v0);
  sim.add_wall(std::move(wall), WallPose{}, WallMotion{}, p.ball_wall);
  sim.step(steps);
  return {sim.position(0), sim.velocity(0), sim.spin(0)};
}

void expect_same(const State& a, const State& b) {
  EXPECT_NEAR(a.x.x, b.x.x, kPosTol);
  EXPECT_NEAR(a.x.y, b.x.y, kPosTol);
  EXPECT_NEAR(a.x.z, b.x.z, kPosTol);
  EXPECT_NEAR(a.v.x, b.v.x, kVelTol);
  EXPECT_NEAR(a.v.y, b.v.y, kVelTol);
  EXPECT_NEAR(a.v.z, b.v.z, kVelTol);
  EXPECT_NEAR(a.w.x, b.w.x, 1e-7);  // spin = v / R scale: 1e-9 m/s / 0.01 m
  EXPECT_NEAR(a.w.y, b.w.y, 1e-7);
  EXPECT_NEAR(a.w.z, b.w.z, 1e-7);
}

// The closed STL container goes through the file format: written as ASCII in millimetres with
// inward normals and read back with unit 0.001.
std::unique_ptr<Wall> stl_box(const Vec3& lo, const Vec3& hi) {
  const std::string stl = format_stl(box_triangles(lo, hi, true), StlFormat::kAscii, 0.001);
  return make_mesh(parse_stl(stl, 0.001), {.container = true});
}

TEST(MeshRebound, ObliqueThrowInClosedStlBoxMatchesAnalyticBox) {
  const ModelParams p = params(0.3, 0.05, {0, 0, -9.81});
  const Vec3 lo{0, 0, 0}, hi{0.2, 0.2, 0.2};
  const Vec3 x0{0.05, 0.06, 0.15}, v0{1.5, 0.9, 0.4};
  for (std::size_t steps : {20000u, 60000u}) {  // 0.2 s and 0.6 s: several walls hit
    const State mesh = run(stl_box(lo, hi), p, x0, v0, steps);
    const State box = run(make_box_interior(lo, hi, false), p, x0, v0, steps);
    expect_same(mesh, box);
    // Not vacuous: in 0.6 s at 1.5 m/s the sphere crossed the 0.2 m box several times, so it
    // must have bounced off the x walls (its x stays inside and x-velocity has changed).
    EXPECT_GT(mesh.x.x, lo.x);
    EXPECT_LT(mesh.x.x, hi.x);
    EXPECT_NE(mesh.v.x, v0.x);
  }
}

TEST(MeshRebound, CornerThrowInClosedStlBoxMatchesAnalyticBox) {
  // Straight into the bottom corner: three walls touched at once (three face contacts).
  // Frictionless: each wall sees a tangential velocity, which friction would dissipate.
  const ModelParams p = params(0.0, 0.0, {0, 0, 0});
  const Vec3 lo{0, 0, 0}, hi{0.2, 0.2, 0.2};
  const Vec3 x0{0.05, 0.05, 0.05}, v0{-1, -1, -1};
  const State mesh = run(stl_box(lo, hi), p, x0, v0, 10000);
  const State box = run(make_box_interior(lo, hi, false), p, x0, v0, 10000);
  expect_same(mesh, box);
  // Undamped and frictionless: each axis rebounds elastically off its own wall (a double
  // counted wall would not change the speed but a missing one would keep v < 0).
  const double tol = restitution_tolerance(0.01, 2650, 1e8);
  EXPECT_NEAR(mesh.v.x, 1.0, tol);
  EXPECT_NEAR(mesh.v.y, 1.0, tol);
  EXPECT_NEAR(mesh.v.z, 1.0, tol);
}

// Convex solid: a sphere hitting a face, an edge and a corner of an STL block and of the
// analytic block. Frictionless, because the two walls key shear history differently by design
// (the analytic block uses one patch across its edges, the mesh gives each sharp edge and corner
// its own patch); with mu = 0 there is no shear force and the trajectories must agree.
TEST(MeshRebound, FaceEdgeAndCornerHitsOnStlBlockMatchAnalyticBlock) {
  const ModelParams p = params(0.0, 0.0, {0, 0, 0});
  const Vec3 h{0.05, 0.04, 0.03};
  struct Throw {
    Vec3 x0, v0;
  };
  const Vec3 diag = normalized({1, 1, 1});
  const Throw throws[] = {
      {{0.01, 0.0, 0.08}, {0.3, 0.2, -1.0}},                // top face, oblique
      {{0.0, 0.09, 0.08}, {0.2, -1.0, -1.0}},               // the +y +z edge
      {Vec3{0.05, 0.04, 0.03} + diag * 0.05, diag * -1.0},  // the + + + corner, head on
      {{0.10, 0.09, 0.07}, {-0.9, -1.0, -0.8}},             // near the corner, oblique
  };
  for (const Throw& t : throws) {
    const State mesh = run(make_mesh(box_triangles(-1 * h, h, false)), p, t.x0, t.v0, 10000);
    const State block = run(make_block(h), p, t.x0, t.v0, 10000);
    expect_same(mesh, block);
    EXPECT_GT(norm(mesh.v - t.v0), 0.1);  // it did rebound
  }
  // The head-on corner hit comes straight back along the diagonal (one vertex contact with the
  // diagonal normal; a double count would double the stiffness and the contact force).
  const State c =
      run(make_mesh(box_triangles(-1 * h, h, false)), p, throws[2].x0, throws[2].v0, 10000);
  // Direction to rounding accumulated over the ~20 contact steps (1e-10 of the 1 m/s speed).
  EXPECT_NEAR(norm(cross(c.v, diag)), 0.0, 1e-10);
  EXPECT_NEAR(dot(c.v, diag), 1.0, restitution_tolerance(0.01, 2650, 1e8));
}

// Shear history handed across facets: a sphere rolling without slip down a 20 degree slope
// (gravity tilted) over a floor of 20 mm facets (a solid slab whose top is split into 40 x 40
// quads) crosses about ten facets. Rolling needs the static friction 2/7 m g sin(theta) held in
// the shear spring; history is keyed by the flat region's patch, so the run must match the
// analytic plane. A reset at each facet crossing would drop that force and let the sphere slip
// for a few steps each time: a velocity kick of about F / (m omega_t) = 5e-5 m/s per crossing,
// far above the 1e-9 m/s tolerance.
TEST(MeshRebound, RollingAcrossFacetsOfAFlatFloorMatchesThePlane) {
  const double theta = 20.0 * std::numbers::pi / 180.0, g = 9.81;
  const ModelParams p = params(0.5, 0.1, {g * std::sin(theta), 0, -g * std::cos(theta)});
  const Vec3 x0{-0.3, 0.0137, 0.01}, v0{0, 0, 0};  // at rest on the floor
  const std::size_t steps = 40000;                 // 0.4 s
  std::vector<Triangle> slab;
  {
    const int n = 40;
    const double lo = -0.4, hi = 0.4, step = (hi - lo) / n;
    auto q = [&](int i, int j) { return Vec3{lo + i * step, lo + j * step, 0.0}; };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        slab.push_back({q(i, j), q(i + 1, j), q(i + 1, j + 1)});
        slab.push_back({q(i, j), q(i + 1, j + 1), q(i, j + 1)});
      }
    // Sides and bottom of the slab (0.05 m thick), as coarse quads joined to the fine top rim.
    const double zb = -0.05;
    for (int k = 0; k < n; ++k) {
      const Vec3 a[4][2] = {{q(k, 0), q(k + 1, 0)},
                            {q(n, k), q(n, k + 1)},
                            {q(k + 1, n), q(k, n)},
                            {q(0, k + 1), q(0, k)}};
      for (const auto& e : a) {
        const Vec3 b0{e[0].x, e[0].y, zb}, b1{e[1].x, e[1].y, zb};
        slab.push_back({e[1], e[0], b0});
        slab.push_back({e[1], b0, b1});
      }
    }
    const Vec3 c{0, 0, zb};  // bottom: a fan from its centre to the rim
    for (int k = 0; k < n; ++k) {
      const Vec3 r[4][2] = {{q(k, 0), q(k + 1, 0)},
                            {q(n, k), q(n, k + 1)},
                            {q(k + 1, n), q(k, n)},
                            {q(0, k + 1), q(0, k)}};
      for (const auto& e : r)
        slab.push_back({c, Vec3{e[1].x, e[1].y, zb}, Vec3{e[0].x, e[0].y, zb}});
    }
  }
  const State mesh = run(make_mesh(slab), p, x0, v0, steps);
  const State plane = run(make_plane({0, 0, 1}), p, x0, v0, steps);
  expect_same(mesh, plane);
  // Not vacuous: it rolled across many facets, at the rolling acceleration 5/7 g sin(theta)
  // (mu = 0.5 > 2/7 tan(theta) = 0.10: no slip). The shear spring and the initial settling
  // leave tangential oscillations of about (2/7) g sin(theta) / omega_t ~ 3e-5 m/s, omega_t =
  // sqrt(3.5 ks / m) = 3.2e4 rad/s; allow 1e-3 m/s on v = a t.
  const double t = steps * kDt, a = 5.0 / 7.0 * g * std::sin(theta);
  EXPECT_GT(mesh.x.x - x0.x, 0.15);
  EXPECT_NEAR(mesh.v.x, a * t, 1e-3);
}

}  // namespace
}  // namespace furrow::dem
