// The planner's protocol: batches, purposes, seeds, common random numbers, averaged rows and the
// errors a caller (the server's queue glue) can make.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include "furrow/loop/driver.h"
#include "furrow/loop/effects.h"
#include "furrow/loop/planner.h"
#include "synthetic_data.h"

namespace furrow::loop {
namespace {

Dataset small_dataset() {
  return testing::synthetic_dataset(testing::SyntheticModel{}, {}, 1, "small");
}

TEST(LoopPlanner, FirstBatchIsBaselineAndReplicatesOfEverySubPoint) {
  Dataset ds = small_dataset();
  ds.rows[0].points = {ds.rows[0].points[0], ds.rows[0].points[0]};  // a 2-point mean row
  ds.rows[0].points[1].tilt_deg = 20;
  LoopOptions o;
  o.replicates = 3;
  LoopPlanner p(ds, o);
  EXPECT_EQ(p.stage(), "baseline");
  const auto batch = p.next_batch();
  const std::size_t sub_points = ds.rows.size() + 1;
  ASSERT_EQ(batch.size(), sub_points * 4);
  std::map<std::uint64_t, int> per_seed;
  std::set<std::uint64_t> ids;
  for (const auto& r : batch) {
    ++per_seed[r.seed];
    ids.insert(r.id);
    EXPECT_TRUE(r.effect.empty());
    EXPECT_EQ(r.purpose, r.seed == o.base_seed ? Purpose::kBaseline : Purpose::kReplicate);
    EXPECT_EQ(r.fidelity, "test");
  }
  EXPECT_EQ(ids.size(), batch.size());
  EXPECT_EQ(per_seed.size(), 4u);
  for (const auto& [seed, n] : per_seed) EXPECT_EQ(n, static_cast<int>(sub_points)) << seed;
  EXPECT_THROW(p.next_batch(), std::logic_error);  // results outstanding
  EXPECT_THROW(p.report(), std::logic_error);
}

TEST(LoopPlanner, RowsSharingAPointShareItsRuns) {
  // Three field zones at one operating point (like Table 3) need one run per seed, not three.
  Dataset ds = small_dataset();
  ds.rows.resize(3);
  ds.rows[1].points = ds.rows[0].points;
  ds.rows[2].points = ds.rows[0].points;
  LoopPlanner p(ds, LoopOptions{});
  const auto batch = p.next_batch();
  EXPECT_EQ(batch.size(), 4u);  // one point x 4 seeds
  for (const auto& r : batch) EXPECT_EQ(r.point_index, 0u);
}

TEST(LoopPlanner, SecondEffectBuildsOnTheFirst) {
  // A second round keeps the first effect's fitted value in every request's effects.
  LoopOptions o;
  o.base_effects = effects_with(find_effect("rolling_resistance"), 0.12);
  o.effects = {"tool_adhesion"};
  const testing::SyntheticModel model;
  LoopPlanner p(small_dataset(), o);
  auto batch = p.next_batch();
  for (const auto& r : batch) EXPECT_EQ(r.effects.rolling_resistance, 0.12);
  std::vector<SimResult> results;
  for (const auto& r : batch) results.push_back({r.id, model(r)});
  p.submit_results(results);
  batch = p.next_batch();
  for (const auto& r : batch) {
    EXPECT_EQ(r.effects.rolling_resistance, 0.12);
    EXPECT_EQ(r.effects.tool_adhesion_pa, r.parameter);
  }
}

TEST(LoopPlanner, SensitivityUsesTheCommonSeedAndTwoSteps) {
  const testing::SyntheticModel model;
  LoopPlanner p(small_dataset(), LoopOptions{});
  auto batch = p.next_batch();
  std::vector<SimResult> results;
  for (const auto& r : batch) results.push_back({r.id, model(r)});
  p.submit_results(results);
  EXPECT_EQ(p.stage(), "sensitivity");
  batch = p.next_batch();
  std::map<std::string, std::set<double>> params;
  for (const auto& r : batch) {
    EXPECT_EQ(r.seed, LoopOptions{}.base_seed);  // common random numbers
    params[r.effect].insert(r.parameter);
    const auto& e = find_effect(r.effect);
    const double ref = e.is_switch ? e.reference : e.neutral;
    // Neutral strictly inside the range (tool friction 1 in 0.2..2, the gradient 0 in -5..20):
    // one probe each side, a chord across the neutral value; neutral at a bound: 1 and 2 steps.
    const bool inside = !e.is_switch && e.min < ref && ref < e.max;
    if (r.purpose == Purpose::kSensitivityStep1) {
      EXPECT_DOUBLE_EQ(r.parameter, inside ? ref - e.fd_step : ref + e.fd_step) << r.effect;
    }
    if (r.purpose == Purpose::kSensitivityStep2) {
      EXPECT_DOUBLE_EQ(r.parameter, inside ? ref + e.fd_step : ref + 2 * e.fd_step) << r.effect;
    }
    if (r.purpose == Purpose::kSensitivityRef) {
      EXPECT_TRUE(e.is_switch);
    }
  }
  EXPECT_EQ(params.size(), default_candidates().size());  // the effects, not the unstated inputs
  EXPECT_EQ(params["free_rolling_disc"].size(), 3u);   // reference (on) + two steps
  EXPECT_EQ(params["rolling_resistance"].size(), 2u);  // neutral is the baseline run itself
  EXPECT_EQ(params["tool_friction"], (std::set<double>{0.75, 1.25}));
  EXPECT_EQ(params["strength_depth_gradient"], (std::set<double>{-4, 4}));
}

// sensitivity_seeds = S: every probe (and every fit iteration) runs on the first S beds, the
// same configuration bed by bed, and nothing else changes.
TEST(LoopPlanner, SensitivityOnSeveralBedsRunsEachProbeOnEachBed) {
  const testing::SyntheticModel model;
  LoopOptions o;
  o.sensitivity_seeds = 3;
  LoopPlanner p(small_dataset(), o);
  auto batch = p.next_batch();
  std::vector<SimResult> results;
  for (const auto& r : batch) results.push_back({r.id, model(r)});
  p.submit_results(results);
  batch = p.next_batch();
  std::map<std::pair<std::string, double>, std::multiset<std::uint64_t>> seeds;
  for (const auto& r : batch) seeds[{r.effect, r.parameter}].insert(r.seed);
  const std::size_t points = small_dataset().rows.size();
  for (const auto& [config, s] : seeds) {
    EXPECT_EQ(s.size(), 3 * points) << config.first << " " << config.second;
    for (std::uint64_t seed : {1, 2, 3}) EXPECT_EQ(s.count(seed), points) << config.first;
  }
  o.sensitivity_seeds = o.replicates + 2;
  try {
    LoopPlanner bad(small_dataset(), o);
    FAIL() << "sensitivity_seeds above replicates + 1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sensitivity_seeds must be in [1, replicates + 1 = 4]"),
              std::string::npos)
        << e.what();
  }
}

