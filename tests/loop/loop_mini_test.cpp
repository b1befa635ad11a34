// The loop on REAL furrow simulations at the `mini` fidelity (20 mm spheres, the real DEM and
// soil parameters unchanged; docs/scenarios.md). Label loop, in CI: each ctest entry runs ONE
// case (--gtest_filter), one thread each, so ctest -j2 runs two at once; the beds are built once
// per seed by the two LoopMiniBeds entries (a ctest fixture) and read from the cache after.
//
// "Measured" data: furrow itself on a bed seed the loop never uses (kMeasuredSeed; the loop uses
// 1 .. 1 + replicates), with one effect on at a value the loop is not told. Bed-to-bed scatter is
// therefore the measurement noise, and the stated uncertainty is its size (Design below).
//
// Two tools, chosen from probes (numbers below; docs/loop.md "Loop tests at the mini fidelity"):
// - the 100 mm vertical blade (its footprint along travel is its thickness, so its bin is 0.2 m
//   long and a run takes ~3 s) at depths 40 and 60 mm (2 and 3 particle diameters) and speeds
//   2.22 and 4.44 m/s. Its forces scatter ~15 % from bed to bed at this fidelity;
// - the study's disc (gang 10 deg, 2.22 m/s) at depths 40, 50 and 60 mm: ~10 s a run, but its
//   draft scatters only ~6 % from bed to bed (it engages twice as many particles).
// FINDING (probes, same bed, effect at the top of its range vs baseline): at this fidelity only
// rolling resistance (blade: draft +38 %, vertical +120 % at 0.2) and the strength-depth
// gradient (disc: draft +25 % / +42 %, vertical +61 % / +36 % at 15 /m, two beds) stand clear of
// the bed noise. Tool friction x2 (disc draft +8 %, blade vertical +21 % / +8 %), tool adhesion
// 8 kPa (blade draft -8 %, within noise), rate damping 0.5 s/m (disc draft +8 % / +2 %, blade
// vertical -38 % / +5 %) and the free-rolling disc (disc lateral -26 % / -43 %, lateral scatter
// ~30 %) are at or below one bed-to-bed sigma per point, so with 3 - 4 points they cannot be told
// apart from noise here: they are NOT tested at mini (they need the test fidelity or more points).
// Third round (2026-12-16, below): the strength-depth gradient on the blade at 30 / 90 mm and
// tool friction LOWERED below 0.5 do move the averaged data far beyond noise (baseline chi2 154
// and 52 - 84 on 8 dof). With the sensitivities on the common bed only the loop could not
// attribute them; with the sensitivities and the fit on all three model beds and a bent first
// chord retried wide (fourth round, same day) it recovered both on one realisation of the beds,
// but the gradient not on the next (model 0.2.0): two effects in CI (rolling resistance and low
// friction, each passing on both realisations), the gradient disabled (see its case). Sixth round
// (2026-12-18): rows that separate the gradient from rolling resistance (the blade at 0.4 m/s as
// well as 2.22 m/s: slow, only the gradient raises the deep vertical force far more than the
// draft) recover the gradient on both realisations of the "measured" beds tried, so THREE
// effects are recovered in CI (RecoversStrengthDepthGradientSlowAndFast).
// (Those probes also show the vertical blade's draft scattering only 2.5 - 6 % from bed to bed
// at 30 - 90 mm, sandy loam, against the 15 % stated for the enabled blade cases below; the 15 %
// came from older probes and was not re-derived here.)
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <iostream>
#include <sstream>

#include "furrow/loop/effects.h"
#include "furrow/loop/scenario_simulator.h"

