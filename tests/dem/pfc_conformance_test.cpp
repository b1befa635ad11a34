// Contact-level conformance with PFC 5's linear model and linear parallel bond (issue 15, item 1).
// Scripted histories drive two balls (or a ball and a wall) kinematically: before every step the
// script sets each ball's velocity and spin; the step's contact force and moment on a ball are
// read back from its velocity and spin kicks, F = m (v_after - v_set)/dt, M = I (w_after -
// w_set)/dt (no gravity, no local damping: nothing else acts), or from wall_load for a wall.
// An independent reference, written here from the PFC 5 formulas (docs/models.md, "PFC 5
// reference formulas"), steps the same history from the positions the engine reports, and the
// two must agree at every step.
//
// Scripts keep the contact normal fixed (approach and separation along it; shear made by equal
// spins, roll by opposite spins about an axis in the contact plane, twist by opposite spins about
// the normal), so the reference needs no frame rotation: the frame update is tested on its own by
// ParallelBond.RigidRotationLeavesBondForcesUnchanged (bond_test.cpp). The kicks do move the balls
// off the line, by dt^2 F/m per step; the balls are 1000 times denser than soil so that this
// turns the normal by < 1e-6 rad over a script (checked), and the tolerance, 1e-6 of the script's
// largest force (moment), covers that and the read-back's rounding (eps |v| m/dt ~ 1e-11 N).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "furrow/dem/simulation.h"

using namespace furrow::dem;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kR = 0.0025;     // the study's 5 mm spheres
constexpr double kRho = 2.65e6;   // 1000 x quartz (see the header)
constexpr double kDt = 2e-6;      // s, fixed
constexpr double kTol = 1e-6;     // of the script's largest force or moment

// ---- the reference: PFC 5 linear model and linear parallel bond, fixed contact normal n ------
// Signs as PFC: the contact force F_c acts on piece 2 (-F_c on piece 1), F_c = -F_n n + F_s with
// F_n > 0 in tension; delta_n-dot = V.n (> 0 separating), delta_s-dot = V - (V.n) n.
struct PfcLinear {
  double kn, ks, mu, cn, cs;
  int dp_mode;
  Vec3 fs{};  // linear shear force (PFC F_s^l)
  // The reading of ParallelBondParams::dashpots_while_apart: a bonded pair apart keeps the
  // dashpots (F_n^d = c_n delta_n-dot, limited by dp_mode 1 / 3 to a compressive total; F_s^d =
  // -c_s delta_s-dot) and has no spring force.
  bool dashpots_apart = false;
  // Returns F_c on piece 2 for surface gap g and relative contact velocity V.
  Vec3 force(double g, const Vec3& n, const Vec3& V, double dt) {
    if (g >= 0) {  // inactive: PFC sets the linear and dashpot forces to zero
      fs = {};
      if (!dashpots_apart) return {};
      const double vn = dot(V, n);
      double fn_d = cn * vn;
      if (dp_mode & 1) fn_d = std::min(fn_d, 0.0);
      return n * (-fn_d) + (V - n * vn) * (-cs);
    }
    const double fn_l = kn * g;  // absolute mode, reference gap 0: F_n^l = kn g_s (< 0)
    const double vn = dot(V, n);
    const Vec3 vs = V - n * vn;
    Vec3 trial = fs - vs * (ks * dt);
    const double fmu = -mu * fn_l;
    const bool slip = norm(trial) > fmu;
    fs = slip ? trial * (fmu / norm(trial)) : trial;
    double fn_d = cn * vn;  // F_n^d = c_n delta_n-dot
    // dp_mode 1, 3 (no tension): F_n^d = min(F_n^d, -F_n^l), total normal force never tensile
    if (dp_mode & 1) fn_d = std::min(fn_d, -fn_l);
    // dp_mode 2, 3 (slip cut): no shear dashpot while sliding
    const Vec3 fs_d = (dp_mode & 2) && slip ? Vec3{} : vs * (-cs);
    return n * (-(fn_l + fn_d)) + fs + fs_d;
  }
};

