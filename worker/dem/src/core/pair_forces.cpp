// The ball-ball contact pass: one parallel loop over the Verlet pairs, each writing its own
// force slot (no atomic sums; the per-particle gather in integrate.cpp sums in a fixed order).
// With sleeping soil the pass also sets per-ball "stirred" flags, each only ever to 1.
#include <omp.h>

#include <algorithm>
#include <atomic>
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

// The touching (or bonded) contacts of a stretch of particles, gathered into per-lane arrays
// (structure of arrays) so that the contact law runs over them in SIMD lanes. 32 lanes: the
// block (~15 KB; ~22 KB with its bonds) stays in L1 beside the particle data.
constexpr std::uint32_t kBlock = 32;

// The parallel bonds of a block's lanes, gathered (structure of arrays) so that the bond law runs
// in SIMD lanes too: state, then constants; a lane without an intact bond holds neutral values
// (zeros, unit divisors) whose result is discarded.
struct alignas(64) BondLanes {
  double on[kBlock];  // 1: an intact bond
  double fn[kBlock], fs[3][kBlock], mt[3][kBlock], mb[3][kBlock];
  double kn_a[kBlock], ks_a[kBlock], kn_i[kBlock], ks_j[kBlock];
  double area[kBlock], radius[kBlock], inertia[kBlock], polar[kBlock];
  double tensile[kBlock], cohesion[kBlock], tan_phi[kBlock], mcf[kBlock];
  double broke[kBlock];  // out: 0 intact, 1 broken in tension, 2 in shear
};

// What a lane without an intact bond gathers: no load, unit divisors (its result is discarded).
constexpr Bond make_no_bond() {
  Bond b;
  b.area = b.inertia = b.polar = 1;
  return b;
}
constexpr Bond kNoBond = make_no_bond();

struct alignas(64) Block {
  // inputs, gathered
  std::uint32_t pair[kBlock], i[kBlock];
  double dx[kBlock], dy[kBlock], dz[kBlock];     // x_j - x_i
  double dvx[kBlock], dvy[kBlock], dvz[kBlock];  // v_j - v_i
  double wix[kBlock], wiy[kBlock], wiz[kBlock], wjx[kBlock], wjy[kBlock], wjz[kBlock];
  double h[6][kBlock];                     // carried shear force, normal at the last step
  double ri[kBlock], rj[kBlock], mi[kBlock], mj[kBlock];  // only with mixed sizes or rolling
  // outputs
  double nx[kBlock], ny[kBlock], nz[kBlock], li[kBlock], lj[kBlock], g[kBlock];
  double vn[kBlock], vsx[kBlock], vsy[kBlock], vsz[kBlock];
  double kx[kBlock], ky[kBlock], kz[kBlock], c[kBlock], inv_1pc[kBlock], tc[kBlock], ts[kBlock];
  double kn[kBlock], fn_linear[kBlock];  // for rolling
  double fx[kBlock], fy[kBlock], fz[kBlock], sx[kBlock], sy[kBlock], sz[kBlock];
  double mx[kBlock], my[kBlock], mz[kBlock];  // contact moment (rolling, bond), on j
  double tix[kBlock], tiy[kBlock], tiz[kBlock], tjx[kBlock], tjy[kBlock], tjz[kBlock];
  double e_fric[kBlock], e_dash[kBlock];
  double exact[kBlock];  // 1: the frame rotation's series were out of range: lane redone exactly
  double bonded[kBlock];  // 1: an intact bond (Pairs::bonded)
  BondLanes bond;        // the lanes' parallel bonds (bonded soil without rolling)
  // this thread's free places (PlaceArray::pools), and the new contacts that found a pool empty:
  // their pair and their values, given places after the pass (Pairs::overflow_*)
  std::vector<std::uint32_t>* history_pool = nullptr;
  std::vector<std::uint32_t>* slot_pool = nullptr;
  std::vector<std::uint32_t>* overflow_pair = nullptr;
  std::vector<double>* overflow_values = nullptr;
};

// Constants of the ball-ball law for one pass.
struct LawConsts {
  LinearLaw law0;  // the uniform case's law (every contact the same)
  double r0 = 0, rs0 = 0;
  double pi_e = 0, inv_kr = 0, sqrt_inv_kr = 0;
  double friction = 0, beta_n = 0, beta_s = 0, rate = 0;
  int dp_mode = 0;
  double dt = 0;
  bool bond_dashpots_apart = false;  // ParallelBondParams::dashpots_while_apart
};

