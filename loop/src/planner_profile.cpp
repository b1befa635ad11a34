// The loop's profile stage (LoopOptions::profile_interval; docs/loop.md "The fitted parameter's
// interval"): the fitted effect at two more values on every bed, and the chi-square's parabola
// through those and the final runs.
//
// Why real simulations: the linearised sigma, 1 / sqrt(sum J^2 / sigma^2), takes the slope J as
// known. Where J is a secant between two noisy evaluations (a switch effect's, on two sensitivity
// beds of a chaotic packing), its noise adds to |J|^2 on average, so the sigma comes out too small
// (the free-rolling disc at the test fidelity: 0.06 N m where the simulated chi-square moved by 2
// between 0.3 and 0.62 N m). The profile asks the simulations how fast the chi-square rises.
#include <algorithm>
#include <cmath>
#include <limits>

#include "planner_state.h"

namespace furrow::loop {

bool LoopPlanner::State::choose_profile_values() {
  const auto& e = *chosen->info;
  const double gap = std::max(3 * bedwise.sigma, probe_gap(*chosen));
  if (!std::isfinite(gap) || !(gap > 0)) return false;
  profile_low = std::max(e.min, current - gap);
  profile_high = std::min(e.max, current + gap);
  // A value at a bound of the range has no profile on that side: the parabola needs both.
  return profile_low < current && current < profile_high;
}

void LoopPlanner::State::plan_profile() {
  for (double v : {profile_low, profile_high})
    for (auto s : seeds()) add_requests(Purpose::kProfile, chosen->info, v, s, 0);
}

void LoopPlanner::State::finish_profile() {
  const auto& e = *chosen->info;
  const std::size_t m = points.size(), n = obs.size();
  const std::size_t beds = seeds().size();
  auto chi2_of = [&](const Vec& y) {
    double c = 0;
    for (std::size_t i = 0; i < n; ++i) c += std::pow((obs.measured[i] - y[i]) / final_sigma[i], 2);
    return c;
  };
  auto beds_mean = [&](std::size_t value_index) {
    Vec y(n, 0.0);
    for (std::size_t k = 0; k < beds; ++k) {
      const Vec v = values_from((value_index * beds + k) * m);
      for (std::size_t i = 0; i < n; ++i) y[i] += v[i] / static_cast<double>(beds);
    }
    return y;
  };
  LoopReport::Profile pr;
  pr.parameter = {profile_low, current, profile_high};
  pr.chi2 = {chi2_of(beds_mean(0)), chi2_of(final_mean), chi2_of(beds_mean(1))};
  // The parabola chi2 = c1 + b (p - p1) + a (p - p1)^2 through the three (divided differences).
  const auto& x = pr.parameter;
  const auto& y = pr.chi2;
  const double f01 = (y[1] - y[0]) / (x[1] - x[0]), f12 = (y[2] - y[1]) / (x[2] - x[1]);
  const double a = (f12 - f01) / (x[2] - x[0]);
  const double b = f01 + a * (x[1] - x[0]);
  pr.curvature = a;
  // Its minimum within the profiled values (the lowest of the three where it opens downwards).
  double best = x[std::min_element(y.begin(), y.end()) - y.begin()];
  if (a > 0) best = std::clamp(x[1] - b / (2 * a), x[0], x[2]);
  const double chi2_min = y[1] + b * (best - x[1]) + a * (best - x[1]) * (best - x[1]);
  const double inflation = std::max(1.0, chi2_min / final_dof);
  const double sigma_profile =
      a > 0 ? std::sqrt(inflation / a) : std::numeric_limits<double>::infinity();
  const double sigma = std::hypot(sigma_profile, bedwise.sigma_beds);
  const double beds4 = std::pow(bedwise.sigma_beds, 4);
  const double dof = beds4 > 0 && std::isfinite(sigma)
                         ? std::pow(sigma, 4) * (static_cast<double>(beds) - 1) / beds4
                         : std::numeric_limits<double>::infinity();
  const double half = std::isfinite(sigma) ? student_t_isf(0.025, dof) * sigma : sigma;
  pr.bounded_low = best - half >= x[0];
  pr.bounded_high = best + half <= x[2];
  report.profile = pr;
  report.fitted_parameter = best;
  report.fitted_sigma = sigma;
  report.fitted_sigma_data = sigma_profile;
  report.fitted_dof = dof;
  report.fitted_low95 = pr.bounded_low ? best - half : e.min;
  report.fitted_high95 = pr.bounded_high ? best + half : e.max;
  after_final();
}

}  // namespace furrow::loop