struct PfcBond {
  double kn_a, ks_a, kn_i, ks_j;  // kn-bar A-bar, ks-bar A-bar, kn-bar I-bar, ks-bar J-bar
  double area, inertia, polar, radius, sigma_c, coh, mcf;
  double fn = 0;  // tension > 0
  Vec3 fs{}, mt{}, mb{};
  int state = 3;  // 3 bonded, 1 broken in tension, 2 broken in shear
  // Returns the bond's force on piece 2 and accumulates the moment on piece 2 into `m2`.
  Vec3 update(const Vec3& n, const Vec3& V, const Vec3& dtheta, double dt, Vec3& m2) {
    if (state != 3) return {};
    const double vn = dot(V, n);
    const Vec3 vs = V - n * vn;
    const Vec3 th_t = n * dot(dtheta, n), th_b = dtheta - th_t;
    fn += kn_a * vn * dt;
    fs = fs - vs * (ks_a * dt);
    mt = mt - th_t * ks_j;
    mb = mb - th_b * kn_i;
    const double sigma = fn / area + mcf * norm(mb) * radius / inertia;
    const double tau = norm(fs) / area + mcf * norm(mt) * radius / polar;
    if (sigma >= sigma_c) {
      state = 1;
    } else if (tau >= coh) {  // shear strength c-bar - sigma tan(pb_fa); the scripts use pb_fa = 0
      state = 2;
    }
    if (state != 3) {  // PFC: the bond's load is released when it breaks
      fn = 0;
      fs = mt = mb = {};
      return {};
    }
    m2 = m2 + mt + mb;
    return n * (-fn) + fs;
  }
};

struct Drive {
  Vec3 v1, v2, w1, w2;
};

ModelParams base_params() {
  ModelParams p;
  p.gravity = {0, 0, 0};
  p.local_damping = 0;
  p.fixed_timestep_s = kDt;
  p.track_energy = false;
  p.ball_ball.effective_modulus_pa = 2.5e5;  // the study's sandy loam
  p.ball_ball.stiffness_ratio = 1.5;
  p.ball_ball.friction = 0.5;
  p.ball_ball.normal_damping_ratio = 0.7;
  p.ball_ball.shear_damping_ratio = 0.4;
  p.ball_wall = p.ball_ball;
  return p;
}

struct Trace {
  std::vector<Vec3> f_engine, f_ref, m_engine, m_ref;
  double max_normal_turn = 0;  // rad
};

// Steps a two-ball script: drive(k) gives the step's velocities and spins. The reference gets
// the gap and contact velocity from the engine's positions before each step.
Trace run_pair(const ModelParams& p, int steps, const std::function<Drive(int)>& drive,
               double gap0, PfcLinear* lin, PfcBond* bond) {
  Simulation s(p);
  s.add_particle({0, 0, 0}, kR, kRho);
  s.add_particle({2 * kR + gap0, 0, 0}, kR, kRho);
  if (bond) {
    EXPECT_EQ(s.install_bonds(1e-3), 1u);
  }
  Trace t;
  const Vec3 n0{1, 0, 0};
  for (int k = 0; k < steps; ++k) {
    const std::size_t i1 = s.index_of(0), i2 = s.index_of(1);
    const Drive d = drive(k);
    s.set_velocity(i1, d.v1);
    s.set_velocity(i2, d.v2);
    s.set_spin(i1, d.w1);
    s.set_spin(i2, d.w2);
    const Vec3 x1 = s.position(i1), x2 = s.position(i2);
    const Vec3 sep = x2 - x1;
    const double dist = norm(sep);
    const Vec3 n = sep * (1 / dist);
    t.max_normal_turn = std::max(t.max_normal_turn, std::acos(std::min(1.0, dot(n, n0))));
    const double g = dist - 2 * kR;
    // contact point in the middle of the overlap: x_c - x1 = (R + g/2) n, x_c - x2 = -(R + g/2) n
    const double l = kR + 0.5 * g;
    const Vec3 V = d.v2 + cross(d.w2, n * -l) - d.v1 - cross(d.w1, n * l);
    Vec3 mc{};
    Vec3 f{};
    if (lin) f = f + lin->force(g, n, V, kDt);
    if (bond) f = f + bond->update(n, V, (d.w2 - d.w1) * kDt, kDt, mc);
    t.f_ref.push_back(f);
    t.m_ref.push_back(cross(n * -l, f) + mc);
    s.step();
    const std::size_t j2 = s.index_of(1);
    const double m = s.mass(j2), inertia = 0.4 * m * kR * kR;
    t.f_engine.push_back((s.velocity(j2) - d.v2) * (m / kDt));
    t.m_engine.push_back((s.spin(j2) - d.w2) * (inertia / kDt));
  }
  return t;
}

