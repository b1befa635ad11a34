// The loop on REAL furrow simulations (scenarios at the "test" fidelity). Opt-in
// (-DFURROW_LOOP_SIM_TESTS=ON, label loop): each case runs about 45 disc runs, which at the test
// fidelity took about 130 s each on the shared 2-core development machine (about an hour and a
// half per case there), far beyond the CI budget. NOT YET RUN TO COMPLETION BY ITS AUTHOR: the
// thresholds below are the synthetic tests' rules, and a failure may be a real finding about how
// distinct the DEM's fingerprints are at this fidelity.
//
// "Measured" data: furrow itself on a bed seed the loop never uses (101), with one effect on at a
// value the loop is not told, at three depths; the other bed is the measurement noise, and the
// stated uncertainty is 8 % (the seed-to-seed scatter of the vertical force seen in probes; the
// draft scattered about 4 %).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "furrow/loop/effects.h"
#include "furrow/loop/scenario_simulator.h"

namespace furrow::loop {
namespace {

constexpr double kStatedRel = 0.08;

ScenarioSimulatorOptions sim_options() {
  ScenarioSimulatorOptions o;
  const char* b = std::getenv("FURROW_BUILD_DIR");
  o.run.bed_cache_dir = std::filesystem::path(b ? b : "/tmp") / "test-beds" / "loop";
  std::filesystem::create_directories(o.run.bed_cache_dir);
  return o;
}

Dataset furrow_dataset(const scenarios::Effects& truth,
                       const std::function<void(scenarios::ScenarioSpec&)>& hidden = {}) {
  ScenarioSimulatorOptions o = sim_options();
  if (hidden) o.customise = [&](const SimRequest&, scenarios::ScenarioSpec& s) { hidden(s); };
  const Simulator sim = make_scenario_simulator(o);
  Dataset ds;
  ds.name = "furrow_generated";
  for (double depth : {0.025, 0.0375, 0.05}) {
    DatasetRow row;
    row.id = "depth_" + std::to_string(static_cast<int>(depth * 1000));
    row.points = {PointSpec{"disc", "sandy_loam", 10, 0, depth, 2.22}};
    SimRequest r;
    r.point = row.points[0];
    r.effects = truth;
    r.seed = 101;
    r.fidelity = "test";
    const Outputs y = sim(r);
    for (Output o : {Output::kDraft, Output::kVertical}) {
      Measurement m;
      m.value = *y[o];
      m.standard_error = kStatedRel * std::abs(m.value);
      row.measured[static_cast<std::size_t>(o)] = m;
    }
    ds.rows.push_back(row);
  }
  return ds;
}

LoopReport run(const Dataset& ds) {
  LoopOptions o;
  o.effects = {"rolling_resistance", "tool_friction", "tool_adhesion"};
  o.replicates = 2;
  o.max_fit_iterations = 2;
  LoopPlanner planner(ds, o);
  const LoopReport r = run_loop(planner, make_scenario_simulator(sim_options()));
  std::cout << to_markdown(r) << "\n";
  return r;
}

TEST(LoopScenarios, RecoversInjectedRollingResistance) {
  const double truth = 0.1;
  const LoopReport r = run(furrow_dataset(effects_with(find_effect("rolling_resistance"), truth)));
  ASSERT_TRUE(r.added_effect.has_value()) << r.summary;
  EXPECT_EQ(*r.added_effect, "rolling_resistance");
  EXPECT_EQ(r.verdict, Verdict::kExplained) << r.summary;
  EXPECT_LE(*r.fitted_low95, truth);
  EXPECT_GE(*r.fitted_high95, truth);
  ASSERT_TRUE(r.after.has_value());
  EXPECT_GT(r.before.rms_normalised / r.after->rms_normalised, 2.0);
}

TEST(LoopScenarios, NoiseOnlyAddsNothing) {
  const LoopReport r = run(furrow_dataset({}));
  EXPECT_FALSE(r.added_effect.has_value()) << r.summary;
  EXPECT_NE(r.verdict, Verdict::kExplained);
}

TEST(LoopScenarios, DenserParticlesOutsideTheRegistryAreNotClaimed) {
  // Bed density outside the registry: particles 30 % denser in the "measured" soil.
  const LoopReport r = run(furrow_dataset(
      {}, [](scenarios::ScenarioSpec& s) { s.bed.soil.particle_density_kg_m3 *= 1.3; }));
  EXPECT_NE(r.verdict, Verdict::kExplained) << r.summary;
}

}  // namespace
}  // namespace furrow::loop
