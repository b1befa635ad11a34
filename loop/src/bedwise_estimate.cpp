// The fitted parameter and its interval from the final runs bed by bed (docs/loop.md, "The
// fitted parameter's interval").
//
// The final runs put the chosen effect at the fit's value p on every bed (replicates + 1 of them).
// From each bed k alone, one Gauss-Newton step from p against the measurements gives an estimate
//   p_k = p + sum_i J_i (y_i - m_ki) / s_i^2  /  sum_i J_i^2 / s_i^2,
// m_ki the bed's run, J the response's slope, s_i the observation's sigma (measurement and
// model noise). Their mean is the estimate from the beds' mean run (the step is linear in m).
// Its uncertainty has two parts:
//  - the measurements': var = infl x sum_i J_i^2 sigma_measured_i^2 / s_i^4 / (sum J^2 / s^2)^2,
//    infl = max(1, chi2 / dof) of the fitted model (the old sigma's inflation);
//  - the beds': var_k(p_k) / n. A bed whose packing responds more or less strongly than the mean
//    bed moves every observation of that bed together, which a sigma from the curvature of the
//    fit (observations independent) shrinks by sqrt(N); the spread of the per-bed estimates
//    carries it whole, as it does the noise common random numbers fail to cancel.
// The 95 % interval is Student's t with the Welch-Satterthwaite degrees of freedom (the beds'
// variance has n - 1, the measurements' is taken as known).
#include <algorithm>
#include <cmath>
#include <limits>

#include "furrow/loop/statistics.h"
#include "internal.h"

namespace furrow::loop::detail {

BedwiseEstimate bedwise_estimate(const ObservationSet& obs,
                                 const std::vector<std::vector<double>>& per_bed,
                                 std::span<const double> jacobian, std::span<const double> sigma,
                                 double at, double lo, double hi, double data_inflation) {
  BedwiseEstimate e;
  e.parameter = at;
  e.low95 = lo;
  e.high95 = hi;
  const std::size_t n_obs = obs.size();
  double saa = 0, data_var = 0;
  for (std::size_t i = 0; i < n_obs; ++i) {
    const double w = jacobian[i] / (sigma[i] * sigma[i]);
    saa += w * jacobian[i];
    data_var += w * w * obs.sigma_measured[i] * obs.sigma_measured[i];
  }
  if (!(saa > 0) || per_bed.size() < 2) return e;  // sigma stays infinite, the range the interval
  for (const auto& m : per_bed) {
    double sab = 0;
    for (std::size_t i = 0; i < n_obs; ++i)
      sab += jacobian[i] * (obs.measured[i] - m[i]) / (sigma[i] * sigma[i]);
    e.per_bed.push_back(at + sab / saa);
  }
  const double n = static_cast<double>(e.per_bed.size());
  double mean = 0;
  for (double p : e.per_bed) mean += p / n;
  double spread = 0;
  for (double p : e.per_bed) spread += (p - mean) * (p - mean) / (n - 1);
  e.sigma_data = std::sqrt(std::max(1.0, data_inflation) * data_var) / saa;
  e.sigma_beds = std::sqrt(spread / n);
  e.sigma = std::hypot(e.sigma_data, e.sigma_beds);
  const double beds4 = std::pow(e.sigma_beds, 4);
  e.dof = beds4 > 0 ? std::pow(e.sigma, 4) * (n - 1) / beds4
                    : std::numeric_limits<double>::infinity();
  const double half = student_t_isf(0.025, e.dof) * e.sigma;
  e.parameter = std::clamp(mean, lo, hi);
  e.low95 = std::max(lo, e.parameter - half);
  e.high95 = std::min(hi, e.parameter + half);
  return e;
}

}  // namespace furrow::loop::detail