double max_norm(const std::vector<Vec3>& v) {
  double m = 0;
  for (const Vec3& x : v) m = std::max(m, norm(x));
  return m;
}

void expect_same(const Trace& t, const char* what) {
  // a turn theta moves the shear force by theta |F_s| <= theta max|F|: within the tolerance
  EXPECT_LT(t.max_normal_turn, kTol) << what;
  const double fs = std::max(max_norm(t.f_ref), 1e-30), ms = std::max(max_norm(t.m_ref), 1e-30);
  ASSERT_GT(max_norm(t.f_ref), 0) << what << ": the script loads nothing";
  for (std::size_t k = 0; k < t.f_ref.size(); ++k) {
    ASSERT_LT(norm(t.f_engine[k] - t.f_ref[k]), kTol * fs)
        << what << ", step " << k << ": engine (" << t.f_engine[k].x << ", " << t.f_engine[k].y
        << ", " << t.f_engine[k].z << ") N, PFC (" << t.f_ref[k].x << ", " << t.f_ref[k].y
        << ", " << t.f_ref[k].z << ") N";
    ASSERT_LT(norm(t.m_engine[k] - t.m_ref[k]), kTol * ms) << what << ", moment, step " << k;
  }
}

PfcLinear reference_linear(const LinearContactParams& c, double r_area, double length, double mc) {
  PfcLinear l;
  l.kn = kPi * r_area * r_area * c.effective_modulus_pa / length;  // deformability: A E*/L
  l.ks = l.kn / c.stiffness_ratio;
  l.mu = c.friction;
  l.cn = 2 * c.normal_damping_ratio * std::sqrt(mc * l.kn);
  l.cs = 2 * c.shear_damping_ratio * std::sqrt(mc * l.ks);
  l.dp_mode = c.dashpot_mode;
  return l;
}

double ball_mass() { return kRho * 4.0 / 3 * kPi * kR * kR * kR; }

// PFC's bond geometry and stiffnesses for two balls of radius kR (deformability method).
PfcBond reference_bond(const ParallelBondParams& b) {
  PfcBond r;
  const double rb = b.radius_multiplier * kR, knb = b.effective_modulus_pa / (2 * kR);
  const double ksb = knb / b.stiffness_ratio;
  r.area = kPi * rb * rb;
  r.inertia = kPi * rb * rb * rb * rb / 4;
  r.polar = 2 * r.inertia;
  r.radius = rb;
  r.kn_a = knb * r.area;
  r.ks_a = ksb * r.area;
  r.kn_i = knb * r.inertia;
  r.ks_j = ksb * r.polar;
  r.sigma_c = b.tensile_strength_pa;
  r.coh = b.cohesion_pa;
  r.mcf = b.moment_factor;
  return r;
}

// Approach at 5 mm/s into an overlap of 0.3 R, hold, shear by equal spins into slip, reverse the
// shear, then separate at 5 mm/s until the balls part: every part of the linear law, for one
// dashpot mode.
Drive linear_script(int k) {
  const double u = 0.005, w = 4;  // m/s, rad/s (2 w R = 20 mm/s of shear at the contact)
  Drive d;
  if (k < 150) {
    d.v2 = {-u, 0, 0};  // approach: 150 steps x 2e-6 s x 5 mm/s = 1.5 um
  } else if (k < 300) {
    d.w1 = d.w2 = {0, 0, w};  // shear along -y at the contact, growing into slip
  } else if (k < 450) {
    d.w1 = d.w2 = {0, 0, -w};  // reversed
  } else {
    d.v2 = {u, 0, 0};  // separate
  }
  return d;
}

}  // namespace

