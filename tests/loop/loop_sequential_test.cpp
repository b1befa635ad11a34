// The sequential design (LoopDesign::kSequential, docs/loop.md "The sequential design") against
// the full design on the SYNTHETIC ANALYTIC SIMULATOR (synthetic_model.h: a closed-form response,
// not the DEM). The sequential design probes every candidate at a few design points only, takes
// its response elsewhere from a surrogate linear in the operating variables, and gives the full
// design's probes at every point only to the contenders (their beds rotated over the points);
// when the baseline alone fixes the verdict it probes nothing. Its claim is "the same verdicts
// in fewer simulations". The tests hold it to that on the synthetic cases of
// loop_synthetic_test.cpp (each effect, noise only, an effect outside the registry, two effects,
// a residual consistent with noise) and on a 6-row disc grid, and count the simulations.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <limits>
#include <numeric>
#include <set>
#include <tuple>

#include "furrow/loop/driver.h"
#include "furrow/loop/effects.h"
#include "loop_outcome.h"
#include "synthetic_data.h"

namespace furrow::loop {
namespace {

using testing::outcome;
using testing::simulations;
using testing::SyntheticModel;

struct Compared {
  LoopReport full, sequential;
  int sequential_distinct = 0;  // the sequential design's simulations behind a run cache
  LoopReport full_other_beds;   // the full design again on beds 11 - 14: its own spread
};

// The simulator behind a run cache (what furrow_loop_run --run-cache and the service's run reuse
// do): a request identical to an earlier one (point, bed, effects) is not simulated again. The
// sequential design's screen probes sit on the beds of the contenders' first slot, so a
// contender's step-2 run at a design point is the screen's.
struct CountingSimulator {
  const SyntheticModel& model;
  std::set<std::tuple<std::size_t, std::uint64_t, std::string, double>> seen;
  Outputs operator()(const SimRequest& r) {
    seen.insert({r.point_index, r.seed, r.effect, r.effect.empty() ? 0.0 : r.parameter});
    return model(r);
  }
};

Compared run_both(const Dataset& ds, const SyntheticModel& model, LoopOptions o = {}) {
  o.design = LoopDesign::kFull;
  LoopPlanner full(ds, o);
  o.design = LoopDesign::kSequential;
  LoopPlanner sequential(ds, o);
  CountingSimulator counted{model, {}};
  Compared c{run_loop(full, model), run_loop(sequential, std::ref(counted)), 0, {}};
  c.sequential_distinct = static_cast<int>(counted.seen.size());
  o.design = LoopDesign::kFull;
  o.base_seed += 10;
  LoopPlanner other(ds, o);
  c.full_other_beds = run_loop(other, model);
  return c;
}

// Where the sequential design reaches the full design's outcome (verdict and effects added),
// the fitted values agree within the full design's reported sigma: both rest on the same
// measurements, and their difference is the model noise of probes on other beds (the sequential
// design rotates them over the points), a fraction of the sigma the 4 % measurement noise sets.
// With two effects (`overlap_only`), forward selection may add them in the other order when
// their first-stage fits are close, and the first-added absorbs part of the second (docs/loop.md:
// the stages are not refitted jointly), so the values then agree only as far as their 95 %
// intervals overlap.
void expect_same_values(const Compared& c, const std::string& what, bool overlap_only) {
  auto by_name = [](std::vector<AddedEffect> v) {
    std::sort(v.begin(), v.end(), [](const auto& x, const auto& y) { return x.name < y.name; });
    return v;
  };
  const auto a = by_name(added_effects(c.full)), b = by_name(added_effects(c.sequential));
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].name, b[k].name) << what;
    if (overlap_only) {
      EXPECT_TRUE(b[k].low95 <= a[k].high95 && a[k].low95 <= b[k].high95) << what;
      continue;
    }
    EXPECT_NEAR(b[k].parameter, a[k].parameter, a[k].sigma) << what;
    EXPECT_NEAR(b[k].sigma / a[k].sigma, 1.0, 0.5) << what;
  }
}

// The sequential design's decision never rests on a surrogate alone where the rival could
// matter: at every stage, a candidate left "screened out" (ranked by the screen's surrogate, not
// probed at every point) stands more than the contender window (ambiguity margin + window) behind
// the best. Before 25 December the window was applied once, against the screen's best; a
// contender's probes can raise its BIC, and a rival screened out against the screen then sat
// within the margin of the probed best (a free-rolling disc's 8-row design through the service
// ended "ambiguous" on such a rival; here the two-effect case's draws did it).
void expect_no_screened_rival_near_the_best(const LoopReport& r, const std::string& what) {
  const LoopOptions o;
  const double window = o.ambiguity_bic_margin + o.contender_window_bic;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : r.ranking)
    if (s.status != "not applicable") best = std::min(best, s.bic);
  for (const auto& s : r.ranking) {
    if (s.status != "screened out") continue;
    EXPECT_GT(s.bic, best + window) << what << ": " << s.name << " screened out at BIC " << s.bic
                                    << ", the best at " << best;
  }
  for (const auto& later : r.further_stages) expect_no_screened_rival_near_the_best(later, what);
}

