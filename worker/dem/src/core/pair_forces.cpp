// The ball-ball contact pass: one parallel loop over the Verlet pairs, each writing its own
// force slot (no atomics; the per-particle gather in integrate.cpp sums in a fixed order).
#include <algorithm>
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

// kUniform: every particle has the same radius and mass (Impl::uniform_), so the ball-ball law is
// one set of constants, computed once here with the same expressions (the same bits) as per pair.
template <bool kBonds, bool kRoll, bool kEnergy, bool kUniform>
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
  double* hist = C.hist.data();
  double* roll = C.roll.data();
  double* slot = C.slot.data();
  const std::uint32_t* sec_pos = C.second_pos.data();
  std::uint8_t* active = C.active.data();
  const std::int32_t* bond_of = C.bond.data();
  Bond* bonds = s.bonds.data();
  const ModelParams& mp = s.params;
  const LinearContactParams& bb = mp.ball_ball;
  const double pi_e = std::numbers::pi * bb.effective_modulus_pa;
  const double inv_kr = 1.0 / bb.stiffness_ratio;
  const double sqrt_inv_kr = std::sqrt(inv_kr);
  const double dt = s.dt;
  const double mu_r = mp.rolling.coefficient, eta_r = mp.rolling.damping_ratio;
  const std::int64_t n = static_cast<std::int64_t>(P.size());
  const std::uint32_t* first = C.first.data();
  double* acc = C.acc.data();
  (void)pi;
  LinearLaw law0{};
  double r0 = 0, rs0 = 0;
  if constexpr (kUniform) {
    r0 = rad[0];
    rs0 = r0 + r0;
    const double m0 = mass[0];
    law0 = make_linear_law(pi_e, r0, rs0, inv_kr, sqrt_inv_kr, m0 * m0 / (m0 + m0), bb.friction,
                           bb.normal_damping_ratio, bb.shear_damping_ratio, mp.rate_damping_per_m_s,
                           bb.dashpot_mode);
  }

  // Over particles: particle i owns the pairs (i, j > i); their reaction on i is summed here in
  // pair order (fixed), the action on j goes to the pair's slot for the gather. Most Verlet pairs
  // do not touch: a cheap first pass over a chunk of i's pairs keeps the touching (or bonded)
  // ones in a short list, then the force pass runs over that list only, in the same pair order.
  constexpr std::uint32_t kChunk = 64;
