// The fitted parameter's 95 % interval against the truth, on the SYNTHETIC ANALYTIC SIMULATOR
// (synthetic_model.h: a closed-form response, not the DEM), where the beds respond unequally.
//
// A chaotic packing responds to an effect more or less strongly than the mean bed (the DEM's
// common-random-number noise ratio 0.4 - 0.7 at the test fidelity, docs/loop.md); the synthetic
// model's bed_response_sd 0.3 scales each bed's response by its own gain 1 + 0.3 N(0, 1). Until
// 25 December the loop's sigma came from the fit's curvature alone, the observations taken as
// independent, while a bed's gain moves all its observations together: on these cases its 95 %
// interval held the truth in 15 - 16 of 40 draws (a free-rolling disc through the service: 0.62
// +- 0.067 N m against a 0.3 N m truth). The interval now carries the spread of the estimates the
// final runs give bed by bed (docs/loop.md "The fitted parameter's interval").
//
// Each draw has its own measurement noise and its own beds (base_seed 1, 11, 21, ...), so the
// draws are independent realisations of the beds' gains. For a calibrated interval the hits are
// Binomial(n, 0.95); with n = 40, P(hits <= 34) = 1.4 %: at least 35 of 40 must hit (and if the
// effect is missed in some draw, the same 87.5 % of those explained).
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "furrow/loop/driver.h"
#include "furrow/loop/effects.h"
#include "synthetic_data.h"

namespace furrow::loop {
namespace {

using testing::SyntheticModel;

constexpr int kDraws = 40;

struct Coverage {
  int explained = 0, covered = 0;
  double mean_width = 0;
};

Coverage coverage(const SyntheticModel& model, const std::string& name, double truth,
                  bool profile = false) {
  Coverage c;
  LoopOptions o;
  o.sensitivity_seeds = 2;  // as the service's loops at the test fidelity
  o.profile_interval = profile;
  for (int k = 0; k < kDraws; ++k) {
    const Dataset ds = testing::synthetic_dataset(model, effects_with(find_effect(name), truth),
                                                  20000 + k, name);
    o.base_seed = 1 + 10 * static_cast<std::uint64_t>(k);
    LoopPlanner planner(ds, o);
    const auto added = added_effects(run_loop(planner, model));
    if (added.size() != 1 || added[0].name != name) continue;
    ++c.explained;
    c.covered += added[0].low95 <= truth && truth <= added[0].high95;
    c.mean_width += added[0].high95 - added[0].low95;
  }
  c.mean_width /= std::max(1, c.explained);
  std::cout << name << " " << truth << " (bed response sd " << model.bed_response_sd
            << ", parameter noise " << model.noise_rel_param << (profile ? ", profiled" : "")
            << "): the interval holds the truth in " << c.covered << " of " << c.explained
            << " draws that added it (" << kDraws << " draws), mean width " << c.mean_width
            << "\n";
  return c;
}

const std::vector<std::pair<std::string, double>> kCases = {
    {"free_rolling_disc", 0.6}, {"tool_adhesion", 4500}, {"rolling_resistance", 0.12}};

void expect_calibrated(const Coverage& c, const std::string& name) {
  EXPECT_GE(c.explained, kDraws - 2) << name;  // the effects are clear signals
  EXPECT_GE(c.covered, 0.875 * c.explained) << name;
}

TEST(FittedInterval, HoldsTheTruthAtItsRateWhereBedsRespondUnequally) {
  SyntheticModel model;
  model.bed_response_sd = 0.3;
  for (const auto& [name, truth] : kCases) expect_calibrated(coverage(model, name, truth), name);
}

// Where every bed responds alike the beds' part is the small parameter-dependent noise only
// (noise_rel_param): the interval stays calibrated (mean widths 0.091 N m, 0.73 kPa, 0.019 here
// against 0.43, 3.9 kPa and 0.105 where the beds scatter).
TEST(FittedInterval, HoldsTheTruthWhereBedsRespondAlike) {
  const SyntheticModel model;
  for (const auto& [name, truth] : kCases) expect_calibrated(coverage(model, name, truth), name);
}

// The profile (LoopOptions::profile_interval): the chi-square of real runs at three values, its
// parabola's minimum and curvature. Calibrated where the beds scatter, and where the runs'
// parameter-dependent noise (noise_rel_param 0.03, which common random numbers cannot cancel)
// makes the sensitivities' slopes noisy: 35 - 40 of 40 in every case (the linearised-slope
// interval on the latter: 35 - 38).
TEST(FittedInterval, ProfiledHoldsTheTruthAtItsRate) {
  SyntheticModel scatter;
  scatter.bed_response_sd = 0.3;
  SyntheticModel noisy;
  noisy.noise_rel_param = 0.03;
  for (const SyntheticModel& model : {scatter, noisy})
    for (const auto& [name, truth] : kCases)
      expect_calibrated(coverage(model, name, truth, true), name);
}

// Where the response is linear in the parameter and the runs are noise-free, the chi-square is
// exactly a parabola in the parameter: the profile's three points give the least-squares value
// and the curvature's sigma exactly, which are what the bed-by-bed step gives with the exact
// slope (every bed alike, no spread). Rolling resistance is linear in the synthetic model.
TEST(FittedInterval, ProfileIsExactOnAParabola) {
  SyntheticModel model;
  model.noise_rel = 0;
  model.noise_rel_param = 0;
  const Dataset ds = testing::synthetic_dataset(
      model, effects_with(find_effect("rolling_resistance"), 0.12), 7300, "exact");
  LoopOptions o;
  LoopPlanner plain(ds, o);
  const LoopReport linear = run_loop(plain, model);
  o.profile_interval = true;
  LoopPlanner profiled(ds, o);
  const LoopReport p = run_loop(profiled, model);
  ASSERT_TRUE(p.profile.has_value()) << p.summary;
  ASSERT_TRUE(linear.fitted_parameter && linear.fitted_sigma_data && p.fitted_sigma_data);
  EXPECT_NEAR(*p.fitted_parameter, *linear.fitted_parameter, 1e-9);
  EXPECT_NEAR(*p.fitted_sigma_data / *linear.fitted_sigma_data, 1.0, 1e-6);
  EXPECT_DOUBLE_EQ(*p.fitted_sigma_beds, 0.0);
  EXPECT_TRUE(p.profile->bounded_low && p.profile->bounded_high);
  // Its cost: the two values on every bed at every point (17 points, 4 beds).
  EXPECT_EQ(p.simulations.at("profile"), 2 * 17 * 4);
  EXPECT_EQ(linear.simulations.count("profile"), 0u);
}

}  // namespace
}  // namespace furrow::loop