// Per case over its draws: the simulations, and how often the outcome differs from the full
// design's. A verdict near a rule's threshold (two candidates' BICs about the ambiguity margin
// apart) turns on the model noise of the runs it rests on, so the full design itself gives
// another outcome on other beds now and then; the sequential design, whose probes sit on other
// beds, must change outcomes no more often than that over all cases (`Changes`: a single case's
// few flips are too few to compare).
struct Changes {
  int sequential = 0, by_beds = 0;
};
struct Tally {
  int full = 0, sequential = 0, distinct = 0;
  int changed = 0, changed_by_beds = 0, draws = 0;
  void add(const Compared& c, const std::string& what, bool overlap_only = false) {
    ++draws;
    expect_no_screened_rival_near_the_best(c.sequential, what);
    full += simulations(c.full);
    sequential += simulations(c.sequential);
    distinct += c.sequential_distinct;
    changed_by_beds += outcome(c.full_other_beds) != outcome(c.full);
    if (outcome(c.sequential) != outcome(c.full)) {
      ++changed;
      std::cout << what << ": sequential " << outcome(c.sequential) << ", full "
                << outcome(c.full) << " (on beds 11 - 14: " << outcome(c.full_other_beds)
                << ")\n";
      return;
    }
    expect_same_values(c, what, overlap_only);
  }
  // The screen is an overhead where every candidate turns out a contender (a false alarm on
  // noise, whose candidates all fit about equally), so a single loop may cost more than the full
  // design; over a case's draws the sequential design must cost less.
  void check(const std::string& what, Changes& total) const {
    total.sequential += changed;
    total.by_beds += changed_by_beds;
    std::cout << what << ": simulations per loop, full " << full / draws << ", sequential "
              << sequential / draws << " (" << distinct / draws << " behind a run cache); "
              << "outcome other than the full design's in " << changed << " of " << draws
              << " draws (the full design on other beds: " << changed_by_beds << ")\n";
    EXPECT_LT(sequential, full) << what;
  }
};

// 40 noise draws per case: the outcome changes are rare events (0 - 3 per case), so fewer draws
// would compare noise with noise.
constexpr int kDraws = 40;

// Every synthetic case of loop_synthetic_test.cpp: each effect injected, noise only, an effect
// outside the registry, a residual within the noise, two effects with max_effects 2.
TEST(SequentialDesign, SameOutcomesAsTheFullDesignOnEverySyntheticCase) {
  const SyntheticModel model;
  Changes total;
  const std::pair<const char*, double> injected[] = {
      {"rolling_resistance", 0.12}, {"tool_friction", 1.4},         {"tool_adhesion", 4500},
      {"free_rolling_disc", 0.6},   {"strength_depth_gradient", 12}, {"rate_damping", 0.35}};
  for (const auto& [name, value] : injected) {
    Tally t;
    for (int k = 0; k < kDraws; ++k) {
      const Dataset ds = testing::synthetic_dataset(
          model, effects_with(find_effect(name), value), 1000 + k, name);
      t.add(run_both(ds, model), std::string(name) + " draw " + std::to_string(k));
    }
    t.check(name, total);
  }
  SyntheticModel hidden;
  hidden.hidden_coarse_particles = true;
  Tally noise, outside, small;
  for (int k = 0; k < kDraws; ++k) {
    const std::string draw = " draw " + std::to_string(k);
    noise.add(run_both(testing::synthetic_dataset(model, {}, 4000 + k, "noise"), model),
              "noise only" + draw);
    const Compared h = run_both(testing::synthetic_dataset(hidden, {}, 5000 + k, "hidden"), model);
    EXPECT_EQ(h.sequential.verdict, Verdict::kUnexplained) << k;
    outside.add(h, "outside the registry" + draw);
    const Compared s = run_both(
        testing::synthetic_dataset(model, effects_with(find_effect("tool_friction"), 1.04),
                                   7000 + k, "small"),
        model);
    small.add(s, "residual within noise" + draw);
    // A baseline consistent with the noise fixes the verdict: the sequential design then
    // simulates the baseline and nothing else.
    if (!s.sequential.before.test.significant) {
      EXPECT_EQ(s.sequential.verdict, Verdict::kNoSignificantResidual);
      EXPECT_EQ(simulations(s.sequential),
                s.sequential.simulations.at("baseline") + s.sequential.simulations.at("replicate"));
      EXPECT_TRUE(s.sequential.ranking.empty());
    }
  }
  noise.check("noise only", total);
  outside.check("effect outside the registry", total);
  small.check("residual within noise", total);
  scenarios::Effects two;
  find_effect("rolling_resistance").apply(two, 0.12);
  find_effect("strength_depth_gradient").apply(two, 12);
  LoopOptions o;
  o.max_effects = 2;
  Tally t;
  for (int k = 0; k < kDraws; ++k)
    t.add(run_both(testing::synthetic_dataset(model, two, 8000 + k, "two"), model, o),
          "two effects draw " + std::to_string(k), true);
  t.check("two effects, max_effects 2", total);
  std::cout << "outcomes changed over all cases: sequential design " << total.sequential
            << ", the full design on other beds " << total.by_beds << "\n";
  EXPECT_LE(total.sequential, total.by_beds);
}

