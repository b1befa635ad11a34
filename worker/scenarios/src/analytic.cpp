// McKyes / Hettiaratchi-Reece planar wedge, as written in PHYSICS.md section 10.
#include "furrow/scenarios/analytic.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace furrow::scenarios {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
double cot(double x) { return std::cos(x) / std::sin(x); }

struct Widths {
  double soil, inertia;
};

Widths widths(const WedgeTool& t, double beta) {
  if (!t.narrow_tine) return {t.width_m, t.width_m};
  // Godwin & Spoor: w + d [m - (m - 1)/3], m = rupture distance / depth = cot a + cot b.
  const double m = cot(t.rake_deg * kDeg) + cot(beta);
  return {t.width_m + t.depth_m * (m - (m - 1) / 3), t.width_m + 0.6 * t.depth_m};
}

double p_total(const WedgeSoil& s, const WedgeTool& t, double beta_deg) {
  const WedgeFactors f =
      wedge_factors(t.rake_deg, beta_deg, s.friction_angle_deg, s.tool_friction_angle_deg);
  const Widths w = widths(t, beta_deg * kDeg);
  const double d = t.depth_m;
  return w.soil * (s.unit_weight_n_m3 * d * d * f.n_gamma + s.cohesion_pa * d * f.n_c +
                   s.adhesion_pa * d * f.n_ca + s.surcharge_pa * d * f.n_q) +
         (s.unit_weight_n_m3 / s.gravity_m_s2 * t.speed_m_s * t.speed_m_s) * d * w.inertia *
             f.n_acc;
}

}  // namespace

WedgeFactors wedge_factors(double rake_deg, double beta_deg, double phi_deg, double delta_deg) {
  const double a = rake_deg * kDeg, b = beta_deg * kDeg, phi = phi_deg * kDeg,
               del = delta_deg * kDeg;
  const double d_beta = std::cos(a + del) + std::sin(a + del) * cot(b + phi);
  WedgeFactors f;
  f.beta_deg = beta_deg;
  f.n_gamma = (cot(a) + cot(b)) / (2 * d_beta);
  f.n_c = (1 + cot(b) * cot(b + phi)) / d_beta;
  f.n_ca = (1 - cot(a) * cot(b + phi)) / d_beta;
  f.n_q = (cot(a) + cot(b)) / d_beta;
  f.n_acc = (std::tan(b) + cot(b + phi)) / (d_beta * (1 + std::tan(b) * cot(a)));
  return f;
}

WedgeForces wedge_forces(const WedgeSoil& s, const WedgeTool& t) {
  if (!(t.rake_deg > 0 && t.rake_deg <= 150))
    throw std::invalid_argument("rake_deg must be in (0, 150] deg, got " +
                                std::to_string(t.rake_deg));
  if (!(t.depth_m > 0)) throw std::invalid_argument("depth_m must be > 0 m");
  if (!(t.width_m > 0)) throw std::invalid_argument("width_m must be > 0 m");
  if (!(s.gravity_m_s2 > 0)) throw std::invalid_argument("gravity_m_s2 must be > 0 m/s^2");
  if (!(s.friction_angle_deg >= 0 && s.friction_angle_deg < 89))
    throw std::invalid_argument("friction_angle_deg must be in [0, 89) deg");
  // Coarse scan (the minimum over beta is where the wedge fails; D_beta may change sign for
  // extreme angles, so only positive P count).
  double best_b = -1, best_p = INFINITY;
  for (int i = 100; i <= 8900; ++i) {
    const double b = i * 0.01;
    const double p = p_total(s, t, b);
    if (p > 0 && p < best_p) {
      best_p = p;
      best_b = b;
    }
  }
  if (best_b < 0) throw std::runtime_error("wedge: no failure plane with positive force");
  // Golden-section refinement on [b - 0.01, b + 0.01].
  double lo = std::max(1.0, best_b - 0.01), hi = std::min(89.0, best_b + 0.01);
  const double gr = (std::sqrt(5.0) - 1) / 2;
  for (int k = 0; k < 40; ++k) {
    const double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo);
    if (p_total(s, t, x1) < p_total(s, t, x2))
      hi = x2;
    else
      lo = x1;
  }
  const double beta = 0.5 * (lo + hi);
  WedgeForces out;
  out.factors = wedge_factors(t.rake_deg, beta, s.friction_angle_deg, s.tool_friction_angle_deg);
  out.p_n = p_total(s, t, beta);
  const double a = t.rake_deg * kDeg, del = s.tool_friction_angle_deg * kDeg;
  const double ca_term = s.adhesion_pa * t.depth_m * t.width_m;
  out.draft_n = out.p_n * std::sin(a + del) + ca_term * cot(a);
  out.vertical_n = out.p_n * std::cos(a + del) - ca_term;
  out.surcharge_pa = s.surcharge_pa;
  return out;
}

WedgeForces wedge_forces_with_heap(WedgeSoil soil, const WedgeTool& tool,
                                   const std::vector<double>& rise_m, double bin_m) {
  if (!(bin_m > 0)) throw std::invalid_argument("bin_m must be > 0 m");
  // Mean of the piecewise-constant profile over [0, length]; zero beyond its last bin.
  auto mean_over = [&](double length) {
    double sum = 0;
    for (std::size_t k = 0; k < rise_m.size(); ++k) {
      const double lo = static_cast<double>(k) * bin_m, hi = lo + bin_m;
      sum += rise_m[k] * std::clamp(std::min(hi, length) - lo, 0.0, bin_m);
    }
    return sum / length;
  };
  WedgeForces f = wedge_forces(soil, tool);
  // The surcharge shifts the failure plane a little; fixed-point passes settle beta and q.
  for (int pass = 0; pass < 20; ++pass) {
    const double length =
        tool.depth_m * (cot(tool.rake_deg * kDeg) + cot(f.factors.beta_deg * kDeg));
    soil.surcharge_pa = soil.unit_weight_n_m3 * std::max(0.0, mean_over(length));
    const double beta_before = f.factors.beta_deg;
    f = wedge_forces(soil, tool);
    if (std::abs(f.factors.beta_deg - beta_before) < 1e-7) break;
  }
  return f;
}

}  // namespace furrow::scenarios