// Ball-ball linear contact in each of PFC's four dashpot modes: approach, hold, slide both ways,
// separate. The script starts at a gap of -0.5 um and approaches by 1.5 um (overlap 2 um, a
// normal force kn 2e-6 = 2 mN); the shear spring reaches mu F_n after F_n mu / (ks w R dt) ~ 50
// steps, so each shear phase slips for most of its 150 steps; the separation unloads and parts
// the balls after ~200 steps (the dashpot's tension is visible in mode 0 and cut in mode 1).
TEST(PfcConformance, LinearBallBallEveryDashpotMode) {
  for (int mode = 0; mode <= 3; ++mode) {
    ModelParams p = base_params();
    p.ball_ball.dashpot_mode = mode;
    const double m = ball_mass();
    PfcLinear ref = reference_linear(p.ball_ball, kR, 2 * kR, m * m / (2 * m));
    const Trace t = run_pair(p, 700, linear_script, -0.5e-6, &ref, nullptr);
    expect_same(t, ("dp_mode " + std::to_string(mode)).c_str());
    // the script reached every regime: compression, slip, and separation (force back to zero)
    EXPECT_GT(max_norm(t.f_ref), 1e-3);
    EXPECT_EQ(norm(t.f_ref.back()), 0.0) << "dp_mode " << mode << ": the balls never parted";
  }
}

// Ball on a plane (PFC ball-facet contact, linear model): r = L = R_ball, m_c = m_ball. The
// plane is z = 0, the ball above it; the same script turned so that the normal is +z. The force
// on the wall (wall_load) is -F_c on the ball, at every step.
TEST(PfcConformance, LinearBallPlaneEveryDashpotMode) {
  for (int mode = 0; mode <= 3; ++mode) {
    ModelParams p = base_params();
    p.ball_wall.dashpot_mode = mode;
    Simulation s(p);
    const std::size_t wall = s.add_wall(make_plane({0, 0, 1}), WallPose{}, WallMotion{}, p.ball_wall);
    s.add_particle({0, 0, kR - 0.5e-6}, kR, kRho);
    PfcLinear ref = reference_linear(p.ball_wall, kR, kR, ball_mass());
    double fmax = 0, worst = 0;
    for (int k = 0; k < 700; ++k) {
      const Drive d = linear_script(k);
      // the script's normal x is the plane's z: v.x -> v.z, and its shear spin w.z -> w.x
      const Vec3 v{0, 0, d.v2.x}, w{d.w2.z, 0, 0};
      const std::size_t i = s.index_of(0);
      s.set_velocity(i, v);
      s.set_spin(i, w);
      const Vec3 x = s.position(i);
      const Vec3 n{0, 0, 1};  // wall = piece 1, n from the wall point into the ball
      const double g = x.z - kR;
      // contact point p + (g/2) n (docs/models.md): lever from the ball centre -(R + g/2) n
      const Vec3 V = v + cross(w, n * -(kR + 0.5 * g));
      const Vec3 f_ball = ref.force(g, n, V, kDt);
      s.step();
      const Vec3 f_wall = s.wall_load(wall, {0, 0, 0}).force;
      fmax = std::max(fmax, norm(f_ball));
      worst = std::max(worst, norm(f_wall + f_ball));
    }
    EXPECT_GT(fmax, 1e-3) << "dp_mode " << mode;
    EXPECT_LT(worst, kTol * fmax) << "dp_mode " << mode;
  }
}

// A bonded pair (linear parallel bond beside the linear contact, PFC linearpbond): pulled into a
// gap and into tension, pushed back into compression, then bent (opposite spins about z), twisted
// (opposite spins about the normal) and sheared (equal spins), each reversed, with the linear
// contact acting only while the balls overlap. Strengths high enough that nothing breaks here.
TEST(PfcConformance, ParallelBondTensionGapBendTwistShear) {
  ModelParams p = base_params();
  p.bond.effective_modulus_pa = 2.5e7;  // Table 1
  p.bond.stiffness_ratio = 2.0;
  p.bond.radius_multiplier = 0.8;
  p.bond.tensile_strength_pa = 1e12;
  p.bond.cohesion_pa = 1e12;
  p.bond.moment_factor = 1.0;
  const double m = ball_mass();
  PfcLinear lin = reference_linear(p.ball_ball, kR, 2 * kR, m / 2);
  PfcBond bond = reference_bond(p.bond);
  auto script = [](int k) {
    const double u = 0.002, w = 0.3;
    Drive d;
    const int phase = k / 100;
    const double sgn = phase % 2 == 0 ? 1.0 : -1.0;
    switch (phase) {
      case 0: d.v2 = {u, 0, 0}; break;                   // into a gap: tension
      case 1: case 2: d.v2 = {-u, 0, 0}; break;          // back and into overlap
      case 3: case 4: d.w1 = {0, 0, -w * sgn}; d.w2 = {0, 0, w * sgn}; break;  // bend
      case 5: case 6: d.w1 = {-w * sgn, 0, 0}; d.w2 = {w * sgn, 0, 0}; break;  // twist
      default: d.w1 = d.w2 = {0, w * sgn, 0}; break;     // shear along z
    }
    return d;
  };
  const Trace t = run_pair(p, 900, script, -0.1e-6, &lin, &bond);
  expect_same(t, "bonded pair");
  EXPECT_EQ(bond.state, 3);
}

