// The fitted parameter's 95 % interval against the truth, on the SYNTHETIC ANALYTIC SIMULATOR
// (synthetic_model.h: a closed-form response, not the DEM), where the beds respond unequally.
//
// A chaotic packing responds to an effect more or less strongly than the mean bed (the DEM's
// common-random-number noise ratio 0.4 - 0.7 at the test fidelity, docs/loop.md); the synthetic
// model's bed_response_sd 0.3 scales each bed's response by its own gain 1 + 0.3 N(0, 1). Until
// 26 December the loop's sigma came from the fit's curvature alone, the observations taken as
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

Coverage coverage(const SyntheticModel& model, const std::string& name, double truth) {
  Coverage c;
  LoopOptions o;
  o.sensitivity_seeds = 2;  // as the service's loops at the test fidelity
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

}  // namespace
}  // namespace furrow::loop