// One contact: geometry, frame rotation, linear law, torques (the moment-free part when
// kMoment is false). The same expressions in the same order for every lane, so that a lane
// gives the same bits whether it runs in a SIMD loop or alone.
template <bool kExact, bool kMoment, bool kEnergy, bool kUniform>
[[gnu::always_inline]] inline void contact_lane(Block& B, std::uint32_t e, const LawConsts& K) {
  const Vec3 d{B.dx[e], B.dy[e], B.dz[e]};
  const double d2 = dot(d, d);
  const double ri = kUniform ? K.r0 : B.ri[e];
  const double rj = kUniform ? K.r0 : B.rj[e];
  const double rs = kUniform ? K.rs0 : ri + rj;
  const double dist = std::sqrt(d2);
  const Vec3 n = d * (1.0 / dist);  // one division, not three
  const double g = dist - rs;
  const double li = ri + 0.5 * g, lj = rj + 0.5 * g;
  const Vec3 wi{B.wix[e], B.wiy[e], B.wiz[e]}, wj{B.wjx[e], B.wjy[e], B.wjz[e]};
  const Vec3 dv{B.dvx[e], B.dvy[e], B.dvz[e]};
  // V = v2 + w2 x (xc - x2) - v1 - w1 x (xc - x1), xc - x1 = li n, xc - x2 = -lj n
  const Vec3 vrel = dv - cross(wi * li + wj * lj, n);
  const double vn = dot(vrel, n);
  const Vec3 vs = vrel - n * vn;
  const Vec3 n_old{B.h[3][e], B.h[4][e], B.h[5][e]};
  const double twist = 0.5 * dot(wi + wj, n) * K.dt;
  FrameRotation rot = FrameRotation::series(n_old, n, twist);
  if constexpr (kExact) {
    rot.refine(twist);
  } else {
    B.exact[e] = rot.in_series_range(twist) ? 0.0 : 1.0;
  }
  LinearLaw law = K.law0;
  if constexpr (!kUniform) {
    const double mi = B.mi[e], mj = B.mj[e];
    const double rmin = ri < rj ? ri : rj;
    law = make_linear_law(K.pi_e, rmin, rs, K.inv_kr, K.sqrt_inv_kr, mi * mj / (mi + mj),
                          K.friction, K.beta_n, K.beta_s, K.rate, K.dp_mode);
  }
  Vec3 fs = rot.apply_in_plane({B.h[0][e], B.h[1][e], B.h[2][e]});
  const LinearOut lo = linear_contact<kEnergy>(law, g, n, vn, vs, fs, K.dt);
  // g >= 0 only for a bonded pair apart (or a pair at exactly the touching distance): no
  // contact force, no shear history
  const bool touch = g < 0;
  Vec3 force{touch ? lo.force.x : 0.0, touch ? lo.force.y : 0.0, touch ? lo.force.z : 0.0};
  double e_dash_apart = 0;
  if constexpr (kMoment) {
    if (K.bond_dashpots_apart) {
      // a bonded pair apart: the dashpots alone (no spring, no shear history; dp_mode 1 / 3:
      // no tensile normal total)
      const double approach = vn < 0 ? -vn : 0.0;
      double fnd = -(law.cn + law.cn_per_speed * approach) * vn;
      fnd = ((law.dp_mode & 1) != 0) & (fnd < 0) ? 0.0 : fnd;
      const Vec3 fa = n * fnd - vs * law.cs;
      const bool on = (B.bonded[e] != 0) & !touch;
      force = {on ? fa.x : force.x, on ? fa.y : force.y, on ? fa.z : force.z};
      if constexpr (kEnergy) e_dash_apart = on ? -(fnd * vn - dot(vs, vs) * law.cs) * K.dt : 0.0;
    }
  }
  B.sx[e] = touch ? fs.x : 0.0;
  B.sy[e] = touch ? fs.y : 0.0;
  B.sz[e] = touch ? fs.z : 0.0;
  B.nx[e] = n.x;
  B.ny[e] = n.y;
  B.nz[e] = n.z;
  B.g[e] = g;
  B.fx[e] = force.x;
  B.fy[e] = force.y;
  B.fz[e] = force.z;
  if constexpr (kEnergy) {
    B.e_fric[e] = touch ? lo.e_fric : 0.0;
    B.e_dash[e] = touch ? lo.e_dash : e_dash_apart;
  }
  if constexpr (kMoment) {
    // rolling and bonds run after this loop, per lane, with these
    B.li[e] = li;
    B.lj[e] = lj;
    B.vn[e] = vn;
    B.vsx[e] = vs.x;
    B.vsy[e] = vs.y;
    B.vsz[e] = vs.z;
    B.kx[e] = rot.k.x;
    B.ky[e] = rot.k.y;
    B.kz[e] = rot.k.z;
    B.c[e] = rot.c;
    B.inv_1pc[e] = rot.inv_1pc;
    B.tc[e] = rot.tc;
    B.ts[e] = rot.ts;
    B.kn[e] = law.kn;
    B.fn_linear[e] = lo.fn_linear;
  } else {
    const Vec3 nf = cross(n, force);
    // mc = 0: -(nf li) - 0 is -(nf li) bit for bit, 0 - nf lj is not -(nf lj) (signed zeros)
    const Vec3 ti = -(nf * li);
    const Vec3 tj = Vec3{} - nf * lj;
    B.tix[e] = ti.x;
    B.tiy[e] = ti.y;
    B.tiz[e] = ti.z;
    B.tjx[e] = tj.x;
    B.tjy[e] = tj.y;
    B.tjz[e] = tj.z;
  }
}