// The same bonded pair with the dashpots kept while it is apart (the named option for a point
// PFC's documentation leaves open): both dashpot modes that differ in tension. The option must
// change the forces (the script pulls the pair apart at 2 mm/s), so the test cannot pass by the
// option doing nothing.
TEST(PfcConformance, ParallelBondDashpotsWhileApart) {
  for (int mode : {0, 1}) {
    ModelParams p = base_params();
    p.ball_ball.dashpot_mode = mode;
    p.bond.effective_modulus_pa = 2.5e7;
    p.bond.tensile_strength_pa = 1e12;
    p.bond.cohesion_pa = 1e12;
    p.bond.dashpots_while_apart = true;
    const double m = ball_mass();
    PfcLinear lin = reference_linear(p.ball_ball, kR, 2 * kR, m / 2);
    lin.dashpots_apart = true;
    PfcBond bond = reference_bond(p.bond);
    auto script = [](int k) {
      const double u = 0.002, w = 0.3;
      Drive d;
      if (k < 100) d.v2 = {u, 0, 0};                        // into a gap, separating
      else if (k < 150) d.v2 = {-u, 0, 0};                  // closing, still apart
      else d.w1 = d.w2 = {0, w, 0};                         // sheared while apart
      return d;
    };
    const Trace t = run_pair(p, 250, script, -0.1e-6, &lin, &bond);
    expect_same(t, mode == 0 ? "dashpots while apart, dp_mode 0" : "dp_mode 1");
    p.bond.dashpots_while_apart = false;
    PfcLinear lin_off = reference_linear(p.ball_ball, kR, 2 * kR, m / 2);
    PfcBond bond_off = reference_bond(p.bond);
    const Trace off = run_pair(p, 250, script, -0.1e-6, &lin_off, &bond_off);
    double diff = 0;
    for (std::size_t k = 0; k < t.f_engine.size(); ++k)
      diff = std::max(diff, norm(t.f_engine[k] - off.f_engine[k]));
    EXPECT_GT(diff, 100 * kTol * max_norm(t.f_ref)) << "dp_mode " << mode << ": no effect";
  }
}

// The bond breaks at PFC's strength: sigma-bar = F_n/A + beta-bar |M_b| R/I reaching pb_ten in
// tension with bending (bend first, then pull), and tau-bar = |F_s|/A + beta-bar |M_t| R/J
// reaching pb_coh in shear with twist; the step and the released load agree with the reference.
TEST(PfcConformance, ParallelBondBreaksAtPfcStrength) {
  for (const bool tension : {true, false}) {
    ModelParams p = base_params();
    p.ball_ball.normal_damping_ratio = 0;
    p.ball_ball.shear_damping_ratio = 0;
    p.bond.effective_modulus_pa = 2.5e7;
    p.bond.tensile_strength_pa = tension ? 2e4 : 1e12;
    p.bond.cohesion_pa = tension ? 1e12 : 2e4;
    const double m = ball_mass();
    PfcLinear lin = reference_linear(p.ball_ball, kR, 2 * kR, m / 2);
    PfcBond bond = reference_bond(p.bond);
    auto script = [tension](int k) {
      Drive d;
      const double w = 2.0, u = 0.01;
      if (k < 100) {
        // bend (tension) or twist (shear) first
        if (tension) {
          d.w1 = {0, 0, -w};
          d.w2 = {0, 0, w};
        } else {
          d.w1 = {-w, 0, 0};
          d.w2 = {w, 0, 0};
        }
      } else if (tension) {
        d.v2 = {u, 0, 0};
      } else {
        d.w1 = d.w2 = {0, 0, w};
      }
      return d;
    };
    const Trace t = run_pair(p, 3000, script, 0.0, &lin, &bond);
    expect_same(t, tension ? "tension break" : "shear break");
    EXPECT_EQ(bond.state, tension ? 1 : 2) << "the script did not break the bond";
  }
}
