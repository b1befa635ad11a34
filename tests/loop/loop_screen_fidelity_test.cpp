// The sequential design's screen at a cheaper fidelity (LoopOptions::screen_fidelity; docs/loop.md
// "The screen at a cheaper fidelity") on the SYNTHETIC ANALYTIC SIMULATOR (synthetic_model.h: a
// closed-form response, not the DEM). Its cheap fidelity scales every force by 1.6 x (1 + 0.15
// (depth / 37.5 mm - 1)), 1.44 .. 1.84 over the dataset's depths, baseline and effects alike, and
// adds 3 % relative noise: a coarser bed's larger forces and chaos. The screen learns one factor
// per tool and output from its paired baselines, so the depth slope is the part of the
// difference it cannot learn. The claim: the same verdicts as the screen at the loop's own
// fidelity, with the screen's runs moved to the cheap fidelity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>

#include "furrow/loop/driver.h"
#include "furrow/loop/effects.h"
#include "loop_outcome.h"
#include "synthetic_data.h"

namespace furrow::loop {
namespace {

using testing::outcome;
using testing::simulations;
using testing::SyntheticModel;

constexpr double kGain = 1.6, kDepthSlope = 0.15;

SyntheticModel cheap_model() {
  SyntheticModel m;
  m.scaled_fidelity = "mini";
  m.cheap_force_gain = kGain;
  m.cheap_gain_depth_slope = kDepthSlope;
  m.cheap_extra_noise = 0.03;
  return m;
}

// The cheap fidelity's force gain over the dataset's depths (synthetic_points: 12.5 .. 75 mm).
double gain_at(double depth_m) { return kGain * (1 + kDepthSlope * (depth_m / 0.0375 - 1)); }
const double kLowestGain = gain_at(0.0125), kHighestGain = gain_at(0.075);

struct Compared {
  LoopReport own, cheap, own_other_beds;
};
Compared run_three(const Dataset& ds, const SyntheticModel& model) {
  LoopOptions o;
  o.design = LoopDesign::kSequential;
  LoopPlanner own(ds, o);
  LoopOptions c = o;
  c.screen_fidelity = "mini";
  LoopPlanner cheap(ds, c);
  o.base_seed += 10;
  LoopPlanner other(ds, o);
  return {run_loop(own, model), run_loop(cheap, model), run_loop(other, model)};
}

struct Tally {
  int changed = 0, changed_by_beds = 0;
  int own_runs = 0, cheap_runs_at_loop_fidelity = 0, cheap_runs_cheap = 0;
  std::vector<double> size_own, size_cheap, cosine_cheap;
  void add(const Compared& c, const std::string& what) {
    changed_by_beds += outcome(c.own_other_beds) != outcome(c.own);
    if (outcome(c.cheap) != outcome(c.own)) {
      ++changed;
      std::cout << what << ": cheap screen " << outcome(c.cheap) << ", own screen "
                << outcome(c.own) << " (own screen on beds 11 - 14: " << outcome(c.own_other_beds)
                << ")\n";
    }
    own_runs += simulations(c.own);
    const auto& by = c.cheap.simulations_by_fidelity;
    cheap_runs_at_loop_fidelity += by.count("test") ? by.at("test") : 0;
    cheap_runs_cheap += by.count("mini") ? by.at("mini") : 0;
    for (const auto& s : c.own.ranking)
      if (s.screen_size_ratio) size_own.push_back(*s.screen_size_ratio);
    for (const auto& s : c.cheap.ranking) {
      if (s.screen_size_ratio) size_cheap.push_back(*s.screen_size_ratio);
      if (s.screen_cosine) cosine_cheap.push_back(*s.screen_cosine);
    }
    // Every correction the cheap screen learned lies between the gains of the depths it saw,
    // widened by three of its noise's standard errors (model noise 3 % + 0.5 % and the cheap
    // fidelity's 3 %, at each of >= 2 design points). Only forces are scaled.
    for (const auto& f : c.cheap.fidelity_corrections) {
      const bool force = f.output == Output::kDraft || f.output == Output::kVertical ||
                         f.output == Output::kLateral;
      const double noise = 3 * std::hypot(0.03, 0.03) / std::sqrt(static_cast<double>(f.points));
      const double lo = force ? 1 / kHighestGain : 1.0, hi = force ? 1 / kLowestGain : 1.0;
      EXPECT_GE(f.gain, lo * (1 - noise)) << what << " " << f.tool << " " << output_name(f.output);
      EXPECT_LE(f.gain, hi * (1 + noise)) << what << " " << f.tool << " " << output_name(f.output);
    }
  }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// 20 noise draws per case: each effect of the registry injected, noise only, an effect outside
// the registry. The yardstick for an outcome change is the screen at the loop's own fidelity on
// other beds: a verdict near a rule's threshold turns on the runs it rests on.
TEST(ScreenFidelity, ACheaperScreenKeepsTheOutcomesAndMovesTheScreenThere) {
  const SyntheticModel model = cheap_model();
  SyntheticModel hidden = model;
  hidden.hidden_coarse_particles = true;
  constexpr int kDraws = 20;
  const std::pair<const char*, double> injected[] = {
      {"rolling_resistance", 0.12}, {"tool_friction", 1.4},         {"tool_adhesion", 4500},
      {"free_rolling_disc", 0.6},   {"strength_depth_gradient", 12}, {"rate_damping", 0.35}};
  Tally all;
  for (const auto& [name, value] : injected)
    for (int k = 0; k < kDraws; ++k)
      all.add(run_three(testing::synthetic_dataset(
                            model, effects_with(find_effect(name), value), 1000 + k, name),
                        model),
              std::string(name) + " draw " + std::to_string(k));
  for (int k = 0; k < kDraws; ++k) {
    all.add(run_three(testing::synthetic_dataset(model, {}, 4000 + k, "noise"), model),
            "noise only draw " + std::to_string(k));
    const Compared h =
        run_three(testing::synthetic_dataset(hidden, {}, 5000 + k, "hidden"), model);
    EXPECT_EQ(h.cheap.verdict, Verdict::kUnexplained) << k;
    all.add(h, "outside the registry draw " + std::to_string(k));
  }
  std::cout << "outcome changed by the cheap screen in " << all.changed
            << " loops (the own screen on other beds: " << all.changed_by_beds << "); runs: own "
            << all.own_runs << ", cheap screen " << all.cheap_runs_at_loop_fidelity << " at test + "
            << all.cheap_runs_cheap << " at mini; screen / probes size ratio, median: own "
            << median(all.size_own) << ", cheap " << median(all.size_cheap) << " (cosine "
            << median(all.cosine_cheap) << ")\n";
  EXPECT_LE(all.changed, all.changed_by_beds);
  // The screen's runs left the loop's fidelity (its extra baselines went with them).
  EXPECT_LT(all.cheap_runs_at_loop_fidelity, all.own_runs);
  EXPECT_GT(all.cheap_runs_cheap, 0);
  // What the correction cannot learn is the depth slope: a response carried over by one factor
  // per tool and output is off by at most the ratio of the gains the design points span, so the
  // cheap screen's predicted size stands to the own screen's within that ratio.
  ASSERT_FALSE(all.size_cheap.empty());
  const double ratio = median(all.size_cheap) / median(all.size_own);
  EXPECT_GE(ratio, kLowestGain / kHighestGain);
  EXPECT_LE(ratio, kHighestGain / kLowestGain);
}

// The options: only with the sequential design, and not the loop's own fidelity.
TEST(ScreenFidelity, BadOptionsNameTheOption) {
  const Dataset ds = testing::synthetic_dataset(cheap_model(), {}, 1, "options");
  LoopOptions o;
  o.screen_fidelity = "mini";
  try {
    LoopPlanner p(ds, o);
    ADD_FAILURE() << "the full design took a screen fidelity";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("screen_fidelity"), std::string::npos) << e.what();
  }
  o.design = LoopDesign::kSequential;
  o.screen_fidelity = o.fidelity;
  try {
    LoopPlanner p(ds, o);
    ADD_FAILURE() << "the loop's own fidelity taken as the screen's";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("screen_fidelity"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace furrow::loop