// A lane's force on j and the two torques, stored: the contact's arm torques plus the contact
// moment mc (rolling, bond) on j, its reaction on i. One home for the expressions, so that the
// bond lanes and the per-lane path give the same bits.
[[gnu::always_inline]] inline void store_lane_load(Block& B, std::uint32_t e, const Vec3& n,
                                                   const Vec3& force, const Vec3& mc) {
  const Vec3 nf = cross(n, force);
  const Vec3 ti = -(nf * B.li[e]) - mc;
  const Vec3 tj = mc - nf * B.lj[e];
  B.fx[e] = force.x;
  B.fy[e] = force.y;
  B.fz[e] = force.z;
  B.tix[e] = ti.x;
  B.tiy[e] = ti.y;
  B.tiz[e] = ti.z;
  B.tjx[e] = tj.x;
  B.tjy[e] = tj.y;
  B.tjz[e] = tj.z;
}

// One lane's bond (bonded soil without rolling): bond_step on the gathered load, the bond's
// force and moment added to the lane's contact force, the torques, and the new load (zero once
// broken) back into the lanes. The same expressions as the per-lane path in pair_kernel
// (bond_step, store_lane_load), so the same bits. A function of its own, as contact_lane:
// inlined into the SIMD loop after OpenMP's lowering, its locals stay registers instead of
// per-lane arrays (which stop the vectoriser).
// kShared: every bond has the constants `k0` (Impl::bonds_share_consts_), not gathered per lane.
template <bool kShared>
[[gnu::always_inline]] inline void bond_lane(Block& B, std::uint32_t e, double dt,
                                             const BondConsts& k0) {
  BondLanes& L = B.bond;
  const Vec3 nn{B.nx[e], B.ny[e], B.nz[e]};
  const FrameRotation rot(nn, {B.kx[e], B.ky[e], B.kz[e]}, B.c[e], B.inv_1pc[e], B.tc[e],
                          B.ts[e]);
  const Vec3 dth{(B.wjx[e] - B.wix[e]) * dt, (B.wjy[e] - B.wiy[e]) * dt,
                 (B.wjz[e] - B.wiz[e]) * dt};
  const Vec3 vs{B.vsx[e], B.vsy[e], B.vsz[e]};
  double fn = L.fn[e];
  Vec3 fs{L.fs[0][e], L.fs[1][e], L.fs[2][e]}, mt{L.mt[0][e], L.mt[1][e], L.mt[2][e]},
      mb{L.mb[0][e], L.mb[1][e], L.mb[2][e]};
  const BondConsts k =
      kShared ? k0
              : BondConsts{L.kn_a[e],    L.ks_a[e],     L.kn_i[e],    L.ks_j[e],
                           L.area[e],    L.radius[e],   L.inertia[e], L.polar[e],
                           L.tensile[e], L.cohesion[e], L.tan_phi[e], L.mcf[e]};
  const double broke = bond_step(fn, fs, mt, mb, k, rot, nn, B.vn[e], vs, dth, dt);
  const bool on = L.on[e] != 0;
  const bool intact = on & (broke == 0);
  // a broken bond releases its load at once (bond_update); without a bond nothing is added
  fn = intact ? fn : 0.0;
  fs = {intact ? fs.x : 0.0, intact ? fs.y : 0.0, intact ? fs.z : 0.0};
  mt = {intact ? mt.x : 0.0, intact ? mt.y : 0.0, intact ? mt.z : 0.0};
  mb = {intact ? mb.x : 0.0, intact ? mb.y : 0.0, intact ? mb.z : 0.0};
  const Vec3 bf = fs - nn * fn, bm = mt + mb;
  const Vec3 f0{B.fx[e], B.fy[e], B.fz[e]};
  const Vec3 fb = f0 + bf, mcb = Vec3{} + bm;
  const Vec3 force{on ? fb.x : f0.x, on ? fb.y : f0.y, on ? fb.z : f0.z};
  const Vec3 mc{on ? mcb.x : 0.0, on ? mcb.y : 0.0, on ? mcb.z : 0.0};
  store_lane_load(B, e, nn, force, mc);
  L.fn[e] = fn;
  L.fs[0][e] = fs.x;
  L.fs[1][e] = fs.y;
  L.fs[2][e] = fs.z;
  L.mt[0][e] = mt.x;
  L.mt[1][e] = mt.y;
  L.mt[2][e] = mt.z;
  L.mb[0][e] = mb.x;
  L.mb[1][e] = mb.y;
  L.mb[2][e] = mb.z;
  L.broke[e] = on ? broke : 0.0;
}