// The case: a 6-row disc grid (gang 0 / 15 / 30 deg x depths 25 / 50 mm, draft, vertical
// and lateral) whose data hold a free-rolling disc. The full design as the loop was run through
// the service, with the mini tests' sensitivity beds (all 4 seeds); the sequential design on
// one rotated slot, which samples every bed too.
Dataset disc_grid(const SyntheticModel& model, const scenarios::Effects& truth,
                  std::uint64_t noise_seed) {
  Dataset ds = testing::synthetic_dataset(model, truth, noise_seed, "disc_grid");
  Dataset grid;
  grid.name = ds.name;
  for (double gang : {0.0, 15.0, 30.0})
    for (double depth : {0.025, 0.05}) {
      DatasetRow row;
      row.id = std::to_string(grid.rows.size());
      row.line = static_cast<int>(grid.rows.size()) + 2;
      row.points = {{"disc", "", gang, 0, depth, 2.22}};
      const Outputs y = model.expected(row.points[0], truth);
      for (Output out : {Output::kDraft, Output::kVertical, Output::kLateral}) {
        const auto i = static_cast<std::size_t>(out);
        const double e = testing::kMeasurementRel *
                         SyntheticModel::gaussian(SyntheticModel::point_key(row.points[0], noise_seed) ^ (i + 1));
        Measurement m;
        m.value = *y.values[i] * (1 + e);
        m.standard_error = testing::kMeasurementRel * std::abs(*y.values[i]);
        row.measured[i] = m;
      }
      grid.rows.push_back(row);
    }
  return grid;
}

TEST(SequentialDesign, SixRowDiscGridWithAFreeRollingDisc) {
  const SyntheticModel model;
  LoopOptions o;
  o.sensitivity_seeds = 4;
  Tally strong, weak, rotated;
  Changes total;
  for (int k = 0; k < kDraws; ++k) {
    const std::string draw = " draw " + std::to_string(k);
    const Dataset strong_ds =
        disc_grid(model, effects_with(find_effect("free_rolling_disc"), 0.6), 9000 + k);
    const Compared c = run_both(strong_ds, model, o);
    if (k == 0) std::cout << to_markdown(c.sequential) << "\n";
    strong.add(c, "disc grid, free-rolling 0.6 N m" + draw);
    LoopOptions one_slot = o;
    one_slot.design = LoopDesign::kSequential;
    one_slot.sensitivity_seeds = 1;
    LoopPlanner planner(strong_ds, one_slot);
    CountingSimulator counted{model, {}};
    Compared r = c;
    r.sequential = run_loop(planner, std::ref(counted));
    r.sequential_distinct = static_cast<int>(counted.seen.size());
    rotated.add(r, "disc grid, one rotated slot" + draw);
    const Compared w = run_both(disc_grid(model, {}, 9100 + k), model, o);
    weak.add(w, "disc grid, noise only" + draw);
    // Without a significant residual the sequential design stops at the baseline: 6 points x
    // 4 seeds, the 60-simulation bar met by design, not by luck.
    if (!w.sequential.before.test.significant) {
      EXPECT_EQ(simulations(w.sequential), 24) << k;
    }
  }
  strong.check("disc grid, free-rolling disc 0.6 N m", total);
  rotated.check("disc grid, free-rolling disc 0.6 N m, sequential on one rotated slot", total);
  weak.check("disc grid, noise only", total);
  EXPECT_LE(total.sequential, total.by_beds);
}

}  // namespace
}  // namespace furrow::loop
