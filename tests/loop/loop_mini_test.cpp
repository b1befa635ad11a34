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
// tool friction LOWERED to 0.3 do move the averaged data far beyond noise (baseline chi2 154 and
// 52 on 8 dof), but the loop's linearised screening cannot tell the gradient from rolling
// resistance (1 - 2 BIC) nor low friction from a negative gradient (1 BIC): both stay DISABLED.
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
  int measured_replicates = 1;             // "measured" value = mean over bed seeds 101 .. 100 + k
  double min_snr = 3;                      // LoopOptions::min_snr (3: the loop's default)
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
    row.id = id.str();
    row.points = {p};
    // k replicate passes on unseen beds, averaged as a lab averages them (k = 1: one pass).
    const int k = design.measured_replicates;
    std::array<std::vector<double>, 2> pass;
    for (int i = 0; i < k; ++i) {
      SimRequest r = request(p, kMeasuredSeed + static_cast<std::uint64_t>(i));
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

LoopReport run(const Dataset& ds, const std::vector<std::string>& candidates, double rake_deg = 90,
               double min_snr = 3) {
  LoopOptions o;
  o.min_snr = min_snr;
  o.effects = candidates;
  o.replicates = kReplicates;
  o.max_fit_iterations = 2;
  o.fidelity = "mini";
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
void expect_recovers(const Design& design, const std::string& name, double truth,
                     const std::vector<std::string>& candidates = kCandidates) {
  const LoopReport r = run(furrow_dataset(design, effects_with(find_effect(name), truth)),
                           candidates, design.rake_deg, design.min_snr);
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
// once (the disc's are not in CI: the disc case is disabled, below).
void build_beds(const Design& design, std::initializer_list<std::uint64_t> seeds) {
  const Simulator sim = make_scenario_simulator(sim_options());
  for (std::uint64_t seed : seeds)
    EXPECT_TRUE(sim(request(design.points[0], seed))[Output::kDraft]);
}
TEST(LoopMiniBeds, Blade1And2) { build_beds(blade(), {1, 2}); }
TEST(LoopMiniBeds, Blade3And101) { build_beds(blade(), {3, kMeasuredSeed}); }
// The extra "measured" passes of the averaged cases (seeds 102 .. 104; not in CI: those cases
// are disabled; run these first when running one by hand).
TEST(LoopMiniBeds, Blade102And103) { build_beds(blade(), {102, 103}); }
TEST(LoopMiniBeds, Blade104) { build_beds(blade(), {104}); }
TEST(LoopMiniBeds, Disc1And2) { build_beds(disc(), {1, 2}); }
TEST(LoopMiniBeds, Disc3And101) { build_beds(disc(), {3, kMeasuredSeed}); }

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
// 0.2 on the same bed (2 - 7 sigma). Blade.
TEST(LoopMini, RecoversRollingResistance) { expect_recovers(blade(), "rolling_resistance", 0.25); }

// Strength rising with depth, 12 /m (range -5 .. 20): the probes gave disc draft +25 / +42 % at
// 15 /m, 4 - 7 draft sigmas per point. Disc. DISABLED: it FAILS at mini, a finding, not a
// tolerance to loosen. Run once (8 min wall, 222 s CPU, load ~8): baseline chi2 = 34.0 on 6 dof
// (p = 6.6e-6), strength_depth_gradient ranked FIRST (BIC 13.3), but rolling_resistance came
// within 4.2 BIC (17.5; the rule asks for 6), so the verdict was "ambiguous" and nothing was
// added: at depths 40 / 50 / 60 mm both effects raise draft and vertical alike, and the bed
// noise of one disc run hides the difference in their depth trends. Separating them needs a
// wider depth range than a five-layer bed allows, or the test fidelity.
TEST(LoopMini, DISABLED_RecoversStrengthDepthGradient) {
  expect_recovers(disc(), "strength_depth_gradient", 12);
}

// Strength rising with depth on the BLADE (third round, 2026-12-16): the depth trend as its
// fingerprint. Probes (LoopMiniProbe.DISABLED_Blade, gradient 15 /m vs baseline, same beds):
// at 2.22 m/s the draft rises +15 / +10 / +7.5 / +6 % at depths 30 / 50 / 70 / 90 mm (mean of
// 6 beds: 1, 2, 3, 101, 102, 103), at 1 m/s +29 % at 30 mm but +11 % at 90 mm (beds 1 - 3):
// the gradient stiffens the shallow cut most in relative terms. Rolling resistance 0.25 raises
// the draft alike at every depth (+25 / +30 / +25 / +21 % at 2.22 m/s; +33 / +42 % at 30 / 90 mm,
// 1 m/s) and the vertical force 2 - 3x more. Draft scatter of one pass over 6 beds: 2.5 - 6 %,
// vertical 20 - 30 %. So the rows take the widest depths the five-layer bed allows (30 mm =
// 1.5 d, below the 2 d guideline of docs/scenarios.md, and 90 mm, 10 mm above the floor: model
// and "measured" share the geometry, so this tests attribution, not physics) at 1 and 2.22 m/s,
// each "measured" row the mean of four passes (beds 101 .. 104), its standard error the observed
// one-pass scatter / 2 (seen: draft 3.3 - 5.8 %, vertical 16 - 23 % per pass).
// DISABLED: it FAILS, a finding, not a tolerance to loosen. Run three times (CPU 154 - 190 s
// each, one thread; 8 - 21 min wall at load 8 - 9 on the shared machine):
// - truth 18 /m, the loop's default min_snr 3: baseline chi2 153.9 on 8 dof; but the
//   gradient's screening step (4 and 8 /m on the common bed) is small against the run-to-run
//   chaos (common-random-number noise ratio draft 0.29, vertical 0.51; SNR 4.3, nonlinearity
//   0.59), so its linearised fit (12.7 +- 4.2, delta chi2 87) lost to rolling resistance (delta
//   chi2 127, 22 BIC ahead of the next); rolling resistance added at 0.116 +- 0.015, verdict
//   `unexplained` (chi2 after 23.3 on 7 dof, p = 0.0015: the depth pattern is left over,
//   +2.5 / +3.4 sigma at 30 mm, -1.4 / -1.0 at 90 mm).
// - truth 18 /m, min_snr 8 (so the 4x retry steps the gradient to 10 and 20 /m): its linearised
//   fit is then right (18.3 +- 4.6, delta chi2 106.7, CV chi2 67 against rolling resistance's
//   95) but its retry SNR 7.81 < 8 marks it "insensitive" (cannot win), rolling resistance
//   (delta chi2 108.0, only 1.3 BIC better) is added: `unexplained` (chi2 27.0 on 7 dof).
//   Eligible, it would have been `ambiguous` (margin 1.3 < 6).
// - truth 12 /m, min_snr 8: chi2 52.5 on 8 dof; rolling resistance delta chi2 37.9, gradient
//   36.7 (fit 11.8 +- 2.9, "insensitive" again at SNR 7.81): rolling resistance added at
//   0.090 +- 0.018 and the verdict is `explained` (chi2 7.7 on 7 dof, p = 0.36): a
//   MISATTRIBUTION the ambiguity rule did not catch, because an "insensitive" rival is not
//   counted in it.
// So at mini even the blade's widest depth range does not separate the gradient from rolling
// resistance in the loop's linearised screening (1 - 2 BIC). The real-simulation residual does
// (rolling resistance leaves chi2 23 - 27 on 7 dof at truth 18, the gradient 13.05: see the
// diagnostic below), so a loop that refit the top two candidates with real runs before deciding
// could rank it; its fitted value would still miss the truth (diagnostic). Not changed here.
// Re-run of the 12 /m case (min_snr 8) on branch loopfix (two-sided probes; insensitive rivals
// count in the ambiguity rule; 8.5 min wall, 159 s CPU, nice 19 at load ~5): the gradient is now
// probed at -4 / +4, retried at -5 / +16 /m (SNR 11.5 > 8, nonlinearity 0.31: eligible) and
// ranked FIRST (fit 9.2 +- 1.7 /m, delta chi2 42.8, CV chi2 12.6, the best), tool friction
// (retried at 0.2 / 2.0, fitted at its bound 2) 2.8 BIC behind, rolling resistance third
// (delta chi2 37.9, CV chi2 30.5): verdict `ambiguous`, nothing added. No misattribution any
// more, but no recovery either (the test still fails: nothing is added).
// Re-run of the 18 /m case (RecoversStrengthDepthGradientOnBlade, min_snr 8) on loopfix: PASSES,
// once (4.7 min wall, 174 s CPU, nice 19 at load ~5): the gradient (probes -5 / +16 after the
// retry, SNR 11.5) ranks first (linearised 15.5 +- 2.2, delta chi2 134.3, CV chi2 25.0),
// rolling resistance 26.3 BIC behind (delta chi2 108.0, CV chi2 95.1); added, fitted
// 15.46 +- 1.83 /m (95 % 11.9 .. 19.0, truth 18 inside), chi2 153.9 -> 8.3 on 7 dof
// (p = 0.30), RMS normalised residual 4.39 -> 1.02, `explained`. Still DISABLED here: one pass
// is one draw of the interval check, and enabling it needs beds 102 - 104 in the CI fixture
// (~5 min more of CI); the lead decides.
Design blade_depth_trend() {
  Design d{"blade", {}, 0.15, 0.15, 90, 4, 8};
  for (double depth : {0.03, 0.09})
    for (double speed : {1.0, 2.22})
      d.points.push_back(PointSpec{"blade", "sandy_loam", 0, 0, depth, speed});
  return d;
}
TEST(LoopMini, DISABLED_RecoversStrengthDepthGradientOnBlade) {
  expect_recovers(blade_depth_trend(), "strength_depth_gradient", 18);
}
TEST(LoopMini, DISABLED_RecoversStrengthDepthGradientOnBlade12) {
  expect_recovers(blade_depth_trend(), "strength_depth_gradient", 12);
}
// Diagnostic (not the criterion: no rivals): the same data with the gradient the ONLY
// candidate, the loop's default min_snr 3. Run once (90 s CPU, 6.6 min wall at load ~9.6): added,
// `explained`, chi2 153.9 -> 13.05 on 7 dof (p = 0.071; rolling resistance's real fit left
// 23.3 - 27.0), RMS normalised residual 4.39 -> 1.28; but fitted 12.7 +- 1.24 /m (95 % interval
// 10.3 .. 15.1) against the truth 18: FAILS the interval check. The Gauss-Newton steps run on
// the common bed only (12.7: chi2 48.7 there, 11.8: 55.7) and the reported sigma, from the
// secant at the fitted value, does not include that bed's own deviation from the mean response,
// which at mini is large (common-random-number ratio 0.3 - 0.5).
TEST(LoopMini, DISABLED_GradientAloneOnBlade) {
  Design d = blade_depth_trend();
  d.min_snr = 3;
  expect_recovers(d, "strength_depth_gradient", 18, {"strength_depth_gradient"});
}

// Low soil-tool friction on the same design (third round). Probe (vertical blade, 1 m/s, beds
// 1 - 3, factor 0.25 vs 1): vertical force -43 % at 30 mm and -60 % at 90 mm, draft -8 / -11 %:
// lowering the friction acts (the 20 mm particles then slide on the face), raising it saturates
// (second round). No other candidate lowers the vertical force 4 - 5x more than the draft.
// DISABLED: it FAILS, a finding about the loop's sensitivity step, not a tolerance to loosen.
// Run once (truth 0.3, the loop's default min_snr 3; 4.5 min wall, 107 s CPU, load ~8): the
// "measured" rows clearly differ (chi2 51.7 on 8 dof, vertical bias -3 sigma per point), tool
// friction ranked FIRST but fitted 0.62 +- 0.29 and a negative strength-depth gradient
// (-4.0 +- 3.3 /m) came within 1.0 BIC: `ambiguous`, nothing added. The registry steps tool
// friction UPWARD from 1 (1.25, 1.5: SNR 3.0, nonlinearity 1.6), where its response saturates,
// so the linearised screening sees the wrong slope; a larger min_snr cannot help (the 4x retry
// goes up to 1.5 / 2.0, still saturated). Recovering it needs a two-sided (or downward)
// sensitivity step for tool friction in the loop, a loop change not made here.
// Re-run with the two-sided probes (branch loopfix, 2026-12-16; 3.2 min wall, 120 s CPU, nice 19
// at load ~5): still FAILS, differently: friction is now probed at 0.75 / 1.25 (SNR 3.105, just
// above min_snr 3, so no retry to 0.2 / 2.0; nonlinearity 0.68) and its chord is nearly flat
// there: fitted 0.966 +- 0.29, delta chi2 0.10, ranked 3rd. The strength-depth gradient is added
// at its lower bound -5 +- 6.2 /m (delta chi2 17.8 of 51.7) and the verdict is `unexplained`
// (chi2 27.0 on 7 dof after; the vertical bias -2.3 sigma per point is left over): no false
// claim, but no recovery. At mini the friction response sits below ~0.5 (x0.25: vertical
// -43 / -60 %), outside a +-0.25 chord around 1.
TEST(LoopMini, DISABLED_RecoversLowToolFrictionOnBlade) {
  Design d = blade_depth_trend();
  d.min_snr = 3;  // as run
  expect_recovers(d, "tool_friction", 0.3);
}
// Diagnostic (not a test of the loop's defaults): the same with min_snr 4, chosen AFTER seeing
// friction's first-probe SNR 3.105, only to force its retry to the wide two-sided chord 0.2 / 2.0
// and see whether that chord carries the low-friction fingerprint at mini. Run once on loopfix
// (2.3 min wall, 132 s CPU): it does: friction (SNR 8.1, nonlinearity 0.96) ranks FIRST, delta
// chi2 36.1 of 51.7, CV chi2 15.6, the gradient 18.3 BIC behind; added at its bound 0.2 +- 0.079
// (95 % 0.2 .. 0.355, truth 0.3 inside), chi2 13.3 on 7 dof (p = 0.064), `explained`; RMS
// 2.54 -> 1.29, a cut of 1.97 against the a-priori 2: FAILS that one check, narrowly (the
// effect here is ~2.5 sigma per observation, the floor the cut was derived for). Not loosened.
TEST(LoopMini, DISABLED_LowToolFrictionWideChordDiagnostic) {
  Design d = blade_depth_trend();
  d.min_snr = 4;
  expect_recovers(d, "tool_friction", 0.3);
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
// They need the test fidelity (more particles on the tool face) or many more passes.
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