// The pass is compiled three times on x86-64, for the baseline (SSE2: 2 lanes), AVX2 (4 lanes) and
// AVX-512F (8 lanes), and the loader picks the best one the CPU runs (GCC function
// multiversioning). None has FMA (the engine builds with -ffp-contract=off, so no a*b+c is fused),
// so the lanes do the same IEEE operations in the same order and all give the same bits
// (bench/engine/experiments/README.md: the same state hash from each). Off under the
// sanitizers (ifunc resolvers run before their runtime is up).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(FURROW_NO_SIMD_CLONES)
#define FURROW_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define FURROW_SIMD_CLONES
#endif

// kUniform: every particle has the same radius and mass (Impl::uniform_), so the ball-ball law is
// one set of constants, computed once here with the same expressions (the same bits) as per pair.
template <bool kBonds, bool kRoll, bool kEnergy, bool kUniform>
FURROW_SIMD_CLONES void pair_kernel(Impl& s) {
  constexpr bool kMoment = kBonds || kRoll;
  const Particles& P = s.p;
  Pairs& C = s.pairs;
  const double* x = P.pos.data();
  const double* v = P.vel.data();
  const double* w = P.spin.data();
  const double* rad = P.radius.data();
  const double* mass = P.mass.data();
  const std::uint32_t* pj = C.j.data();
  std::uint32_t* place = C.place.data();
  std::uint32_t* slot_of = C.slot.data();
  std::uint32_t* second_slot = C.second_slot.data();
  double* hist = C.history.values.data();
  double* slot = C.slots.values.data();
  double* roll = C.roll.data();
  const std::uint32_t* sec_pos = C.second_pos.data();
  const std::int32_t* bond_of = C.bond.data();
  std::uint8_t* bonded = C.bonded.data();
  Bond* bonds = s.bonds.data();
  double* e_fric_p = C.e_fric.data();
  double* e_dash_p = C.e_dash.data();
  const ModelParams& mp = s.params;
  const LinearContactParams& bb = mp.ball_ball;
  LawConsts K;
  K.pi_e = std::numbers::pi * bb.effective_modulus_pa;
  K.inv_kr = 1.0 / bb.stiffness_ratio;
  K.sqrt_inv_kr = std::sqrt(K.inv_kr);
  K.friction = bb.friction;
  K.beta_n = bb.normal_damping_ratio;
  K.beta_s = bb.shear_damping_ratio;
  K.rate = mp.rate_damping_per_m_s;
  K.dp_mode = bb.dashpot_mode;
  K.bond_dashpots_apart = kBonds && mp.bond.dashpots_while_apart;
  K.dt = s.dt;
  const double dt = s.dt;
  const double mu_r = mp.rolling.coefficient, eta_r = mp.rolling.damping_ratio;
  const std::uint32_t* first = C.first.data();
  double* acc = C.acc.data();
  if constexpr (kUniform) {
    K.r0 = rad[0];
    K.rs0 = K.r0 + K.r0;
    const double m0 = mass[0];
    K.law0 = make_linear_law(K.pi_e, K.r0, K.rs0, K.inv_kr, K.sqrt_inv_kr, m0 * m0 / (m0 + m0),
                             K.friction, K.beta_n, K.beta_s, K.rate, K.dp_mode);
  } else {
    K.law0.mu = bb.friction;
    K.law0.dp_mode = bb.dashpot_mode;
  }

  // Bonded soil without rolling resistance: the bonds and the torques in SIMD lanes too (the
  // bond law is most of a bonded pass). Gather each lane's bond, run bond_step over the block,
  // then write the bonds back and record breaks. The force and moment sums are the same
  // expressions as the per-lane path below, so both give the same bits.
  // With shared constants (uniform soil: the usual case) only the load is gathered; lanes
  // without a bond run on the shared constants and zero load (their result is discarded).
  const bool shared = kBonds && s.bonds_share_consts_;
  const BondConsts k0 = shared ? bond_consts(bonds[0]) : bond_consts(kNoBond);
  auto bond_block = [=](Block& B, std::uint32_t m) __attribute__((always_inline)) {
    BondLanes& L = B.bond;
    for (std::uint32_t e = 0; e < m; ++e) {
      const bool on = B.bonded[e] != 0;
      const Bond& bd = on ? bonds[bond_of[B.pair[e]]] : kNoBond;
      L.on[e] = on ? 1.0 : 0.0;
      L.fn[e] = bd.fn;
      L.fs[0][e] = bd.fs.x;
      L.fs[1][e] = bd.fs.y;
      L.fs[2][e] = bd.fs.z;
      L.mt[0][e] = bd.mt.x;
      L.mt[1][e] = bd.mt.y;
      L.mt[2][e] = bd.mt.z;
      L.mb[0][e] = bd.mb.x;
      L.mb[1][e] = bd.mb.y;
      L.mb[2][e] = bd.mb.z;
      if (shared) continue;
      L.kn_a[e] = bd.kn_a;
      L.ks_a[e] = bd.ks_a;
      L.kn_i[e] = bd.kn_i;
      L.ks_j[e] = bd.ks_j;
      L.area[e] = bd.area;
      L.radius[e] = bd.radius;
      L.inertia[e] = bd.inertia;
      L.polar[e] = bd.polar;
      L.tensile[e] = bd.tensile_pa;
      L.cohesion[e] = bd.cohesion_pa;
      L.tan_phi[e] = bd.tan_phi;
      L.mcf[e] = bd.mcf;
    }
    if (shared) {
#pragma omp simd
      for (std::uint32_t e = 0; e < m; ++e) bond_lane<true>(B, e, dt, k0);
    } else {
#pragma omp simd
      for (std::uint32_t e = 0; e < m; ++e) bond_lane<false>(B, e, dt, k0);
    }
    for (std::uint32_t e = 0; e < m; ++e) {
      if (L.on[e] == 0) continue;
      Bond& bd = bonds[bond_of[B.pair[e]]];
      bd.fn = L.fn[e];
      bd.fs = {L.fs[0][e], L.fs[1][e], L.fs[2][e]};
      bd.mt = {L.mt[0][e], L.mt[1][e], L.mt[2][e]};
      bd.mb = {L.mb[0][e], L.mb[1][e], L.mb[2][e]};
      if (L.broke[e] != 0) {
        bd.state = L.broke[e] == 1 ? 1 : 2;
        bonded[B.pair[e]] = 0;
      }
    }
  };

  // The force pass over one block: gather, the law in SIMD lanes, the rare lanes whose frame
  // rotation needs the exact functions, the bonds in lanes (with rolling resistance: rolling and
  // bonds per lane), then the stores in pair order (the reaction on i summed into acc[i] in pair
  // order, as a running sum would).
  // captures by value: the pointers and constants stay in registers, not behind the closure
  auto run_block = [=](Block& B, std::uint32_t m) __attribute__((always_inline)) {
    for (std::uint32_t e = 0; e < m; ++e) {
      const std::uint32_t p = B.pair[e], i = B.i[e], j = pj[p];
      B.dvx[e] = v[3 * j] - v[3 * i];
      B.dvy[e] = v[3 * j + 1] - v[3 * i + 1];
      B.dvz[e] = v[3 * j + 2] - v[3 * i + 2];
      B.wix[e] = w[3 * i];
      B.wiy[e] = w[3 * i + 1];
      B.wiz[e] = w[3 * i + 2];
      B.wjx[e] = w[3 * j];
      B.wjy[e] = w[3 * j + 1];
      B.wjz[e] = w[3 * j + 2];
      const double* hp = hist + kPlaceSize * std::size_t{place[p]};  // zeros: a new contact
      for (int k = 0; k < 6; ++k) B.h[k][e] = hp[k];
      if constexpr (!kUniform || kRoll) {
        B.ri[e] = rad[i];
        B.rj[e] = rad[j];
        B.mi[e] = mass[i];
        B.mj[e] = mass[j];
      }
    }
#pragma omp simd
    for (std::uint32_t e = 0; e < m; ++e)
      contact_lane<false, kMoment, kEnergy, kUniform>(B, e, K);
    for (std::uint32_t e = 0; e < m; ++e)
      if (B.exact[e] != 0) contact_lane<true, kMoment, kEnergy, kUniform>(B, e, K);
    if constexpr (kBonds && !kRoll) {
      bond_block(B, m);
    } else if constexpr (kMoment) {
      for (std::uint32_t e = 0; e < m; ++e) {
        const std::uint32_t p = B.pair[e];
        const Vec3 nn{B.nx[e], B.ny[e], B.nz[e]};
        const FrameRotation rot(nn, {B.kx[e], B.ky[e], B.kz[e]}, B.c[e], B.inv_1pc[e], B.tc[e],
                                B.ts[e]);
        const Vec3 dth{(B.wjx[e] - B.wix[e]) * dt, (B.wjy[e] - B.wiy[e]) * dt,
                       (B.wjz[e] - B.wiz[e]) * dt};
        const Vec3 vs{B.vsx[e], B.vsy[e], B.vsz[e]};
        Vec3 force{B.fx[e], B.fy[e], B.fz[e]}, mc{};
        if constexpr (kRoll) {
          double* rp = roll + 3 * std::size_t{p};
          if (B.g[e] < 0) {
            const double ri = B.ri[e], rj = B.rj[e], mi = B.mi[e], mj = B.mj[e];
            const double rs = kUniform ? K.rs0 : ri + rj;
            const double r_r = ri * rj / rs;
            const double i_r = 1.0 / (1.0 / (1.4 * mi * ri * ri) + 1.0 / (1.4 * mj * rj * rj));
            const RollingLaw rl = make_rolling_law(mu_r, eta_r, B.kn[e], r_r, i_r);
            Vec3 mk = rot.apply({rp[0], rp[1], rp[2]});
            mc += rolling_moment(rl, B.fn_linear[e], nn, dth, mk, dt);
            rp[0] = mk.x;
            rp[1] = mk.y;
            rp[2] = mk.z;
          } else {
            for (int k = 0; k < 3; ++k) rp[k] = 0;
          }
        }
        if constexpr (kBonds) {
          if (B.bonded[e] != 0) {
            Bond& bd = bonds[bond_of[p]];
            const BondOut bo = bond_update(bd, rot, nn, B.vn[e], vs, dth, dt);
            force += bo.force;
            mc += bo.moment;
            if (bd.state != 3) bonded[p] = 0;
          }
        }
        store_lane_load(B, e, nn, force, mc);
      }
    }
    for (std::uint32_t e = 0; e < m; ++e) {
      const std::uint32_t p = B.pair[e];
      double *hp, *o;
      if (place[p] != kNoPlace) {
        hp = hist + kPlaceSize * std::size_t{place[p]};
        o = slot + kPlaceSize * std::size_t{slot_of[p]};
      } else if (!B.history_pool->empty() && !B.slot_pool->empty()) {
        // a new contact takes its places from this thread's pools
        place[p] = B.history_pool->back();
        B.history_pool->pop_back();
        slot_of[p] = B.slot_pool->back();
        B.slot_pool->pop_back();
        second_slot[sec_pos[p]] = slot_of[p];
        hp = hist + kPlaceSize * std::size_t{place[p]};
        o = slot + kPlaceSize * std::size_t{slot_of[p]};
      } else {  // a pool ran dry: the values wait for places (after the pass)
        B.overflow_pair->push_back(p);
        B.overflow_values->resize(B.overflow_values->size() + 2 * kPlaceSize);
        hp = B.overflow_values->data() + (B.overflow_values->size() - 2 * kPlaceSize);
        o = hp + kPlaceSize;
      }
      hp[0] = B.sx[e];
      hp[1] = B.sy[e];
      hp[2] = B.sz[e];
      hp[3] = B.nx[e];
      hp[4] = B.ny[e];
      hp[5] = B.nz[e];
      double* a = acc + 6 * std::size_t{B.i[e]};
      a[0] -= B.fx[e];
      a[1] -= B.fy[e];
      a[2] -= B.fz[e];
      a[3] += B.tix[e];
      a[4] += B.tiy[e];
      a[5] += B.tiz[e];
      o[0] = B.fx[e];
      o[1] = B.fy[e];
      o[2] = B.fz[e];
      o[3] = B.tjx[e];
      o[4] = B.tjy[e];
      o[5] = B.tjz[e];
      if constexpr (kEnergy) {
        e_fric_p[p] = B.e_fric[e];
        e_dash_p[p] = B.e_dash[e];
      }
    }
  };

  // Over particles: particle i owns the pairs (i, j > i); their reaction on i is summed into
  // acc[i] in pair order (fixed), the action on j goes to the pair's slot for the gather. Most
  // Verlet pairs do not touch: a cheap first pass keeps the touching (or bonded) ones, with
  // their separation, in the block; the force pass runs over a full block (which may span
  // several particles, or part of one), in the same pair order.
  const double rs0 = K.rs0, rs0_sq = K.rs0 * K.rs0;
  // Sleeping soil: a pair of sleeping balls is skipped (neither moves, so nothing in it can
  // change; its slot is read by no one until one of them wakes, and then it is recomputed the
  // step it is first integrated); a touching or bonded pair whose one ball moves stirs the
  // other (integrate.cpp wakes it or holds it awake).
  const bool sleep = s.sleep_on_;
  const std::uint8_t* asleep = P.asleep.data();
  const std::uint8_t* deep = P.deep.data();
  const std::uint8_t* moving = P.moving.data();
  std::uint8_t* stir = s.p.stir.data();
  auto stir_ball = [stir](std::uint32_t k) {
    std::atomic_ref<std::uint8_t>(stir[k]).store(1, std::memory_order_relaxed);
  };
  // The force wake rule needs a sleeping ball's whole force: a skipped pair of two sleeping balls
  // still pushes with the force its slot holds (on j; -that on i), unchanged since neither moved.
  const bool wake_on_force = sleep && s.wake_force_fraction_ > 0;
  double* frozen = s.p.frozen.data();
  // after a neighbour build the slots are zero: compute every pair once (two balls at rest: the
  // pair's force is recomputed, not changed) so that the skipped pairs' slots hold their forces
  const bool skip_sleeping_pairs = sleep && !(wake_on_force && s.slots_zeroed_);
#pragma omp parallel
  {
    Block B;
    const int tid = omp_get_thread_num();
    B.history_pool = &C.history.pools[tid];
    B.slot_pool = &C.slots.pools[tid];
    B.overflow_pair = &C.overflow_pair[tid];
    B.overflow_values = &C.overflow_values[tid];
    std::uint32_t m = 0;
    const auto [i0, i1] = s.thread_range(omp_get_thread_num(), omp_get_num_threads());
    for (std::int64_t ii = i0; ii < i1; ++ii) {
      const std::uint32_t i = static_cast<std::uint32_t>(ii);
      const double xi0 = x[3 * i], xi1 = x[3 * i + 1], xi2 = x[3 * i + 2];
      const double ri = kUniform ? K.r0 : rad[i];
      double* a = acc + 6 * std::size_t{i};
      for (int k = 0; k < 6; ++k) a[k] = 0;
      // deep asleep: every pair it owns has a sleeping partner and would be skipped below, and
      // integrate does not read its `frozen` (update_deep_sleep)
      if (skip_sleeping_pairs && deep[i]) continue;
      const bool i_asleep = sleep && asleep[i];
      double fz0 = 0, fz1 = 0, fz2 = 0;  // i's force from its sleeping partners (wake rule)
      const std::uint32_t p_end = first[i + 1];
      for (std::uint32_t p = first[i]; p < p_end; ++p) {
        const std::uint32_t j = pj[p];
        if (skip_sleeping_pairs && i_asleep && asleep[j]) {
          if (wake_on_force) {
            const double* o = slot + kPlaceSize * std::size_t{slot_of[p]};
            fz0 -= o[0];
            fz1 -= o[1];
            fz2 -= o[2];
          }
          continue;
        }
        const double dx = x[3 * j] - xi0, dy = x[3 * j + 1] - xi1, dz = x[3 * j + 2] - xi2;
        const double d2 = dx * dx + dy * dy + dz * dz;
        const double rs = kUniform ? rs0 : ri + rad[j];
        bool keep = d2 < (kUniform ? rs0_sq : rs * rs);
        // the block reads this pair's history and writes its slot ~32 contacts later: start
        // both memory transfers now (a prefetch changes no result)
        __builtin_prefetch(hist + kPlaceSize * std::size_t{place[p]}, 1);
        __builtin_prefetch(slot + kPlaceSize * std::size_t{slot_of[p]}, 1);
        if constexpr (kBonds) {
          // an intact bond keeps the pair whatever its gap; its load is read ~32 pairs later
          const bool bd = bonded[p] != 0;
          if (bd) {
            const Bond* b = &bonds[bond_of[p]];
            __builtin_prefetch(&b->fn, 1);
            __builtin_prefetch(&b->mb.z, 1);
          }
          keep = keep || bd;
          B.bonded[m] = bd ? 1.0 : 0.0;
        }
        if (sleep && keep) {
          if (moving[i] && (asleep[j] || !moving[j])) stir_ball(j);
          if (moving[j] && (asleep[i] || !moving[i])) stir_ball(i);
        }
        B.pair[m] = p;
        B.i[m] = i;
        B.dx[m] = dx;
        B.dy[m] = dy;
        B.dz[m] = dz;
        m += keep ? 1u : 0u;
        if (!keep && place[p] != kNoPlace) {  // apart: its places back to the pools
          B.history_pool->push_back(place[p]);
          B.slot_pool->push_back(slot_of[p]);
          place[p] = slot_of[p] = kNoPlace;
          second_slot[sec_pos[p]] = kNoPlace;
          if constexpr (kRoll)
            for (int k = 0; k < 3; ++k) roll[3 * p + k] = 0;
          if constexpr (kEnergy) e_fric_p[p] = e_dash_p[p] = 0;
        }
        if (m == kBlock) {
          run_block(B, m);
          m = 0;
        }
      }
      if (wake_on_force && i_asleep) {
        frozen[3 * i] = fz0;
        frozen[3 * i + 1] = fz1;
        frozen[3 * i + 2] = fz2;
      }
    }
    run_block(B, m);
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
  // free places for the new contacts of this pass (core/state.h, Pairs)
  pairs.fill_pools(omp_get_max_threads());
  // the pairs of two sleeping balls the contact pass skips (pair_kernel's skip_sleeping_pairs)
  const bool skipped = sleep_on_ && !(wake_force_fraction_ > 0 && slots_zeroed_);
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
  // the new contacts whose thread's pools ran dry, given places now (serially, the spare places
  // grown once for all of them)
  std::size_t overflow = 0;
  for (const auto& o : pairs.overflow_pair) overflow += o.size();
  for (PlaceArray* a : {&pairs.history, &pairs.slots})
    if (overflow > a->spare.size()) a->grow_spare(overflow - a->spare.size());
  for (std::size_t t = 0; t < pairs.overflow_pair.size(); ++t) {
    for (std::size_t k = 0; k < pairs.overflow_pair[t].size(); ++k) {
      const std::uint32_t q = pairs.overflow_pair[t][k];
      pairs.take_places_serial(q);
      const double* v = &pairs.overflow_values[t][2 * kPlaceSize * k];
      std::copy_n(v, kPlaceSize, pairs.history.at(pairs.place[q]));
      std::copy_n(v + kPlaceSize, kPlaceSize, pairs.slots.at(pairs.slot[q]));
    }
    pairs.overflow_pair[t].clear();
    pairs.overflow_values[t].clear();
    if (pairs.overflow_values[t].capacity() > 2048 * kPlaceSize) {  // a rare burst: let it go
      std::vector<std::uint32_t>().swap(pairs.overflow_pair[t]);
      std::vector<double>().swap(pairs.overflow_values[t]);
    }
  }
  if (params.track_energy) {
    // fixed order: deterministic for any thread count
    double ef = 0, ed = 0;
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      if (!pairs.active(p)) continue;
      if (skipped && this->p.asleep[pairs.i[p]] && this->p.asleep[pairs.j[p]]) continue;
      ef += pairs.e_fric[p];
      ed += pairs.e_dash[p];
    }
    energy.dissipated_friction += ef;
    energy.dissipated_dashpots += ed;
  }
  slots_zeroed_ = false;
}

}  // namespace furrow::dem::detail