TEST(LoopPlanner, StepBelowNoiseIsEnlargedOnceThenInsensitive) {
  // An impossible signal-to-noise demand: every candidate gets one retry with a 4x step (as far
  // as its range allows), then is "insensitive" and cannot be added.
  LoopOptions o;
  o.min_snr = 1e9;
  const testing::SyntheticModel model;
  const auto truth = effects_with(find_effect("rolling_resistance"), 0.12);
  LoopPlanner p(testing::synthetic_dataset(model, truth, 5, "x"), o);
  std::vector<std::string> stages;
  std::map<std::string, std::set<double>> retry_params;
  while (!p.done()) {
    stages.push_back(p.stage());
    const auto batch = p.next_batch();
    std::vector<SimResult> results;
    for (const auto& r : batch) {
      if (stages.back() == "sensitivity_retry") retry_params[r.effect].insert(r.parameter);
      results.push_back({r.id, model(r)});
    }
    p.submit_results(results);
  }
  ASSERT_EQ(stages.size(), 3u);
  EXPECT_EQ(stages[2], "sensitivity_retry");
  // rolling_resistance: range 0..0.3, step 0.05: 4x = 0.2 > room (0.3 - 0)/2 = 0.15.
  EXPECT_EQ(retry_params["rolling_resistance"], (std::set<double>{0.15, 0.3}));
  // tool_adhesion: step 1500 Pa, 4x = 6000 > room 5000.
  EXPECT_EQ(retry_params["tool_adhesion"], (std::set<double>{5000, 10000}));
  // Two-sided: each side 4x its step, as far as the range allows on that side. Tool friction
  // (step 0.25, range 0.2..2 around 1): 1 - 0.8 and 1 + 1.0; the gradient (step 4 /m, range
  // -5..20 around 0): -5 and +16.
  EXPECT_EQ(retry_params["tool_friction"], (std::set<double>{0.2, 2.0}));
  EXPECT_EQ(retry_params["strength_depth_gradient"], (std::set<double>{-5, 16}));
  const auto& r = p.report();
  for (const auto& s : r.ranking) EXPECT_EQ(s.status, "insensitive") << s.name;
  EXPECT_FALSE(r.added_effect.has_value());
  EXPECT_EQ(r.verdict, Verdict::kUnexplained);  // the injected residual is there, unattributed
}

