#pragma once
// Small, exact statistics the loop needs (no external dependency): chi-square and Student-t
// tail probabilities and one-parameter weighted least squares.
#include <span>

namespace furrow::loop {

// Regularised upper incomplete gamma Q(a, x) = Gamma(a, x) / Gamma(a), a > 0, x >= 0.
double regularized_gamma_q(double a, double x);
// P(X >= x) for X ~ chi-square with `dof` degrees of freedom (dof >= 1).
double chi_square_sf(double x, double dof);
// The x with chi_square_sf(x, dof) = p (0 < p < 1), by bisection.
double chi_square_isf(double p, double dof);

// Regularised incomplete beta I_x(a, b), a, b > 0, x in [0, 1].
double regularized_beta(double a, double b, double x);
// P(T >= t) for T ~ Student's t with `dof` degrees of freedom (dof > 0; above 1e7, and at
// infinity, the normal).
double student_t_sf(double t, double dof);
// The t > 0 with student_t_sf(t, dof) = p (0 < p < 0.5), by bisection.
double student_t_isf(double p, double dof);

// Minimise sum_i (b_i - a_i d)^2 over d in [lo, hi] (a_i = J_i / sigma_i, b_i = r_i / sigma_i).
struct LinearFit1 {
  double delta = 0;  // the clamped minimiser
  double sigma = 0;  // 1 / sqrt(sum a^2): standard uncertainty of delta from the curvature
  double chi2 = 0;   // sum (b - a delta)^2 at the clamped minimiser
  bool at_bound = false;
  bool degenerate = false;  // sum a^2 == 0: the parameter does not move the outputs
};
LinearFit1 fit_one_parameter(std::span<const double> a, std::span<const double> b, double lo,
                             double hi);

// Ordinary least-squares line y = c0 + c1 x with the standard error of c1 from the scatter.
struct LineFit {
  double intercept = 0, slope = 0, slope_se = 0;
  double slope_se_unit = 0;  // standard error of the slope if every y has unit variance
  bool ok = false;           // needs >= 3 points and spread in x
};
LineFit fit_line(std::span<const double> x, std::span<const double> y);

}  // namespace furrow::loop