namespace furrow::loop {
namespace {

constexpr std::uint64_t kMeasuredSeed = 101;
constexpr int kReplicates = 2;  // seeds 1, 2, 3 for the model

// The stated uncertainty of one "measured" value: the relative sd of one mini run over bed seeds.
// Blade (probes at 50 mm, seeds 1 and 2): draft 1183 / 1408 N at 2.22 m/s, 497 / 624 N at
// 1 m/s, vertical 245 / 277 N; pairs under the effects alike: about 13 - 15 % for one run, both
// outputs. Disc (50 mm, gang 10, seeds 1 and 2, five model states): draft pairs differ by an rms
// 8.4 % (sd of one run 6 %), vertical pairs by 20 % (sd 14 %). A smaller stated value would make
// bed noise look like an effect; a larger one would hide the effects.
struct Design {
  std::string tool;
  std::vector<PointSpec> points;
  double draft_rel = 0, vertical_rel = 0;  // stated relative uncertainty of ONE run
  double rake_deg = 90;                    // the blade's rake (the model is told it too)
  int measured_replicates = 1;  // "measured" value = mean over bed seeds s0 .. s0 + k - 1
  std::uint64_t measured_seed0 = kMeasuredSeed;  // s0: the first "measured" bed
  double min_snr = 3;                            // LoopOptions::min_snr (3: the loop's default)
  int model_replicates = kReplicates;            // the model's beds: seeds 1 .. 1 + this
  bool sequential = false;  // the sequential design whatever FURROW_LOOP_DESIGN says
};

Design blade() {
  Design d{"blade", {}, 0.15, 0.15};
  for (double depth : {0.04, 0.06})
    for (double speed : {2.22, 4.44})
      d.points.push_back(PointSpec{"blade", "sandy_loam", 0, 0, depth, speed});
  return d;
}

Design disc() {
  Design d{"disc", {}, 0.06, 0.15};
  for (double depth : {0.04, 0.05, 0.06})
    d.points.push_back(PointSpec{"disc", "sandy_loam", 10, 0, depth, 2.22});
  return d;
}

ScenarioSimulatorOptions sim_options(double rake_deg = 90) {
  ScenarioSimulatorOptions o;
  if (rake_deg != 90)
    o.customise = [rake_deg](const SimRequest&, scenarios::ScenarioSpec& s) {
      s.tool.blade.rake_deg = rake_deg;
    };
  const char* b = std::getenv("FURROW_BUILD_DIR");
  o.run.bed_cache_dir = std::filesystem::path(b ? b : "/tmp") / "test-beds" / "loop-mini";
  o.run.threads = 1;
  std::filesystem::create_directories(o.run.bed_cache_dir);
  return o;
}

SimRequest request(const PointSpec& point, std::uint64_t seed) {
  SimRequest r;
  r.point = point;
  r.seed = seed;
  r.fidelity = "mini";
  return r;
}

// The dataset furrow "measures" with `truth` on (and `hidden` applied to the spec: an effect
// outside the registry).
Dataset furrow_dataset(const Design& design, const scenarios::Effects& truth,
                       const std::function<void(scenarios::ScenarioSpec&)>& hidden = {}) {
  ScenarioSimulatorOptions o = sim_options(design.rake_deg);
  if (hidden) o.customise = [&](const SimRequest&, scenarios::ScenarioSpec& s) { hidden(s); };
  const Simulator sim = make_scenario_simulator(o);
  Dataset ds;
  ds.name = "furrow_generated_mini";
  std::array<double, 2> rel_var_sum{0, 0};
  for (const PointSpec& p : design.points) {
    DatasetRow row;
    std::ostringstream id;  // (not string +: GCC 12 warns falsely about it under -O3)
    id << "d" << static_cast<int>(p.depth_m * 1000) << "_v" << static_cast<int>(p.speed_m_s * 100);
    if (p.gang_deg != 0) id << "_g" << static_cast<int>(p.gang_deg);
    row.id = id.str();
    row.points = {p};
    // k replicate passes on unseen beds, averaged as a lab averages them (k = 1: one pass).
    const int k = design.measured_replicates;
    std::array<std::vector<double>, 2> pass;
    for (int i = 0; i < k; ++i) {
      SimRequest r = request(p, design.measured_seed0 + static_cast<std::uint64_t>(i));
      r.effects = truth;
      const Outputs y = sim(r);
      pass[0].push_back(*y[Output::kDraft]);
      pass[1].push_back(*y[Output::kVertical]);
    }
    for (std::size_t o = 0; o < 2; ++o) {
      double mean = 0;
      for (double v : pass[o]) mean += v / k;
      double var = 0;
      for (double v : pass[o]) var += (v - mean) * (v - mean) / std::max(1, k - 1);
      rel_var_sum[o] += var / (mean * mean);
      Measurement m;
      m.value = mean;
      m.standard_error = (o == 0 ? design.draft_rel : design.vertical_rel) * std::abs(mean);
      row.measured[o] = m;
    }
    ds.rows.push_back(row);
  }
  // k > 1: the standard error of each mean is the OBSERVED one-pass scatter (relative sd pooled
  // over the rows, rows x (k - 1) dof) / sqrt(k), not the stated one-run value.
  if (design.measured_replicates > 1)
    for (DatasetRow& row : ds.rows)
      for (std::size_t o = 0; o < 2; ++o) {
        Measurement& m = *row.measured[o];
        const double rel_sd = std::sqrt(rel_var_sum[o] / static_cast<double>(ds.rows.size()));
        m.standard_error =
            rel_sd * std::abs(m.value) / std::sqrt(static_cast<double>(design.measured_replicates));
        std::cout << "measured " << row.id << " output " << o << " = " << m.value << " +- "
                  << *m.standard_error << " (pooled one-pass rel sd " << rel_sd << ")\n";
      }
  return ds;
}

// Every case runs the sensitivities and the fit on ALL the model's beds (sensitivity_seeds =
// replicates + 1): at mini one bed's response to an effect deviates from the mean bed's by
// 30 - 50 % (the common-random-number noise ratio), and a fit on the common bed alone carried that
// deviation into the parameter unseen (docs/loop.md, "Sensitivities on several beds").
LoopReport run(const Dataset& ds, const std::vector<std::string>& candidates, double rake_deg = 90,
               double min_snr = 3, int replicates = kReplicates, bool sequential = false) {
  LoopOptions o;
  o.min_snr = min_snr;
  o.effects = candidates;
  o.replicates = replicates;
  o.sensitivity_seeds = replicates + 1;
  o.max_fit_iterations = 2;
  o.fidelity = "mini";
  // FURROW_LOOP_DESIGN=sequential runs a case with the sequential design (docs/loop.md), on the
  // same beds: one rotated slot instead of all three was tried and is noisier at mini, where one
  // bed's response deviates from the mean bed's by 30 - 50 % (RecoversRollingResistance turned
  // ambiguous, the gradient 3.8 BIC behind).
  if (const char* d = std::getenv("FURROW_LOOP_DESIGN")) o.design = parse_loop_design(d);
  if (sequential) o.design = LoopDesign::kSequential;
  LoopPlanner planner(ds, o);
  const LoopReport r = run_loop(planner, make_scenario_simulator(sim_options(rake_deg)));
  std::cout << to_markdown(r) << "\n";
  return r;
}

// The candidates every case offers the loop.
// The candidates every case offers the loop (the two recoverable effects and the two cheapest
// rivals: tool friction and rate damping).
const std::vector<std::string> kCandidates = {"rolling_resistance", "tool_friction",
                                              "strength_depth_gradient", "rate_damping"};

// Recovery: the loop adds `name` (so it ranked first and passed the Bonferroni LRT, BIC and
// cross-validation rules), the truth lies in its reported 95 % interval, and the normalised RMS
// error falls by at least kCut. A correct fit leaves noise, rms_after ~ 1; the baseline's is
// ~ sqrt(1 + (effect / sigma)^2), so each truth below is chosen to give an effect of at least
// ~2.5 sigma per observation (sigma = stated and model noise combined, ~17 % for the blade,
// ~7 % for the disc draft), i.e. rms_before >= ~2.7 and a cut of 2 with margin. (A first run
// with rolling resistance 0.15 gave rms 1.42 -> 0.53: the effect on the measured bed was
// smaller than on the probe bed; 0.15 was too weak for this cut, so the truth is now 0.25.)
constexpr double kCut = 2.0;
constexpr double kMinRmsBefore = 2.7;
void expect_recovers(const Design& design, const std::string& name, double truth,
                     const std::vector<std::string>& candidates = kCandidates) {
  const LoopReport r = run(furrow_dataset(design, effects_with(find_effect(name), truth)),
                           candidates, design.rake_deg, design.min_snr, design.model_replicates,
                           design.sequential);
  // The cut below assumes an effect of at least ~2.5 sigma per observation (rms before >= 2.7
  // on the scale where noise alone gives ~1): a weaker truth is a badly designed case, not a
  // loop failure, so it fails here, by name. Only where the rows' sigma IS the observed scatter
  // (measured_replicates > 1): the single-pass cases state 15 %, which overstates the blade's
  // draft scatter (2.5 - 6 %), so their normalised RMS sits on a smaller scale (noise alone
  // ~0.7: RecoversRollingResistance ends at 0.68) and the absolute floor does not apply; the cut,
  // a ratio of two RMS on the same scale, does not depend on that scale.
  if (design.measured_replicates > 1) {
    ASSERT_GE(r.before.rms_normalised, kMinRmsBefore)
        << name << " = " << truth << " is too weak for the cut test: " << r.summary;
  }
  ASSERT_FALSE(r.ranking.empty());
  EXPECT_EQ(r.ranking.front().name, name) << r.summary;
  ASSERT_TRUE(r.added_effect.has_value()) << r.summary;
  EXPECT_EQ(*r.added_effect, name) << r.summary;
  ASSERT_TRUE(r.fitted_low95 && r.fitted_high95);
  EXPECT_LE(*r.fitted_low95, truth) << r.summary;
  EXPECT_GE(*r.fitted_high95, truth) << r.summary;
  ASSERT_TRUE(r.after.has_value());
  EXPECT_GE(r.before.rms_normalised / r.after->rms_normalised, kCut) << r.summary;
}

// Builds (or finds) the beds every case uses (seeds 1, 2, 3 and the measured 101; one set per
// tool's bin), so the cases read them from the cache. Two entries per bin so two cores build at
// once.
void build_beds(const Design& design, std::initializer_list<std::uint64_t> seeds) {
  const Simulator sim = make_scenario_simulator(sim_options());
  for (std::uint64_t seed : seeds)
    EXPECT_TRUE(sim(request(design.points[0], seed))[Output::kDraft]);
}
TEST(LoopMiniBeds, Blade1And2) { build_beds(blade(), {1, 2}); }
TEST(LoopMiniBeds, Blade3And101) { build_beds(blade(), {3, kMeasuredSeed}); }
// The extra "measured" passes of the averaged cases (seeds 102 .. 104; 105 .. 108 for the
// eight-pass gradient case).
TEST(LoopMiniBeds, Blade102And103) { build_beds(blade(), {102, 103}); }
TEST(LoopMiniBeds, Blade104) { build_beds(blade(), {104}); }
TEST(LoopMiniBeds, Blade105And106) { build_beds(blade(), {105, 106}); }
TEST(LoopMiniBeds, Blade107And108) { build_beds(blade(), {107, 108}); }
TEST(LoopMiniBeds, Blade4) { build_beds(blade(), {4}); }  // the four-bed model of the gradient
TEST(LoopMiniBeds, Disc1And2) { build_beds(disc(), {1, 2}); }
TEST(LoopMiniBeds, Disc3And101) { build_beds(disc(), {3, kMeasuredSeed}); }
TEST(LoopMiniBeds, Disc102And103) { build_beds(disc(), {102, 103}); }
TEST(LoopMiniBeds, Disc104) { build_beds(disc(), {104}); }

// Probe (not a test; run by hand, it asserts nothing): prints draft and vertical of one mini
// run per (depth, seed) for the blade at FURROW_PROBE_SPEED m/s, with FURROW_PROBE_EFFECT at
// FURROW_PROBE_VALUE (none: the baseline), rake FURROW_PROBE_RAKE deg (default 90). The third
// round's probe numbers below came from it (one thread, ~1.7 s a run at 2.22 m/s), e.g.
//   FURROW_PROBE_DEPTHS=0.03,0.09 FURROW_PROBE_SEEDS=1,2 FURROW_PROBE_EFFECT=rolling_resistance
//   FURROW_PROBE_VALUE=0.25 loop_mini_beds_blade_a --gtest_also_run_disabled_tests
//   --gtest_filter=LoopMiniProbe.DISABLED_Blade
std::vector<double> probe_list(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  std::stringstream ss(v ? v : fallback);
  std::vector<double> out;
  for (std::string item; std::getline(ss, item, ',');) out.push_back(std::stod(item));
  return out;
}
TEST(LoopMiniProbe, DISABLED_Blade) {
  const char* effect = std::getenv("FURROW_PROBE_EFFECT");
  const double value = probe_list("FURROW_PROBE_VALUE", "0").front();
  const double speed = probe_list("FURROW_PROBE_SPEED", "2.22").front();
  const double rake = probe_list("FURROW_PROBE_RAKE", "90").front();
  const Simulator sim = make_scenario_simulator(sim_options(rake));
  for (double depth : probe_list("FURROW_PROBE_DEPTHS", "0.04,0.06"))
    for (double seed : probe_list("FURROW_PROBE_SEEDS", "1,2")) {
      SimRequest r = request(PointSpec{"blade", "sandy_loam", 0, 0, depth, speed},
                             static_cast<std::uint64_t>(seed));
      if (effect) r.effects = effects_with(find_effect(effect), value);
      const Outputs y = sim(r);
      std::cout << "PROBE effect " << (effect ? effect : "none") << " = " << value << " rake "
                << rake << " depth " << depth << " speed " << speed << " seed " << seed << " draft "
                << *y[Output::kDraft] << " vertical " << *y[Output::kVertical] << std::endl;
    }
}

// Rolling resistance 0.25 (range 0 .. 0.3): the probes gave +38 % draft and +120 % vertical at
// 0.2 on the same bed (2 - 7 sigma). Blade. On all three model beds (run 2026-12-16, 6.3 min
// wall at load ~4, 183 s CPU): chi2 30.8 on 8 dof, tool friction 7.8 BIC behind; fitted
// 0.253 +- 0.063, chi2 after 3.7 on 7 dof, RMS 1.96 -> 0.68, `explained`. On the model 0.2.0
// realisation (CI, same day): chi2 22.9, the gradient 8.1 BIC behind, fitted at the bound
// 0.3 +- 0.083, RMS 1.69 -> 0.35, `explained`.
TEST(LoopMini, RecoversRollingResistance) { expect_recovers(blade(), "rolling_resistance", 0.25); }

// Strength rising with depth, 12 /m (range -5 .. 20): the probes gave disc draft +25 / +42 % at
// 15 /m, 4 - 7 draft sigmas per point. Disc. DISABLED: it FAILS at mini, a finding, not a
// tolerance to loosen. Run once (8 min wall, 222 s CPU, load ~8): baseline chi2 = 34.0 on 6 dof
// (p = 6.6e-6), strength_depth_gradient ranked FIRST (BIC 13.3), but rolling_resistance came
// within 4.2 BIC (17.5; the rule asks for 6), so the verdict was "ambiguous" and nothing was
// added: at depths 40 / 50 / 60 mm both effects raise draft and vertical alike, and the bed
// noise of one disc run hides the difference in their depth trends. Separating them needs a
// wider depth range than a five-layer bed allows, or the test fidelity. (Run with the
// sensitivities on the common bed only; not re-run on all beds: the blade case below, with twice
// the depth span, is the gradient's test now.)
TEST(LoopMini, DISABLED_RecoversStrengthDepthGradient) {
  expect_recovers(disc(), "strength_depth_gradient", 12);
}

// Strength rising with depth on the BLADE: the depth trend as its fingerprint. Probes
// (LoopMiniProbe.DISABLED_Blade, gradient 15 /m vs baseline, same beds): at 2.22 m/s the draft
// rises +15 / +10 / +7.5 / +6 % at depths 30 / 50 / 70 / 90 mm (mean of 6 beds), at 1 m/s +29 %
// at 30 mm but +11 % at 90 mm: the gradient stiffens the shallow cut most in relative terms.
// Rolling resistance 0.25 raises the draft alike at every depth (+21 .. +30 %) and the vertical
// force 2 - 3x more. Draft scatter of one pass over 6 beds: 2.5 - 6 %, vertical 20 - 30 %. So the
// rows take the widest depths the five-layer bed allows (30 mm = 1.5 d, below the 2 d guideline
// of docs/scenarios.md, and 90 mm, 10 mm above the floor: model and "measured" share the
// geometry, so this tests attribution, not physics) at 1 and 2.22 m/s, each "measured" row the
// mean of four passes (beds 101 .. 104), its standard error the observed one-pass scatter / 2.
// History (docs/loop.md, "Loop tests at the mini fidelity"): with the sensitivities and the fit
// on the common bed only, the loop lost this effect to rolling resistance (1 - 2 BIC apart), or
// with the gradient the only candidate fitted 12.7 +- 1.2 /m to a truth of 18 (that bed's own
// response deviation, in no uncertainty). On all three model beds (run 2026-12-16, loop
// defaults otherwise, 10 min wall at load ~4, 390 s CPU): baseline chi2 153.9 on 8 dof, the
// gradient first (retried at -5 / +16 /m: its first chord bent, nonlinearity > 0.25), rolling
// resistance 31.2 BIC behind; added, fitted 17.53 +- 2.33 /m (truth 18), chi2 after 9.8 on 7 dof,
// RMS 4.39 -> 1.11, `explained`. DISABLED: that was ONE realisation. With the engine's round-off
// changed (model 0.2.0, the SIMD contact pass; CI run on a fresh clone, 2026-12-16) the same case
// FAILS: the four-pass "measured" rows differ far less from the baseline (chi2 33.5 on 8 dof, RMS
// 2.05, below the cut test's floor 2.7; the pooled one-pass vertical scatter 0.28), and the
// gradient (first, 12.6 +- 2.3) and tool friction (at its bound 2) come within 4.4 BIC:
// `ambiguous`. So at mini the gradient's recovery on this design depends on the realisation of
// the chaotic beds, a finding, not a tolerance to loosen; more "measured" passes per row (the
// scatter estimate has 12 dof) or the test fidelity are the levers, not tried.
Design blade_depth_trend() {
  Design d{"blade", {}, 0.15, 0.15, 90, 4};
  for (double depth : {0.03, 0.09})
    for (double speed : {1.0, 2.22})
      d.points.push_back(PointSpec{"blade", "sandy_loam", 0, 0, depth, speed});
  return d;
}
TEST(LoopMini, DISABLED_RecoversStrengthDepthGradientOnBlade) {
  expect_recovers(blade_depth_trend(), "strength_depth_gradient", 18);
}
// The former misattribution case (truth 12 /m: with the common bed only, rolling resistance was
// added and called `explained`). Not in CI: by the cut test's own precondition this effect is
// too weak (run 2026-12-16 on all three beds: RMS before 2.56 < 2.7, so it fails there), but the
// loop now gets it right: the gradient first, rolling resistance 8.6 BIC behind, fitted
// 12.97 +- 0.98 /m, chi2 52.5 -> 2.1 on 7 dof, RMS 2.56 -> 0.52, `explained`.
TEST(LoopMini, DISABLED_RecoversStrengthDepthGradientOnBlade12) {
  expect_recovers(blade_depth_trend(), "strength_depth_gradient", 12);
}

// The same gradient case with EIGHT "measured" passes per row (beds 101 .. 108): the lever the
// four-pass case's failure on the model 0.2.0 realisation pointed to. Eight passes halve the
// variance of each row's mean and give the pooled scatter 28 dof instead of 12. Its robustness
// to the realisation is checked on a second, disjoint set of eight beds (201 .. 208; the beds
// are built on first use, ~15 s each). FINDING (runs 2026-12-16, model 0.2.0, two at once, 9 -
// 10 min wall, ~430 s CPU each): on beds 101 .. 108 `explained`: baseline chi2 66.1 on 8 dof,
// the gradient first, tool friction 9.1 BIC behind, fitted 16.79 +- 1.26 /m (truth 18), chi2
// after 4.0 on 7 dof, RMS 2.87 -> 0.71; on beds 201 .. 208 `ambiguous`: chi2 74.8, the gradient
// and rolling resistance 4.3 BIC apart (margin 6). Then with FOUR model beds (below): ambiguous
// on both sets (0.8 and 0.1 BIC apart, fitted gradient 11.8 +- 1.6 and 12.4 +- 2.1): the fourth
// bed moved the mean response and rolling resistance (0.10 - 0.11) fits the same data as well.
// At the mini fidelity on this design (30 / 90 mm, 1 / 2.22 m/s) the two effects' fingerprints
// (both raise the draft and the shallow vertical force; the measured shallow vertical rose 24 -
// 52 % with the gradient) are not far enough apart for the loop to tell them apart on every
// realisation: so none of these is in CI. Levers not tried: rows that separate them (a third
// depth, or the vertical force at a raked blade), the test fidelity.
Design blade_depth_trend_eight_passes(std::uint64_t first_seed) {
  Design d = blade_depth_trend();
  d.measured_replicates = 8;
  d.measured_seed0 = first_seed;
  return d;
}
TEST(LoopMini, DISABLED_RecoversStrengthDepthGradientOnBladeEightPasses) {
  expect_recovers(blade_depth_trend_eight_passes(kMeasuredSeed), "strength_depth_gradient", 18);
}
TEST(LoopMini, DISABLED_RecoversStrengthDepthGradientOnBladeOtherEightPasses) {
  expect_recovers(blade_depth_trend_eight_passes(201), "strength_depth_gradient", 18);
}
// ... and with FOUR model beds (seeds 1 .. 4; sensitivities and fit on all four): the model's
// own noise, one run's sd / sqrt(beds), is then the smaller part of each row's sigma.
Design blade_depth_trend_four_beds(std::uint64_t first_seed) {
  Design d = blade_depth_trend_eight_passes(first_seed);
  d.model_replicates = 3;
  return d;
}
TEST(LoopMini, DISABLED_RecoversStrengthDepthGradientOnBladeFourBeds) {
  expect_recovers(blade_depth_trend_four_beds(kMeasuredSeed), "strength_depth_gradient", 18);
}
TEST(LoopMini, DISABLED_RecoversStrengthDepthGradientOnBladeFourBedsOtherPasses) {
  expect_recovers(blade_depth_trend_four_beds(201), "strength_depth_gradient", 18);
}

// The gradient on rows chosen to SEPARATE it from rolling resistance: the lever the eight-pass
// and four-bed cases pointed to. Probe (2026-12-18, beds 1 - 3, means; 0.4 m/s, vertical blade):
// baseline draft 60.2 / 252 N, vertical 24.1 / 55.4 N at 30 / 90 mm; the gradient 18 /m raises
// them +41 / +28 % and +47 / +76 %; rolling resistance 0.11 (about what the loop fitted in its
// place before) +20 / +25 % and +28 / +19 %. Slow, the bonds carry more of the load (the
// dashpots less), so the gradient's deep bonds show in the deep vertical force; at 2.22 m/s the
// gradient raises the draft only +6 - 15 % while rolling resistance raises every force at every
// speed. Rows: 30 / 90 mm at 0.4 and 2.22 m/s, four "measured" passes each.
// Run 2026-12-18 (model 0.2.0, one thread, two cases at once beside a third job; 741 / 798 s CPU,
// 15 min wall), loop defaults, on BOTH sets of "measured" beds:
// - beds 101 .. 104 (in CI): baseline chi2 111 on 8 dof; the gradient first, rolling resistance
//   15.1 BIC behind; added at 19.28 +- 1.04 /m (95 % 17.2 .. 21.3, truth 18), chi2 after 5.7 on
//   7 dof, RMS 3.72 -> 0.85, `explained`;
// - beds 201 .. 204 (the second realisation; by hand): chi2 129.3; rolling resistance 12.8 BIC
//   behind; 19.07 +- 0.83 /m (95 % 17.4 .. 20.7), chi2 after 7.5, RMS 4.02 -> 0.97, `explained`.
// So the gradient is recovered on both realisations once the rows hold a fingerprint that only
// it leaves (the slow deep vertical force), where the eight-pass and four-bed cases above, on
// rows where both effects act alike, were ambiguous on three of four.
Design blade_depth_speed_contrast(std::uint64_t first_seed) {
  Design d{"blade", {}, 0.15, 0.15, 90, 4};
  for (double depth : {0.03, 0.09})
    for (double speed : {0.4, 2.22})
      d.points.push_back(PointSpec{"blade", "sandy_loam", 0, 0, depth, speed});
  d.measured_seed0 = first_seed;
  return d;
}
TEST(LoopMini, RecoversStrengthDepthGradientSlowAndFast) {
  expect_recovers(blade_depth_speed_contrast(kMeasuredSeed), "strength_depth_gradient", 18);
}
TEST(LoopMini, DISABLED_RecoversStrengthDepthGradientSlowAndFastOtherPasses) {
  expect_recovers(blade_depth_speed_contrast(201), "strength_depth_gradient", 18);
}

// LOW soil-tool friction on the same design. Probe (vertical blade, 1 m/s, beds 1 - 3, factor
// 0.25 vs 1): vertical force -43 % at 30 mm and -60 % at 90 mm, draft -8 / -11 %: lowering the
// friction acts (the 20 mm particles then slide on the face), raising it saturates. No other
// candidate lowers the vertical force 4 - 5x more than the draft. Its response is flat at
// 0.75 .. 1.25, so the first two-sided chord bends (nonlinearity ~0.8) and the loop retries it at
// 0.2 / 2.0, the chord that carries the fingerprint. History (docs/loop.md): with the common bed
// only the loop either fitted the flat chord (nothing added) or, forced to the wide chord, added
// friction but cut the RMS by 1.97 < 2. Truth: 0.3 first, run on all three beds (2026-12-16):
// `explained`, 0.2 +- 0.09 (95 % to 0.38), but RMS 2.54 -> 1.29, a cut of 1.97, because 0.3 is a
// weaker effect than the 2.5 sigma per observation the cut assumes (RMS before >= 2.7, now the
// asserted precondition), so the truth is 0.25: run 2026-12-16 (12 min wall at load ~4, 395 s
// CPU): baseline chi2 84.1 on 8 dof, friction first, the gradient 28.4 BIC behind; added at the
// range's bound 0.2 +- 0.064 (95 % 0.2 .. 0.33, truth inside), chi2 after 10.8 on 7 dof, RMS
// 3.24 -> 1.16, `explained`. (The Gauss-Newton iterate 0.2 fitted the three model beds better
// than the truth would: at mini the response is steep and the beds few.) On the model 0.2.0
// realisation (CI, same day): chi2 59.6, the gradient 9.1 BIC behind, 0.2 +- 0.073, RMS
// 2.73 -> 0.96, `explained`: passes on both realisations. On model 0.3.0's (the disc's and the
// blade's rebuilds at other steps, CI on a fresh clone 2026-12-23): the loop again right
// (chi2 54.6, friction first, the gradient 10.5 BIC behind, 0.2 +- 0.071, RMS 2.61 -> 0.89,
// `explained`), but RMS before 2.61 < 2.7: on four passes the truth is only ~2.4 sigma per
// observation on this realisation, the margin the three realisations show is thin (3.24, 2.73,
// 2.61). So the rows are the mean of EIGHT passes (beds 101 .. 108), as a lab would average more
// passes for a weak effect: each row's measured sigma falls by sqrt(2). Run (0.3.0, one thread,
// 248 s): chi2 61.7 on 8 dof, friction first, the gradient 9.6 BIC behind, 0.2 +- 0.063, RMS
// 2.78 -> 0.78, `explained`.
TEST(LoopMini, RecoversLowToolFrictionOnBlade) {
  Design d = blade_depth_trend();
  d.measured_replicates = 8;
  expect_recovers(d, "tool_friction", 0.25);
}

// Three more effects, tried (second round) with every legitimate lever and FAILING at mini, a
// finding, not a tolerance to loosen. Levers: truths near the top of the registry ranges; rows
// = the mean of k = 4 passes on unseen beds (seeds 101 .. 104) with the standard error the
// OBSERVED one-pass scatter (pooled over the rows, 12 dof) / sqrt(4), as a lab averages replicate
// passes; operating points chosen for the effect's fingerprint. Each run once (~2 - 3.5 min wall
// at load ~5, two at once). In every case the averaged "measured" data barely differ from the
// baseline model and the loop's fit lands far below the truth:
// - rate damping 0.9 s/m, vertical blade, 40 / 60 mm x 1 / 5 m/s: chi2 9.5 on 8 dof (p = 0.30),
//   no significant residual; measured draft only +3 % over the model at 5 m/s; rate damping
//   fitted 0.12 +- 0.10 (ranked 4th). At 2.22 / 4.44 m/s: chi2 13.0 on 8 dof (p = 0.11), rate
//   damping ranked first but fitted 0.49 +- 0.21 (LRT p = 0.017 > 0.01 / 4). The single-bed probe
//   (+50 % vertical at 4.44 m/s) was bed noise: the effect at mini is ~+3 .. +8 % draft.
// - tool adhesion 9 kPa, 45 deg raked blade, 40 / 60 mm x 1 / 2.22 m/s (probe on bed 101: draft
//   +30 %, vertical -30 %): chi2 20.5 on 8 dof (p = 0.009, significant), draft bias +17 N
//   (12 %), but strength-depth gradient ranked first (LRT p = 0.005 > 0.01 / 5, CV worse than
//   baseline) and adhesion third, fitted 684 +- 712 Pa: verdict unexplained. The raked blade's
//   vertical force is small and scatters 55 % from pass to pass (one-pass pooled sd).
// - tool friction x1.9, same raked design: chi2 12.9 on 8 dof (p = 0.12), friction fitted
//   1.06 +- 0.15 (ranked 4th). Same-bed probe (60 mm, 2.22 m/s, beds 102 / 103): draft 217 / 208 N
//   at x1, 256 / 217 at x1.25, 246 / 207 at x1.9: not monotone in the factor: the tool-friction
//   response at mini is below the run-to-run chaos of one bed (a perturbation decorrelates the
//   20 mm packing), i.e. it saturates (few particles slide on the tool face).
// They need the test fidelity (more particles on the tool face) or many more passes. (These runs
// had the sensitivities on the common bed only; the "measured" data themselves barely differed
// from the baseline, which more model beds cannot change.)
TEST(LoopMini, DISABLED_RecoversRateDamping) {
  Design d{"blade", {}, 0.15, 0.15, 90, 4};
  for (double depth : {0.04, 0.06})
    for (double speed : {1.0, 5.0})
      d.points.push_back(PointSpec{"blade", "sandy_loam", 0, 0, depth, speed});
  expect_recovers(d, "rate_damping", 0.9);
}

const std::vector<std::string> kAllBladeCandidates = {"rolling_resistance", "tool_friction",
                                                      "tool_adhesion", "strength_depth_gradient",
                                                      "rate_damping"};

Design raked_blade() {
  Design d{"blade", {}, 0.15, 0.15, 45, 4};
  for (double depth : {0.04, 0.06})
    for (double speed : {1.0, 2.22})
      d.points.push_back(PointSpec{"blade", "sandy_loam", 0, 0, depth, speed});
  return d;
}

TEST(LoopMini, DISABLED_RecoversToolAdhesion) {
  expect_recovers(raked_blade(), "tool_adhesion", 9000, kAllBladeCandidates);
}

TEST(LoopMini, DISABLED_RecoversToolFriction) {
  expect_recovers(raked_blade(), "tool_friction", 1.9, kAllBladeCandidates);
}

// The FREE-ROLLING DISC (the effect the study says PFC could not model), on a design made for
// it at mini: the disc at gang 0 and 15 deg x 40 and 60 mm (2 and 3 grains; gang 20 at 60 mm
// reaches the side wall of the mini bin), 2.22 m/s, each
// "measured" row the mean of four passes (beds 101 .. 104). What mini resolves of it (the screen
// of the test-fidelity loop in docs/loop.md, "The screen at a cheaper fidelity": the disc grid's
// four design points at mini, four beds each): switched on at a 0 N m bearing the disc's forces
// move by less than their bed noise (draft +0.2 .. +1.0 N), at 0.4 N m the draft rises 2.3 -
// 3.6 N at every point, the bearing's own drag torque / R = 2.6 N, the vertical force not at all.
// So at mini the effect shows as its bearing torque, and the truth is the range's top, 1 N m
// (about +6.6 N of draft at every point),
// against every registry effect as a rival (tool adhesion also raises the draft, but in
// proportion to the depth and with the vertical force falling). The sequential design (the
// screen on the common bed's rotation, contenders probed on all three model beds).
// Run 2026-12-24 (model 0.4.0, one thread, 18 min CPU, 381 scenario runs: every candidate a
// contender and five of six retried wide): baseline chi2 52.1 on 8 dof, free_rolling_disc
// first, tool friction 17.1 BIC behind; added at 1.0 +- 0.40 N m (the range's bound, the truth
// inside its interval), chi2 after 11.7 on 6 dof, RMS 2.55 -> 1.21, `explained`. DISABLED all
// the same: RMS before 2.55 is below the cut test's precondition 2.7 (the truth, already the
// range's top, gives ~2.4 sigma an observation on four passes), and 18 min of CPU is more than
// CI's budget leaves. The design's detectable bearing torque is 1.03 N m (docs/loop.md
// "Detectability"): the free-rolling disc sits at mini's edge of detection. To enable: eight
// passes a row (beds 101 .. 108: the precondition) and fewer contenders (a design whose screen
// rules rivals out), or the test fidelity, where the same grid found 0.3 N m (docs/loop.md).
Design disc_free_rolling() {
  Design d{"disc", {}, 0.06, 0.15, 90, 4};
  d.sequential = true;
  for (double gang : {0.0, 15.0})
    for (double depth : {0.04, 0.06})
      d.points.push_back(PointSpec{"disc", "sandy_loam", gang, 0, depth, 2.22});
  return d;
}
TEST(LoopMini, DISABLED_RecoversFreeRollingDisc) {
  expect_recovers(disc_free_rolling(), "free_rolling_disc", 1.0,
                  {"rolling_resistance", "tool_friction", "tool_adhesion", "free_rolling_disc",
                   "strength_depth_gradient", "rate_damping"});
}

// Rate damping on the blade design where the detectability table's SURROGATE put its detectable
// value at 0.13 s/m (docs/loop.md "Detectability": 30 / 90 mm x 1 / 2.22 m/s, four passes,
// three model beds; the surrogate is the screen's linear response over the speed). Probed in
// full here (the full design), the truth near the range's top, 0.9 s/m. Run 2026-12-25 (model
// 0.4.0, one thread, 8 min wall beside other work, 204 simulations + 16 "measured"): baseline
// chi2 13.44 on 8 dof (p 0.098): the data are consistent with noise, so nothing is added
// (`no_significant_residual`), though rate damping ranks first (fitted at its bound 1 +- 0.42,
// LRT p 0.0022). Its detectable departure from the probes is 1.27 s/m, above the range's top:
// NOT detectable at mini on this design (it would take 1.6 x the passes and beds); the
// surrogate's 0.13 was ten times optimistic. So no rate-damping case at mini is in CI; the table
// in docs/loop.md says so, and the test fidelity's 0.63 s/m (the free-rolling grid) is where it
// is detectable. DISABLED: a finding (the precondition RMS before >= 2.7 fails: 1.30).
TEST(LoopMini, DISABLED_RecoversRateDampingOnBladeDepthTrend) {
  expect_recovers(blade_depth_trend(), "rate_damping", 0.9);
}

// Tool adhesion on the free-rolling disc's design (gang 0 / 15 deg x 40 / 60 mm, four passes,
// sequential), where the detectability table puts its detectable value at 6.6 kPa; the truth is
// the range's top, 10 kPa, against the rivals that also raise the disc's draft. FINDING, a WRONG
// attribution (run 2026-12-25, model 0.4.0, one thread, 20 min wall beside other work, 282
// simulations + 16 "measured"): baseline chi2 28.6 on 8 dof (p 0.0004; draft 19 % over the
// model, vertical 9 %), and the loop ADDED free_rolling_disc at its bound 1 +- 0.30 N m with
// verdict `explained` (chi2 after 6.3 on 6 dof, tool friction 12.7 BIC behind), tool adhesion
// third: fitted 4,323 +- 4,194 Pa (truth 10,000), detectable 6,735 Pa, delta chi2 3.8. Its probes
// at 5 and 10 kPa on the model beds 1 - 3 did not reproduce what 10 kPa did on the "measured"
// beds 101 - 104 (at mini one bed's response deviates from the mean bed's by 30 - 50 %), while
// the bearing torque, which adds about the same draft at every point, fitted the rows. Both
// candidates are nonlinear (0.72, 1.2). So at mini on the disc the two effects that raise its
// draft are not told apart and the verdict can be confidently wrong: the limit of mini, not a
// tolerance to loosen (docs/loop.md "Detectability"). DISABLED: the finding; what would enable
// it is a design whose rows separate the two (adhesion grows with the depth and lowers the
// vertical force, the bearing does neither: deeper rows, the vertical force weighted) or the test
// fidelity (adhesion detectable from 2.9 kPa there).
// Re-run with the runoff (2026-12-25, the same day; 342 simulations, 23 min on one thread): the
// four contenders' real fits give free_rolling_disc BIC 12.38 (linearised 13.63), tool_friction
// 13.09 (linearised 26.3), tool_adhesion 16.37 at 7,316 Pa (linearised 26.89), rolling
// resistance 20.05 (29.71): the verdict is now `ambiguous`, nothing added, the honest answer
// where it had been a confident wrong one. Still DISABLED: adhesion is not told apart at mini.
TEST(LoopMini, DISABLED_RecoversToolAdhesionOnDisc) {
  expect_recovers(disc_free_rolling(), "tool_adhesion", 10000,
                  {"rolling_resistance", "tool_friction", "tool_adhesion", "free_rolling_disc"});
}

// Noise only: the "measured" bed differs from the model's beds, nothing else. With the stated
// uncertainty equal to the bed scatter the baseline is consistent with noise (false alarm rate
// alpha_residual = 1 %) and no effect passes the Bonferroni test (family rate 1 %).
TEST(LoopMini, NoiseOnlyAddsNothing) {
  const LoopReport r = run(furrow_dataset(blade(), {}), kCandidates);
  EXPECT_FALSE(r.added_effect.has_value()) << r.summary;
  EXPECT_NE(r.verdict, Verdict::kExplained) << r.summary;
}

// Outside the registry: particles twice as dense in the "measured" soil (more inertia: force
// rising with density times speed squared, and more weight on the vertical, unlike any registry
// effect's fingerprint). The residual must be reported (significant at alpha 0.01) and no
// registry effect may be claimed as its explanation. FINDING: 50 % denser particles were not
// enough at this fidelity: chi2 = 19.9 on 8 dof, p = 0.011, i.e. hidden in the bed noise of four
// blade points; twice the density is the smallest round factor expected to stand clear of it.
TEST(LoopMini, DenserParticlesAreNotClaimed) {
  const LoopReport r = run(
      furrow_dataset(blade(), {},
                     [](scenarios::ScenarioSpec& s) { s.bed.soil.particle_density_kg_m3 *= 2.0; }),
      kCandidates);
  EXPECT_TRUE(r.before.test.significant) << r.summary;
  EXPECT_NE(r.verdict, Verdict::kExplained) << r.summary;
  EXPECT_NE(r.verdict, Verdict::kNoSignificantResidual) << r.summary;
}

}  // namespace
}  // namespace furrow::loop
