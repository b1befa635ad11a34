// Per-particle gather in a fixed order (own pairs, pairs as second piece, wall candidates),
// gravity, PFC local damping per degree of freedom, and the leapfrog update (PHYSICS.md 6):
//   F_d,k = -alpha |F_k| sign(v_k^{n-1/2}),  v^{n+1/2} = v^{n-1/2} + dt (F + F_d)/m,
//   x^{n+1} = x^n + dt v^{n+1/2}  (likewise for the spin with I = 0.4 m R^2).
#include <cmath>
#include <cstdint>

#include "core/state.h"

namespace furrow::dem::detail {
namespace {

inline double sgn(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

}  // namespace

void Impl::integrate() {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  const double alpha = params.local_damping;
  const Vec3 g = params.gravity;
  const double h = dt;
  const bool energy_on = params.track_energy;
  const Pairs& C = pairs;
  double* x = p.pos.data();
  double* v = p.vel.data();
  double* w = p.spin.data();
  const double* ref = p.ref_pos.data();
  double max_d2 = 0;
  std::vector<double>& damp_work = damping_work_;
  if (energy_on) damp_work.resize(n);
#pragma omp parallel for schedule(static) reduction(max : max_d2)
  for (std::int64_t i = 0; i < n; ++i) {
    Vec3 f{}, t{};
    for (std::uint32_t q = C.first[i]; q < C.first[i + 1]; ++q) {
      if (!C.active[q]) continue;
      f -= load3(C.f, q);
      t += load3(C.ti, q);
    }
    for (std::uint32_t k = C.second_start[i]; k < C.second_start[i + 1]; ++k) {
      const std::uint32_t q = C.second_pair[k];
      if (!C.active[q]) continue;
      f += load3(C.f, q);
      t += load3(C.tj, q);
    }
    for (std::uint32_t c = wc.first[i]; c < wc.first[i + 1]; ++c) {
      f += load3(wc.f, c);
      t += load3(wc.t, c);
    }
    const double m = p.mass[i];
    f += g * m;
    if (p.any_applied) f += load3(p.applied, i);
    const Vec3 v0{v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    const Vec3 w0{w[3 * i], w[3 * i + 1], w[3 * i + 2]};
    Vec3 fd{}, td{};
    if (alpha > 0) {
      fd = {-alpha * std::abs(f.x) * sgn(v0.x), -alpha * std::abs(f.y) * sgn(v0.y),
            -alpha * std::abs(f.z) * sgn(v0.z)};
      td = {-alpha * std::abs(t.x) * sgn(w0.x), -alpha * std::abs(t.y) * sgn(w0.y),
            -alpha * std::abs(t.z) * sgn(w0.z)};
    }
    const Vec3 v1 = v0 + (f + fd) * (h * p.inv_mass[i]);
    const Vec3 w1 = w0 + (t + td) * (h * p.inv_inertia[i]);
    if (energy_on) {
      // work of the damping force over the step with the mid-step velocity
      damp_work[i] = -(dot(fd, v0 + v1) + dot(td, w0 + w1)) * 0.5 * h;
    }
    v[3 * i] = v1.x;
    v[3 * i + 1] = v1.y;
    v[3 * i + 2] = v1.z;
    w[3 * i] = w1.x;
    w[3 * i + 1] = w1.y;
    w[3 * i + 2] = w1.z;
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      x[3 * i + k] += h * v[3 * i + k];
      const double d = x[3 * i + k] - ref[3 * i + k];
      d2 += d * d;
    }
    if (d2 > max_d2) max_d2 = d2;
  }
  if (energy_on) {
    double s = 0;
    for (std::int64_t i = 0; i < n; ++i) s += damp_work[i];
    energy.dissipated_local_damping += s;
  }
  max_disp_ = std::sqrt(max_d2);
}

}  // namespace furrow::dem::detail
