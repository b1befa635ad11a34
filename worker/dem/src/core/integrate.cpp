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
  const double* acc = C.acc.data();
  const double* slot = C.slot.data();
  const std::uint32_t* sstart = C.second_start.data();
  const std::uint32_t* wfirst = wc.first.data();
  const double* wf = wc.f.data();
  const double* wt = wc.t.data();
  const double* mass = p.mass.data();
  const double* inv_mass = p.inv_mass.data();
  const double* inv_inertia = p.inv_inertia.data();
  const double* applied = p.any_applied ? p.applied.data() : nullptr;
  double* dwork = energy_on ? damp_work.data() : nullptr;
#pragma omp parallel for schedule(static) reduction(max : max_d2)
  for (std::int64_t i = 0; i < n; ++i) {
    const double* a = &acc[6 * i];
    double f0 = a[0], f1 = a[1], f2 = a[2], t0 = a[3], t1 = a[4], t2 = a[5];
    for (std::uint32_t k = sstart[i]; k < sstart[i + 1]; ++k) {
      const double* o = &slot[6 * std::size_t{k}];  // zero for inactive pairs
      f0 += o[0];
      f1 += o[1];
      f2 += o[2];
      t0 += o[3];
      t1 += o[4];
      t2 += o[5];
    }
    Vec3 f{f0, f1, f2}, t{t0, t1, t2};
    for (std::uint32_t c = wfirst[i]; c < wfirst[i + 1]; ++c) {
      f += Vec3{wf[3 * c], wf[3 * c + 1], wf[3 * c + 2]};
      t += Vec3{wt[3 * c], wt[3 * c + 1], wt[3 * c + 2]};
    }
    const double m = mass[i];
    f += g * m;
    if (applied) f += Vec3{applied[3 * i], applied[3 * i + 1], applied[3 * i + 2]};
    const Vec3 v0{v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    const Vec3 w0{w[3 * i], w[3 * i + 1], w[3 * i + 2]};
    Vec3 fd{}, td{};
    if (alpha > 0) {
      fd = {-alpha * std::abs(f.x) * sgn(v0.x), -alpha * std::abs(f.y) * sgn(v0.y),
            -alpha * std::abs(f.z) * sgn(v0.z)};
      td = {-alpha * std::abs(t.x) * sgn(w0.x), -alpha * std::abs(t.y) * sgn(w0.y),
            -alpha * std::abs(t.z) * sgn(w0.z)};
    }
    const Vec3 v1 = v0 + (f + fd) * (h * inv_mass[i]);
    const Vec3 w1 = w0 + (t + td) * (h * inv_inertia[i]);
    if (dwork) {
      // work of the damping force over the step with the mid-step velocity
      dwork[i] = -(dot(fd, v0 + v1) + dot(td, w0 + w1)) * 0.5 * h;
    }
    v[3 * i] = v1.x;
    v[3 * i + 1] = v1.y;
    v[3 * i + 2] = v1.z;
    w[3 * i] = w1.x;
    w[3 * i + 1] = w1.y;
    w[3 * i + 2] = w1.z;
    const double x0 = x[3 * i] + h * v1.x, x1 = x[3 * i + 1] + h * v1.y,
                 x2 = x[3 * i + 2] + h * v1.z;
    x[3 * i] = x0;
    x[3 * i + 1] = x1;
    x[3 * i + 2] = x2;
    const double d0 = x0 - ref[3 * i], d1 = x1 - ref[3 * i + 1], d2c = x2 - ref[3 * i + 2];
    const double d2 = d0 * d0 + d1 * d1 + d2c * d2c;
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
