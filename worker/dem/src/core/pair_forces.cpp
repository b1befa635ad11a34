// The ball-ball contact pass: one parallel loop over the Verlet pairs, each writing its own
// force slot (no atomics; the per-particle gather in integrate.cpp sums in a fixed order).
#include <cmath>
#include <cstdint>
#include <numbers>

#include "contact/frame.h"
#include "contact/linear.h"
#include "contact/parallel_bond.h"
#include "contact/rolling.h"
#include "core/state.h"

namespace furrow::dem::detail {
namespace {

template <bool kBonds, bool kRoll, bool kEnergy>
void pair_kernel(Impl& s) {
  const Particles& P = s.p;
  Pairs& C = s.pairs;
  const double* x = P.pos.data();
  const double* v = P.vel.data();
  const double* w = P.spin.data();
  const double* rad = P.radius.data();
  const double* mass = P.mass.data();
  const std::uint32_t* pi = C.i.data();
  const std::uint32_t* pj = C.j.data();
  double* shear = C.shear.data();
  double* normal = C.normal.data();
  double* roll = C.roll.data();
  double* fo = C.f.data();
  double* tio = C.ti.data();
  double* tjo = C.tj.data();
  std::uint8_t* active = C.active.data();
  const std::int32_t* bond_of = C.bond.data();
  Bond* bonds = s.bonds.data();
  const ModelParams& mp = s.params;
  const LinearContactParams& bb = mp.ball_ball;
  const double pi_e = std::numbers::pi * bb.effective_modulus_pa;
  const double inv_kr = 1.0 / bb.stiffness_ratio;
  const double dt = s.dt;
  const double mu_r = mp.rolling.coefficient, eta_r = mp.rolling.damping_ratio;
  const std::int64_t np = static_cast<std::int64_t>(C.size());

#pragma omp parallel for schedule(static)
  for (std::int64_t p = 0; p < np; ++p) {
    const std::uint32_t i = pi[p], j = pj[p];
    const Vec3 d{x[3 * j] - x[3 * i], x[3 * j + 1] - x[3 * i + 1], x[3 * j + 2] - x[3 * i + 2]};
    const double d2 = dot(d, d);
    const double ri = rad[i], rj = rad[j], rs = ri + rj;
    bool bonded = false;
    std::int32_t b = -1;
    if constexpr (kBonds) {
      b = bond_of[p];
      bonded = b >= 0 && bonds[b].state == 3;
    }
    if (d2 >= rs * rs && !bonded) {
      if (active[p]) {
        active[p] = 0;
        for (int k = 0; k < 3; ++k) shear[3 * p + k] = normal[3 * p + k] = 0;
        if constexpr (kRoll)
          for (int k = 0; k < 3; ++k) roll[3 * p + k] = 0;
        if constexpr (kEnergy) C.e_fric[p] = C.e_dash[p] = 0;
      }
      continue;
    }
    active[p] = 1;
    const double dist = std::sqrt(d2);
    const Vec3 n = d / dist;
    const double g = dist - rs;
    const double li = ri + 0.5 * g, lj = rj + 0.5 * g;
    const Vec3 wi{w[3 * i], w[3 * i + 1], w[3 * i + 2]};
    const Vec3 wj{w[3 * j], w[3 * j + 1], w[3 * j + 2]};
    const Vec3 dv{v[3 * j] - v[3 * i], v[3 * j + 1] - v[3 * i + 1], v[3 * j + 2] - v[3 * i + 2]};
    // V = v2 + w2 x (xc - x2) - v1 - w1 x (xc - x1), xc - x1 = li n, xc - x2 = -lj n
    const Vec3 vrel = dv - cross(wi * li + wj * lj, n);
    const double vn = dot(vrel, n);
    const Vec3 vs = vrel - n * vn;
    const Vec3 n_old{normal[3 * p], normal[3 * p + 1], normal[3 * p + 2]};
    const FrameRotation rot(n_old, n, 0.5 * dot(wi + wj, n) * dt);
    normal[3 * p] = n.x;
    normal[3 * p + 1] = n.y;
    normal[3 * p + 2] = n.z;

    Vec3 force{}, mc{};
    double e_fric = 0, e_dash = 0;
    if (g < 0) {
      const double mi = mass[i], mj = mass[j];
      const double rmin = ri < rj ? ri : rj;
      const LinearLaw law = make_linear_law(pi_e, rmin, rs, inv_kr, mi * mj / (mi + mj), bb.friction,
                                            bb.normal_damping_ratio, bb.shear_damping_ratio,
                                            mp.rate_damping_per_m_s, bb.dashpot_mode);
      Vec3 fs = rot.apply_in_plane({shear[3 * p], shear[3 * p + 1], shear[3 * p + 2]});
      const LinearOut lo = linear_contact<kEnergy>(law, g, n, vn, vs, fs, dt);
      shear[3 * p] = fs.x;
      shear[3 * p + 1] = fs.y;
      shear[3 * p + 2] = fs.z;
      force = lo.force;
      e_fric = lo.e_fric;
      e_dash = lo.e_dash;
      if constexpr (kRoll) {
        const double r_r = ri * rj / rs;
        const double i_r = 1.0 / (1.0 / (1.4 * mi * ri * ri) + 1.0 / (1.4 * mj * rj * rj));
        const RollingLaw rl = make_rolling_law(mu_r, eta_r, law.kn, r_r, i_r);
        Vec3 mk = rot.apply({roll[3 * p], roll[3 * p + 1], roll[3 * p + 2]});
        mc += rolling_moment(rl, lo.fn_linear, n, (wj - wi) * dt, mk, dt);
        roll[3 * p] = mk.x;
        roll[3 * p + 1] = mk.y;
        roll[3 * p + 2] = mk.z;
      }
    } else {
      for (int k = 0; k < 3; ++k) shear[3 * p + k] = 0;
      if constexpr (kRoll)
        for (int k = 0; k < 3; ++k) roll[3 * p + k] = 0;
    }
    if constexpr (kBonds) {
      if (bonded) {
        const BondOut bo = bond_update(bonds[b], rot, n, vn, vs, (wj - wi) * dt, dt);
        force += bo.force;
        mc += bo.moment;
      }
    }
    const Vec3 nf = cross(n, force);
    const Vec3 ti = -(nf * li) - mc;
    const Vec3 tj = mc - nf * lj;
    fo[3 * p] = force.x;
    fo[3 * p + 1] = force.y;
    fo[3 * p + 2] = force.z;
    tio[3 * p] = ti.x;
    tio[3 * p + 1] = ti.y;
    tio[3 * p + 2] = ti.z;
    tjo[3 * p] = tj.x;
    tjo[3 * p + 1] = tj.y;
    tjo[3 * p + 2] = tj.z;
    if constexpr (kEnergy) {
      C.e_fric[p] = e_fric;
      C.e_dash[p] = e_dash;
    }
  }
}

template <bool kBonds, bool kRoll>
void dispatch_energy(Impl& s) {
  if (s.params.track_energy)
    pair_kernel<kBonds, kRoll, true>(s);
  else
    pair_kernel<kBonds, kRoll, false>(s);
}

}  // namespace

void Impl::pair_forces() {
  const bool with_bonds = !bonds.empty();
  const bool with_roll = params.rolling.coefficient > 0;
  if (with_bonds) {
    if (with_roll)
      dispatch_energy<true, true>(*this);
    else
      dispatch_energy<true, false>(*this);
  } else {
    if (with_roll)
      dispatch_energy<false, true>(*this);
    else
      dispatch_energy<false, false>(*this);
  }
  if (params.track_energy) {
    // fixed order: deterministic for any thread count
    double ef = 0, ed = 0;
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      if (!pairs.active[p]) continue;
      ef += pairs.e_fric[p];
      ed += pairs.e_dash[p];
    }
    energy.dissipated_friction += ef;
    energy.dissipated_dashpots += ed;
  }
}

}  // namespace furrow::dem::detail
