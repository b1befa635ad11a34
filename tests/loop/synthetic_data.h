#pragma once
// Synthetic "measured" datasets for the loop's statistics tests: the synthetic analytic model
// (synthetic_model.h) at the TRUE effect settings, without model noise, times (1 + e) with
// e ~ N(0, kMeasurementRel), and the standard error reported as kMeasurementRel x |true value|
// (weighting by the noisy measured value instead would bias fits low by about half a sigma).
#include <string>

#include "synthetic_model.h"

namespace furrow::loop::testing {

inline constexpr double kMeasurementRel = 0.04;  // stated measurement noise (4 %)

// 12 disc rows (gang, depth, speed and tilt sweeps) and 5 hoe rows (depth and speed).
inline std::vector<PointSpec> synthetic_points() {
  std::vector<PointSpec> pts;
  auto disc = [&](double gang, double tilt, double depth, double speed) {
    pts.push_back({"disc", "", gang, tilt, depth, speed});
  };
  for (double g : {0.0, 10.0, 20.0, 30.0}) disc(g, 0, 0.0375, 2.22);
  for (double d : {0.0125, 0.025, 0.05, 0.075}) disc(10, 0, d, 2.22);
  for (double v : {1.5, 3.0}) disc(10, 0, 0.0375, v);
  for (double t : {10.0, 20.0}) disc(10, t, 0.0375, 2.22);
  for (double d : {0.025, 0.0375, 0.05})
    pts.push_back({"hoe/single_shoot_spread", "", 0, 0, d, 2.22});
  for (double v : {1.5, 3.0}) pts.push_back({"hoe/single_shoot_spread", "", 0, 0, 0.0375, v});
  return pts;
}

inline Dataset synthetic_dataset(const SyntheticModel& truth_model, const scenarios::Effects& truth,
                                 std::uint64_t noise_seed, const std::string& name) {
  Dataset ds;
  ds.name = name;
  int line = 2;
  for (const auto& p : synthetic_points()) {
    DatasetRow row;
    row.id = std::to_string(ds.rows.size());
    row.points = {p};
    row.line = line++;
    const Outputs y = truth_model.expected(p, truth);
    for (std::size_t i = 0; i < kOutputCount; ++i) {
      if (!y.values[i]) continue;
      const double e = kMeasurementRel *
                       SyntheticModel::gaussian(SyntheticModel::point_key(p, noise_seed) ^ (i + 1));
      Measurement m;
      m.value = *y.values[i] * (1 + e);
      m.standard_error = kMeasurementRel * std::abs(*y.values[i]);
      row.measured[i] = m;
    }
    ds.rows.push_back(row);
  }
  return ds;
}

}  // namespace furrow::loop::testing
