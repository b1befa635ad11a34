// Energy bookkeeping (PHYSICS.md section 6): state energies computed on demand from the
// current state; dissipation accumulated step by step in a fixed order.
#include <numbers>

#include "contact/parallel_bond.h"
#include "core/state.h"
#include "furrow/dem/simulation.h"
#include "walls/pose.h"

namespace furrow::dem {

EnergyReport Simulation::energy() const {
  const detail::Impl& s = *impl_;
  const auto& P = s.p;
  EnergyReport e = s.energy;
  e.kinetic = e.gravitational = e.contact_strain = e.bond_strain = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const Vec3 v = detail::load3(P.vel, i), w = detail::load3(P.spin, i);
    e.kinetic += 0.5 * P.mass[i] * dot(v, v) + 0.5 / P.inv_inertia[i] * dot(w, w);
    e.gravitational -= P.mass[i] * dot(s.params.gravity, detail::load3(P.pos, i));
  }
  const LinearContactParams& bb = s.params.ball_ball;
  for (std::size_t q = 0; q < s.pairs.size(); ++q) {
    if (!s.pairs.active(q)) continue;
    const std::uint32_t i = s.pairs.i[q], j = s.pairs.j[q];
    const double ri = P.radius[i], rj = P.radius[j], rs = ri + rj;
    const double g = norm(detail::load3(P.pos, j) - detail::load3(P.pos, i)) - rs;
    if (g >= 0) continue;
    const double rmin = std::min(ri, rj);
    const double kn = std::numbers::pi * bb.effective_modulus_pa * rmin * rmin / rs;
    const double ks = kn / bb.stiffness_ratio;
    const double* h = s.pairs.history_of(q);
    const Vec3 fs{h[0], h[1], h[2]};
    e.contact_strain += 0.5 * kn * g * g + 0.5 * dot(fs, fs) / ks;
  }
  std::vector<WallHit> hits;
  for (std::size_t c = 0; c < s.wc.size(); ++c) {
    const std::uint32_t i = s.wc.particle[c];
    const detail::WallState& w = s.walls[s.wc.wall[c]];
    const double r = P.radius[i];
    const double kn = std::numbers::pi * w.material.effective_modulus_pa * r;
    const double ks = kn / w.material.stiffness_ratio;
    hits.clear();
    w.geometry->query(detail::mul_t(w.rot, detail::load3(P.pos, i) - w.origin), r, 0.0, hits);
    for (const WallHit& h : hits) e.contact_strain += 0.5 * kn * h.gap * h.gap;
    for (int k = 0; k < detail::kWallSlots; ++k) {
      const detail::WallSlot& sl = s.wc.slots[c * detail::kWallSlots + k];
      if (sl.used) e.contact_strain += 0.5 * dot(sl.shear, sl.shear) / ks;
    }
  }
  for (const detail::Bond& b : s.bonds) e.bond_strain += detail::bond_strain_energy(b);
  return e;
}

double Simulation::mean_mechanical_energy() const {
  const auto& P = impl_->p;
  if (P.size() == 0) return 0;
  double k = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const Vec3 v = detail::load3(P.vel, i), w = detail::load3(P.spin, i);
    k += 0.5 * P.mass[i] * dot(v, v) + 0.5 / P.inv_inertia[i] * dot(w, w);
  }
  return k / static_cast<double>(P.size());
}

}  // namespace furrow::dem
