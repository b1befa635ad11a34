#pragma once
// PFC "linear" contact law with dashpots (PHYSICS.md section 1), the same evaluator for
// ball-ball and ball-wall contacts; only the stiffness geometry and m_c differ.
//   kn = pi r^2 E* / L, ks = kn / kappa*      (N/m)
//   F_n^l = -kn g  (g < 0; absolute mode, reference gap 0), no tension
//   F_s^l <- F_s^l (carried into the current plane) - ks V_s dt, |F_s^l| <= mu F_n^l
//   c_n = 2 beta_n sqrt(m_c kn), c_s = 2 beta_s sqrt(m_c ks); F^d = -c_n V_n n - c_s V_s
//   dp_mode bit 1: total normal force not tensile; bit 2: no shear dashpot while slipping.
#include <cmath>

#include "furrow/dem/vec3.h"

namespace furrow::dem::detail {

struct LinearLaw {
  double kn = 0, ks = 0, mu = 0;
  double cn = 0, cs = 0;    // dashpot coefficients (N s/m)
  double cn_per_speed = 0;  // extra c_n per m/s of approach speed (rate-dependent damping)
  int dp_mode = 0;
  double adhesion_n = 0;  // tensile force pulling the ball onto a wall while overlapping
};

// kn from the deformability method; m_c the contact mass.
[[gnu::always_inline]] inline LinearLaw make_linear_law(double pi_emod, double r_area, double length, double inv_kratio,
                                 double sqrt_inv_kratio, double mc, double friction, double beta_n,
                                 double beta_s, double rate_per_m_s, int dp_mode) {
  LinearLaw l;
  l.kn = pi_emod * r_area * r_area / length;
  l.ks = l.kn * inv_kratio;
  const double s = std::sqrt(mc * l.kn);
  l.cn = 2 * beta_n * s;
  l.cs = 2 * beta_s * s * sqrt_inv_kratio;
  l.cn_per_speed = 2 * rate_per_m_s * s;
  l.mu = friction;
  l.dp_mode = dp_mode;
  return l;
}

struct LinearOut {
  Vec3 force;                     // on piece 2
  double fn_linear = 0;           // N, the spring part (friction and rolling limits use it)
  double e_fric = 0, e_dash = 0;  // J dissipated this step
  bool slip = false;
};

// gap < 0 required. `shear` holds the carried (rotated) shear force on entry, the new one on exit.
// Branch-free (selects only, a square root and a division whether or not the contact slips), so
// that the ball-ball pass can evaluate it in SIMD lanes over a batch of contacts; the results are
// those of the branching form bit for bit.
template <bool kEnergy>
[[gnu::always_inline]] inline LinearOut linear_contact(const LinearLaw& law, double gap, const Vec3& n, double vn,
                                const Vec3& vs, Vec3& shear, double dt) {
  LinearOut o;
  o.fn_linear = -law.kn * gap;
  const double approach = vn < 0 ? -vn : 0.0;
  double fnd = -(law.cn + law.cn_per_speed * approach) * vn;
  fnd = ((law.dp_mode & 1) != 0) & (o.fn_linear + fnd < 0) ? -o.fn_linear : fnd;
  const Vec3 trial = shear - vs * (law.ks * dt);
  const double fmax = law.mu * o.fn_linear;
  const double t2 = dot(trial, trial);
  o.slip = t2 > fmax * fmax;
  // on slip t2 > fmax^2 >= 0, so the scale is finite where it is used
  const double scale = fmax / std::sqrt(t2);
  const Vec3 fs{o.slip ? trial.x * scale : trial.x, o.slip ? trial.y * scale : trial.y,
                o.slip ? trial.z * scale : trial.z};
  if constexpr (kEnergy) {
    // slip work: (F_old + F_new)/2 . (F_trial - F_new)/ks (PFC's slip-energy increment)
    const double w = 0.5 * dot(shear + fs, trial - fs) / law.ks;
    o.e_fric = o.slip & (law.ks > 0) ? w : 0.0;
  }
  const bool sd = !(((law.dp_mode & 2) != 0) & o.slip);
  const Vec3 fsd{sd ? vs.x * (-law.cs) : 0.0, sd ? vs.y * (-law.cs) : 0.0,
                 sd ? vs.z * (-law.cs) : 0.0};
  shear = fs;
  const double fn_total = o.fn_linear + fnd - law.adhesion_n;
  o.force = n * fn_total + fs + fsd;
  if constexpr (kEnergy) o.e_dash = -(fnd * vn + dot(fsd, vs)) * dt;
  return o;
}

}  // namespace furrow::dem::detail