TEST(LoopPlanner, RejectsBadResultsAndOptions) {
  const testing::SyntheticModel model;
  LoopPlanner p(small_dataset(), LoopOptions{});
  EXPECT_THROW(p.submit_results(std::vector<SimResult>{}), std::logic_error);  // no batch yet
  const auto batch = p.next_batch();
  EXPECT_THROW(p.submit_results(std::vector<SimResult>{{999999, {}}}), std::invalid_argument);
  Outputs missing = model(batch[0]);
  missing[Output::kDraft].reset();
  try {
    p.submit_results(std::vector<SimResult>{{batch[0].id, missing}});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lacks output draft_n"), std::string::npos);
  }
  // The planner is unchanged by the refused result: the good one is still accepted.
  p.submit_results(std::vector<SimResult>{{batch[0].id, model(batch[0])}});
  EXPECT_THROW(p.submit_results(std::vector<SimResult>{{batch[0].id, model(batch[0])}}),
               std::invalid_argument);  // duplicate

  LoopOptions bad;
  bad.effects = {"rolling_resistance", "moisture"};
  EXPECT_THROW(LoopPlanner(small_dataset(), bad), std::invalid_argument);
  bad = {};
  bad.replicates = 1;
  EXPECT_THROW(LoopPlanner(small_dataset(), bad), std::invalid_argument);
}

TEST(LoopPlanner, ReportSerialisesToJsonAndMarkdown) {
  const testing::SyntheticModel model;
  const auto truth = effects_with(find_effect("rolling_resistance"), 0.12);
  LoopPlanner p(testing::synthetic_dataset(model, truth, 3, "rr"), LoopOptions{});
  std::vector<std::string> stages;
  const LoopReport r =
      run_loop(p, model, [&](const std::string& stage, std::size_t) { stages.push_back(stage); });
  EXPECT_EQ(stages.front(), "baseline");
  EXPECT_EQ(stages.back(), "final");
  const std::string json = to_json(r);
  for (const char* key : {"\"verdict\": \"explained\"", "\"added_effect\": \"rolling_resistance\"",
                          "\"ranking\"", "\"before\"", "\"after\"", "\"rmse_cv\"", "\"low95\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  const std::string md = to_markdown(r);
  for (const char* key : {"# Loop report: rr", "## Error before and after", "## Ranking",
                          "| 1 | rolling_resistance |", "## Rules"})
    EXPECT_NE(md.find(key), std::string::npos) << key;
  EXPECT_EQ(r.simulations.at("final"), 4 * 17);  // every point on every seed
  // Common random numbers: the synthetic noise is 3 % shared by a seed plus 0.5 % that changes
  // with the parameter, so sd(diff) / (sqrt 2 sd(one run)) = 0.5 / sqrt(3^2 + 0.5^2) = 0.164.
  // Estimated from 4 seeds x 17 points (51 dof) plus the noise of sd(one run): within x/ 1.5.
  const double crn = 0.005 / std::hypot(0.03, 0.005);
  for (const char* o : {"draft_n", "vertical_n", "throw_total_m"}) {
    EXPECT_GT(r.crn_noise_ratio.at(o), crn / 1.5) << o;
    EXPECT_LT(r.crn_noise_ratio.at(o), crn * 1.5) << o;
  }
  // A ratio that small needs no warning; a large one on a single sensitivity bed does, and more
  // sensitivity beds silence it.
  EXPECT_EQ(md.find("**Warning:**"), std::string::npos);
  LoopReport chaotic = r;
  chaotic.crn_noise_ratio["draft_n"] = 0.6;
  EXPECT_NE(to_markdown(chaotic).find("**Warning:** the sensitivities and the fit ran on ONE bed"),
            std::string::npos);
  chaotic.options["sensitivity_seeds"] = "3";
  EXPECT_EQ(to_markdown(chaotic).find("**Warning:**"), std::string::npos);
}

}  // namespace
}  // namespace furrow::loop

namespace furrow::loop {
namespace {

// The shipped disc dataset has one row: the loop must refuse to add an effect from it (nothing
// to cross-validate against), whatever the simulator says. The synthetic simulator stands in for
// furrow here: this tests the rule and the averaged-row bookkeeping, not the physics.
TEST(ShippedDatasets, OneRowCannotAddAnEffect) {
  const char* src = std::getenv("FURROW_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  const Dataset ds = read_dataset_file(std::string(src) + "/datasets/disc_soilbin_tilt_mean.csv");
  LoopPlanner p(ds, LoopOptions{});
  const LoopReport r = run_loop(p, testing::SyntheticModel{});
  EXPECT_FALSE(r.added_effect.has_value());
  EXPECT_NE(r.decision.find("fewer than 3"), std::string::npos) << r.decision;
  EXPECT_EQ(r.simulations.at("baseline"), 3);   // three tilts on the common seed
  EXPECT_EQ(r.simulations.at("replicate"), 9);  // and on three more seeds
  ASSERT_EQ(r.before.observations.size(), 2u);
  EXPECT_TRUE(r.before.observations[0].sigma_defaulted);  // no sd/se in the source: 10 %
  EXPECT_DOUBLE_EQ(r.before.observations[0].sigma_measured, 1.8);
  EXPECT_DOUBLE_EQ(r.before.observations[0].tilt_deg, 10);  // mean of 0, 10, 20
}

}  // namespace
}  // namespace furrow::loop
