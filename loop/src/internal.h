#pragma once
// Internals shared by the planner's stages (not part of the public API).
#include <limits>
#include <span>
#include <vector>

#include "furrow/loop/dataset.h"
#include "furrow/loop/effects.h"
#include "furrow/loop/report.h"

namespace furrow::loop::detail {

// The flattened (row, output) observations of a dataset, with their measurement uncertainty.
struct ObservationSet {
  struct Key {
    std::size_t row;
    Output output;
  };
  std::vector<Key> keys;
  std::vector<double> measured, sigma_measured;
  std::vector<bool> defaulted;
  std::vector<Observation> templates;  // row/point fields filled, model fields empty
  std::size_t row_count = 0;
  std::size_t size() const { return keys.size(); }
};
ObservationSet build_observations(const Dataset& ds, double default_relative_uncertainty);

// Model noise from replicate seeds: per observation the sd of ONE run, its own sample variance
// combined (by degrees of freedom) with its output's pool, because 3-4 seeds alone give a very
// rough variance. Rows with a resolved mean (|mean| > 2 sd) pool a relative variance, sum(var) /
// sum(mean^2); rows near zero pool the absolute variance (assessment.cpp says why).
struct NoiseEstimate {
  std::vector<double> mean;       // per observation, mean over seeds
  std::vector<double> sd_single;  // per observation, sd of one run
  std::vector<ModelNoise> per_output;
};
NoiseEstimate estimate_noise(const ObservationSet& obs,
                             const std::vector<std::vector<double>>& per_seed);

// Judge a model state: residuals, chi-square test with dof = N - fitted, structure, errors.
// `cv_model` are the leave-one-row-out predictions (== model when nothing was fitted).
Assessment assess(const ObservationSet& obs, std::span<const double> model,
                  std::span<const double> sigma_model, std::span<const double> cv_model,
                  int fitted_parameters, double alpha);

// Leave-one-row-out predictions of the linearised one-parameter model y = y0 + J d with
// d in [lo, hi]; returns the predictions and adds the CV chi-square into `cv_chi2`.
std::vector<double> loo_predictions(const ObservationSet& obs, std::span<const double> y0,
                                    std::span<const double> jacobian, std::span<const double> sigma,
                                    double lo, double hi, double& cv_chi2);

// The fitted parameter from the final runs bed by bed, its sigma carrying the beds' scatter and
// its 95 % interval (bedwise_estimate.cpp says how). `per_bed`: each final bed's outputs per
// observation; `at`: the parameter they ran at; `jacobian`, `sigma`: the response's slope and each
// observation's sigma; `data_inflation`: chi2 / dof of the fitted model (>= 1 is used).
struct BedwiseEstimate {
  double parameter = 0;  // the mean of `per_bed`, clamped to [lo, hi]
  double sigma = std::numeric_limits<double>::infinity();
  double sigma_data = 0, sigma_beds = 0;  // its two parts (sigma = their hypot)
  double dof = 0;                         // Welch-Satterthwaite, for the t quantile
  double low95 = 0, high95 = 0;
  std::vector<double> per_bed;  // the estimate from each bed alone
};
BedwiseEstimate bedwise_estimate(const ObservationSet& obs,
                                 const std::vector<std::vector<double>>& per_bed,
                                 std::span<const double> jacobian, std::span<const double> sigma,
                                 double at, double lo, double hi, double data_inflation);

}  // namespace furrow::loop::detail