#pragma omp parallel for schedule(static)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    const std::uint32_t i = static_cast<std::uint32_t>(ii);
    // i's own values, loaded once (the stores below could alias them for the compiler)
    const double xi0 = x[3 * i], xi1 = x[3 * i + 1], xi2 = x[3 * i + 2];
    const Vec3 wi{w[3 * i], w[3 * i + 1], w[3 * i + 2]};
    const Vec3 vi{v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    const double ri = kUniform ? r0 : rad[i];
    const double mi = mass[i];
    Vec3 f_i{}, t_i{};
    std::uint32_t list[kChunk];
    for (std::uint32_t p0 = first[i]; p0 < first[i + 1]; p0 += kChunk) {
      const std::uint32_t p1 = std::min(first[i + 1], p0 + kChunk);
      std::uint32_t m = 0;
      for (std::uint32_t p = p0; p < p1; ++p) {
        const std::uint32_t j = pj[p];
        const double dx = x[3 * j] - xi0, dy = x[3 * j + 1] - xi1, dz = x[3 * j + 2] - xi2;
        const double d2 = dx * dx + dy * dy + dz * dz;
        const double rs = kUniform ? rs0 : ri + rad[j];
        bool keep = d2 < rs * rs;
        if constexpr (kBonds) {
          const std::int32_t b = bond_of[p];
          keep = keep || (b >= 0 && bonds[b].state == 3);
        }
        list[m] = p;
        m += keep ? 1u : 0u;
        if (!keep && active[p]) {
          active[p] = 0;
          for (int k = 0; k < 6; ++k) hist[6 * p + k] = slot[6 * sec_pos[p] + k] = 0;
          if constexpr (kRoll)
            for (int k = 0; k < 3; ++k) roll[3 * p + k] = 0;
          if constexpr (kEnergy) C.e_fric[p] = C.e_dash[p] = 0;
        }
      }
      for (std::uint32_t e = 0; e < m; ++e) {
        const std::uint32_t p = list[e];
        const std::uint32_t j = pj[p];
        const Vec3 d{x[3 * j] - xi0, x[3 * j + 1] - xi1, x[3 * j + 2] - xi2};
        const double d2 = dot(d, d);
        const double rj = kUniform ? r0 : rad[j];
        const double rs = kUniform ? rs0 : ri + rj;
        bool bonded = false;
        std::int32_t b = -1;
        if constexpr (kBonds) {
          b = bond_of[p];
          bonded = b >= 0 && bonds[b].state == 3;
        }
        if (!active[p]) active[p] = 1;
        const double dist = std::sqrt(d2);
        const Vec3 n = d * (1.0 / dist);  // one division, not three
        const double g = dist - rs;
        const double li = ri + 0.5 * g, lj = rj + 0.5 * g;
        const Vec3 wj{w[3 * j], w[3 * j + 1], w[3 * j + 2]};
        const Vec3 dv{v[3 * j] - vi.x, v[3 * j + 1] - vi.y, v[3 * j + 2] - vi.z};
        // V = v2 + w2 x (xc - x2) - v1 - w1 x (xc - x1), xc - x1 = li n, xc - x2 = -lj n
        const Vec3 vrel = dv - cross(wi * li + wj * lj, n);
        const double vn = dot(vrel, n);
        const Vec3 vs = vrel - n * vn;
        double* h = hist + 6 * p;
        const Vec3 n_old{h[3], h[4], h[5]};
        const FrameRotation rot(n_old, n, 0.5 * dot(wi + wj, n) * dt);
        h[3] = n.x;
        h[4] = n.y;
        h[5] = n.z;

        Vec3 force{}, mc{};
        double e_fric = 0, e_dash = 0;
        if (g < 0) {
          const double mj = mass[j];
          LinearLaw law = law0;
          if constexpr (!kUniform) {
            const double rmin = ri < rj ? ri : rj;
            law = make_linear_law(pi_e, rmin, rs, inv_kr, sqrt_inv_kr, mi * mj / (mi + mj),
                                  bb.friction, bb.normal_damping_ratio, bb.shear_damping_ratio,
                                  mp.rate_damping_per_m_s, bb.dashpot_mode);
          }
          Vec3 fs = rot.apply_in_plane({h[0], h[1], h[2]});
          const LinearOut lo = linear_contact<kEnergy>(law, g, n, vn, vs, fs, dt);
          h[0] = fs.x;
          h[1] = fs.y;
          h[2] = fs.z;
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
          for (int k = 0; k < 3; ++k) h[k] = 0;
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
        f_i -= force;
        t_i += ti;
        double* o = slot + 6 * sec_pos[p];
        o[0] = force.x;
        o[1] = force.y;
        o[2] = force.z;
        o[3] = tj.x;
        o[4] = tj.y;
        o[5] = tj.z;
        if constexpr (kEnergy) {
          C.e_fric[p] = e_fric;
          C.e_dash[p] = e_dash;
        }
      }
    }
    double* a = acc + 6 * i;
    a[0] = f_i.x;
    a[1] = f_i.y;
    a[2] = f_i.z;
    a[3] = t_i.x;
    a[4] = t_i.y;
    a[5] = t_i.z;
  }
}

template <bool kBonds, bool kRoll, bool kEnergy>
void dispatch_uniform(Impl& s) {
  if (s.uniform_)
    pair_kernel<kBonds, kRoll, kEnergy, true>(s);
  else
    pair_kernel<kBonds, kRoll, kEnergy, false>(s);
}

template <bool kBonds, bool kRoll>
void dispatch_energy(Impl& s) {
  if (s.params.track_energy)
    dispatch_uniform<kBonds, kRoll, true>(s);
  else
    dispatch_uniform<kBonds, kRoll, false>(s);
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
