#include "furrow/loop/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace furrow::loop {
namespace {

// Series for P(a, x) (x < a + 1) and Lentz continued fraction for Q(a, x) otherwise
// (Numerical Recipes 6.2); both converge to double precision within a few hundred terms.
double gamma_p_series(double a, double x) {
  double sum = 1.0 / a, term = sum, ap = a;
  for (int n = 0; n < 1000; ++n) {
    ap += 1;
    term *= x / ap;
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

double gamma_q_fraction(double a, double x) {
  const double tiny = std::numeric_limits<double>::min() / 1e-16;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

// Lentz continued fraction for the regularised incomplete beta I_x(a, b), valid for
// x < (a + 1) / (a + b + 2) (Numerical Recipes 6.4); the symmetry I_x(a, b) = 1 - I_{1-x}(b, a)
// covers the rest.
double beta_fraction(double a, double b, double x) {
  const double tiny = std::numeric_limits<double>::min() / 1e-16;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  if (std::abs(d) < tiny) d = tiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m < 1000; ++m) {
    const double m2 = 2.0 * m;
    for (const double an : {m * (b - m) * x / ((a + m2 - 1) * (a + m2)),
                            -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1))}) {
      d = 1 + an * d;
      if (std::abs(d) < tiny) d = tiny;
      c = 1 + an / c;
      if (std::abs(c) < tiny) c = tiny;
      d = 1 / d;
      h *= d * c;
    }
    if (std::abs(d * c - 1) < 1e-16) break;
  }
  return h;
}

// The x >= 0 with tail(x) = p for a tail probability falling from tail(0) >= p: bracket by
// doubling, then bisect to 1e-12 relative.
template <typename Tail>
double inverse_of_tail(Tail tail, double p) {
  double lo = 0, hi = 1;
  while (tail(hi) > p) hi *= 2;
  for (int k = 0; k < 200 && hi - lo > 1e-12 * hi; ++k) {
    const double mid = (lo + hi) / 2;
    (tail(mid) > p ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

}  // namespace

double regularized_beta(double a, double b, double x) {
  if (!(a > 0 && b > 0) || !(x >= 0 && x <= 1))
    throw std::invalid_argument("regularized_beta: needs a, b > 0 and x in [0, 1]");
  if (x == 0 || x == 1) return x;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) +
               b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * beta_fraction(a, b, x) / a;
  return 1 - front * beta_fraction(b, a, 1 - x) / b;
}

double student_t_sf(double t, double dof) {
  if (!(dof > 0)) throw std::invalid_argument("student_t_sf: dof must be > 0");
  // Past 1e7 dof the normal differs by less than 1e-7 in the tail, while lgamma's difference in
  // regularized_beta loses its digits to cancellation (lgamma(1e16) ~ 3.6e17).
  if (dof > 1e7) return 0.5 * std::erfc(t / std::sqrt(2.0));
  const double tail = 0.5 * regularized_beta(dof / 2, 0.5, dof / (dof + t * t));
  return t >= 0 ? tail : 1 - tail;
}

double student_t_isf(double p, double dof) {
  if (!(p > 0 && p < 0.5)) throw std::invalid_argument("student_t_isf: p must be in (0, 0.5)");
  return inverse_of_tail([dof](double t) { return student_t_sf(t, dof); }, p);
}

double regularized_gamma_q(double a, double x) {
  if (!(a > 0) || !(x >= 0))
    throw std::invalid_argument("regularized_gamma_q: needs a > 0, x >= 0");
  if (x == 0) return 1.0;
  if (x < a + 1) return 1.0 - gamma_p_series(a, x);
  return gamma_q_fraction(a, x);
}

double chi_square_sf(double x, double dof) {
  if (!(dof > 0)) throw std::invalid_argument("chi_square_sf: dof must be > 0");
  if (x <= 0) return 1.0;
  return regularized_gamma_q(dof / 2, x / 2);
}

double chi_square_isf(double p, double dof) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("chi_square_isf: p must be in (0, 1)");
  return inverse_of_tail([dof](double x) { return chi_square_sf(x, dof); }, p);
}

LinearFit1 fit_one_parameter(std::span<const double> a, std::span<const double> b, double lo,
                             double hi) {
  if (a.size() != b.size()) throw std::invalid_argument("fit_one_parameter: size mismatch");
  LinearFit1 fit;
  double saa = 0, sab = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    saa += a[i] * a[i];
    sab += a[i] * b[i];
  }
  if (!(saa > 0)) {
    fit.degenerate = true;
    fit.delta = std::clamp(0.0, lo, hi);
    fit.sigma = std::numeric_limits<double>::infinity();
  } else {
    const double d = sab / saa;
    fit.delta = std::clamp(d, lo, hi);
    fit.at_bound = fit.delta != d;
    fit.sigma = 1 / std::sqrt(saa);
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double r = b[i] - a[i] * fit.delta;
    fit.chi2 += r * r;
  }
  return fit;
}

LineFit fit_line(std::span<const double> x, std::span<const double> y) {
  LineFit f;
  const std::size_t n = x.size();
  if (n != y.size() || n < 3) return f;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 1e-300)) return f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double sse = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - f.intercept - f.slope * x[i];
    sse += r * r;
  }
  f.slope_se = std::sqrt(sse / static_cast<double>(n - 2) / sxx);
  f.slope_se_unit = 1 / std::sqrt(sxx);
  f.ok = true;
  return f;
}

}  // namespace furrow::loop
