// The loop's statistics end to end on a SYNTHETIC ANALYTIC SIMULATOR (synthetic_model.h: a
// closed-form response with a known, distinct fingerprint per effect, plus seeded model noise).
// The data are made by the same model with one effect switched on at a value the loop is not
// given, plus measurement noise of a stated size (4 %); the loop must find that effect, recover
// its parameter, and cut the error; with no effect it must add nothing; with an effect outside
// the registry it must say "unexplained" and claim nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

#include "furrow/loop/driver.h"
#include "furrow/loop/effects.h"
#include "synthetic_data.h"

namespace furrow::loop {
namespace {

using testing::SyntheticModel;

struct Injected {
  const char* effect;
  double value;
};

LoopReport run_synthetic(const Dataset& ds, const SyntheticModel& model) {
  LoopPlanner planner(ds, LoopOptions{});
  return run_loop(planner, model);
}

// RMS over the observations of (truth - baseline) / sigma_measured for the noise-free model: the
// size of the injected effect in measurement sigmas (what the loop should remove).
double injected_size_sigmas(const Dataset& ds, const SyntheticModel& model,
                            const scenarios::Effects& truth) {
  double s = 0;
  int n = 0;
  for (const auto& row : ds.rows) {
    const auto base = model.expected(row.points[0], {});
    const auto with = model.expected(row.points[0], truth);
    for (std::size_t i = 0; i < kOutputCount; ++i) {
      if (!row.measured[i]) continue;
      const double d = (*with.values[i] - *base.values[i]) / *row.measured[i]->standard_error;
      s += d * d;
      ++n;
    }
  }
  return std::sqrt(s / n);
}

// A dataset holding one effect only, to size that effect on its own.
Dataset ds_for_size(const SyntheticModel& model, const std::string& name, double value) {
  return testing::synthetic_dataset(model, effects_with(find_effect(name), value), 1, name);
}

// Each case runs the loop on kDatasets independent noise draws (different measurement-noise
// seeds), so the coverage of the reported interval is tested as a rate, not on one lucky draw.
constexpr int kDatasets = 10;

class RecoversInjectedEffect : public ::testing::TestWithParam<Injected> {};

TEST_P(RecoversInjectedEffect, RanksFirstFitsWithinUncertaintyAndCutsError) {
  const auto [name, value] = GetParam();
  const auto& info = find_effect(name);
  const scenarios::Effects truth = effects_with(info, value);
  const SyntheticModel model;
  int covered = 0;
  for (int k = 0; k < kDatasets; ++k) {
    const Dataset ds = testing::synthetic_dataset(model, truth, 1000 + k, name);
    // The injected effect is a clear signal: at least 3 measurement sigmas RMS over the points.
    ASSERT_GT(injected_size_sigmas(ds, model, truth), 3.0) << name;
    const LoopReport r = run_synthetic(ds, model);
    if (k == 0) std::cout << to_markdown(r) << "\n";
    EXPECT_TRUE(r.before.test.significant) << k;
    ASSERT_TRUE(r.added_effect.has_value()) << k << ": " << r.summary;
    EXPECT_EQ(*r.added_effect, name) << k;
    EXPECT_EQ(r.ranking.front().name, name) << k;
    EXPECT_EQ(r.verdict, Verdict::kExplained) << k << ": " << r.summary;
    ASSERT_TRUE(r.fitted_parameter && r.fitted_low95 && r.fitted_high95 && r.after);
    covered += *r.fitted_low95 <= value && value <= *r.fitted_high95;
    // Error cut: with the right effect the normalised residuals are N(0,1) up to the small
    // parameter-dependent model noise, so their RMS is about 1 (the 99 % chi-square bound for
    // N = 68 is sqrt(98/68) = 1.2; 1.3 allows for the noise the common seed cannot cancel). The
    // RMS before is at least sqrt(1 + 3^2) = 3.2, so the cut is at least 3.2 / 1.3 = 2.4: the
    // test asks for a factor 2 on the normalised RMS and on the cross-validated chi-square.
    EXPECT_LT(r.after->rms_normalised, 1.3) << k;
    EXPECT_GT(r.before.rms_normalised / r.after->rms_normalised, 2.0) << k;
    EXPECT_LT(r.after->cv_chi2, 0.5 * r.before.cv_chi2) << k;
  }
  // The true value lies inside the reported 95 % interval: for a calibrated interval the number
  // of hits is Binomial(10, 0.95), and P(hits <= 7) = 1.2 %, so at least 8 of 10 must hit.
  EXPECT_GE(covered, 8) << name;
}

INSTANTIATE_TEST_SUITE_P(
    Effects, RecoversInjectedEffect,
    ::testing::Values(Injected{"rolling_resistance", 0.12}, Injected{"tool_friction", 1.4},
                      Injected{"tool_adhesion", 4500}, Injected{"free_rolling_disc", 0.6},
                      Injected{"strength_depth_gradient", 12}, Injected{"rate_damping", 0.35}),
    [](const auto& info) { return std::string(info.param.effect); });

TEST(LoopSynthetic, NoiseOnlyAddsNothing) {
  // Each draw adds an effect with probability <= alpha_add = 1 % (Bonferroni over the six
  // candidates) and calls the baseline residual significant with probability alpha_residual =
  // 1 %; over 10 draws P(two or more false alarms) < 2 %, so at most one is tolerated.
  const SyntheticModel model;
  int added = 0, significant = 0;
  for (int k = 0; k < kDatasets; ++k) {
    const Dataset ds = testing::synthetic_dataset(model, {}, 4000 + k, "noise_only");
    const LoopReport r = run_synthetic(ds, model);
    if (k == 0) std::cout << r.summary << "\n";
    added += r.added_effect.has_value();
    significant += r.before.test.significant;
    if (!r.added_effect) {
      EXPECT_FALSE(r.after.has_value());
      EXPECT_NE(r.verdict, Verdict::kExplained);
    }
  }
  EXPECT_LE(added, 1);
  EXPECT_LE(significant, 1);
}

TEST(LoopSynthetic, EffectOutsideRegistryIsUnexplained) {
  SyntheticModel truth_model;
  truth_model.hidden_coarse_particles = true;
  const SyntheticModel model;  // the loop's simulator lacks the hidden effect
  for (int k = 0; k < kDatasets; ++k) {
    const Dataset ds = testing::synthetic_dataset(truth_model, {}, 5000 + k, "hidden_size");
    const LoopReport r = run_synthetic(ds, model);
    if (k == 0) std::cout << to_markdown(r) << "\n";
    EXPECT_TRUE(r.before.test.significant) << k;
    EXPECT_EQ(r.verdict, Verdict::kUnexplained) << k << ": " << r.summary;
    EXPECT_NE(r.summary.find("unexplained"), std::string::npos);
    // Whatever was fitted as the best available is not claimed: the residual stays significant.
    if (r.after) {
      EXPECT_TRUE(r.after->test.significant);
    }
  }
}

// Two effects in the data at once (issue 20 item 4). With max_effects 2 the loop adds one, finds
// the residual still more than noise, and adds the other on top of it (forward selection, each
// stage charged by the same likelihood-ratio, BIC and cross-validation rules); with the default
// max_effects 1 it adds one and must call the rest unexplained. Rolling resistance and the
// strength-depth gradient have distinct fingerprints (synthetic_model.h: a throw factor with no
// depth dependence against a depth slope of every force), each alone over 3 measurement sigmas
// RMS, so each stage faces a clear signal.
TEST(LoopSynthetic, RecoversTwoEffectsAtOnceWithMaxEffectsTwo) {
  const SyntheticModel model;
  scenarios::Effects truth;
  const std::map<std::string, double> injected = {{"rolling_resistance", 0.12},
                                                  {"strength_depth_gradient", 12}};
  for (const auto& [name, value] : injected) find_effect(name).apply(truth, value);
  for (const auto& [name, value] : injected)
    ASSERT_GT(injected_size_sigmas(ds_for_size(model, name, value), model,
                                   effects_with(find_effect(name), value)),
              3.0)
        << name;
  std::map<std::string, int> covered;
  for (int k = 0; k < kDatasets; ++k) {
    const Dataset ds = testing::synthetic_dataset(model, truth, 8000 + k, "two_effects");
    LoopOptions two;
    two.max_effects = 2;
    LoopPlanner planner(ds, two);
    const LoopReport r = run_loop(planner, model);
    if (k == 0) std::cout << to_markdown(r) << "\n";
    const auto added = added_effects(r);
    ASSERT_EQ(added.size(), 2u) << k << ": " << r.summary;
    EXPECT_NE(added[0].name, added[1].name);
    for (const auto& a : added) {
      ASSERT_TRUE(injected.count(a.name)) << k << ": " << a.name << " was not in the data";
      covered[a.name] += a.low95 <= injected.at(a.name) && injected.at(a.name) <= a.high95;
    }
    EXPECT_EQ(r.further_stages.size(), 1u);
    EXPECT_EQ(r.verdict, Verdict::kExplained) << k << ": " << r.summary;
    // After both, the normalised RMS is about 1, as for one effect (the bound of that test).
    ASSERT_TRUE(r.after);
    EXPECT_LT(r.after->rms_normalised, 1.3) << k;
    // One effect is not enough: with max_effects 1 the same data stay unexplained.
    LoopPlanner one(ds, LoopOptions{});
    const LoopReport r1 = run_loop(one, model);
    EXPECT_EQ(added_effects(r1).size(), 1u) << k << ": " << r1.summary;
    EXPECT_EQ(r1.verdict, Verdict::kUnexplained) << k << ": " << r1.summary;
    EXPECT_TRUE(r1.further_stages.empty());
  }
  // Binomial(10, 0.95): at least 8 of 10 intervals hold the true value (as for one effect).
  for (const auto& [name, value] : injected) EXPECT_GE(covered[name], 8) << name;
}

// max_effects 2 on data with ONE effect: the first stage explains the residual, so no second
// stage runs and nothing more is added.
TEST(LoopSynthetic, MaxEffectsTwoAddsOnlyWhatTheResidualNeeds) {
  const SyntheticModel model;
  for (int k = 0; k < 3; ++k) {
    const Dataset ds = testing::synthetic_dataset(
        model, effects_with(find_effect("rolling_resistance"), 0.12), 1000 + k, "one_effect");
    LoopOptions two;
    two.max_effects = 2;
    LoopPlanner planner(ds, two);
    const LoopReport r = run_loop(planner, model);
    EXPECT_EQ(r.verdict, Verdict::kExplained) << k << ": " << r.summary;
    ASSERT_EQ(added_effects(r).size(), 1u) << k << ": " << r.summary;
    EXPECT_TRUE(r.further_stages.empty());
  }
}

// An effect too small for the baseline's residual to stand out of the noise (chi-square p above
// alpha_residual), yet with a fingerprint a one-parameter likelihood-ratio test can see (the
// LRT's one degree of freedom against the omnibus test's 68): the loop must add nothing and
// say the residual is not significant, whatever the candidate's LRT says (issue 20: on a 6-row
// disc grid with a residual at p 0.029, tool friction passed every add test). The effect's size
// (tool friction x1.04: 0.48 measurement sigmas RMS) is chosen so that some of the ten draws
// have such a candidate, which the test asserts, so that the rule is exercised and not vacuous.
TEST(LoopSynthetic, NoEffectIsAddedToAResidualConsistentWithNoise) {
  const SyntheticModel model;
  const auto& info = find_effect("tool_friction");
  const scenarios::Effects truth = effects_with(info, 1.04);
  const double level = LoopOptions{}.alpha_add / static_cast<double>(default_candidates().size());
  int insignificant = 0, would_add = 0;
  for (int k = 0; k < kDatasets; ++k) {
    const Dataset ds = testing::synthetic_dataset(model, truth, 7000 + k, "small_effect");
    ASSERT_LT(injected_size_sigmas(ds, model, truth), 0.6);
    const LoopReport r = run_synthetic(ds, model);
    if (k == 0) std::cout << r.summary << "\n";
    const EffectScore& best = r.ranking.front();
    if (r.before.test.significant) continue;
    ++insignificant;
    would_add += best.lrt_p_value < level && best.delta_bic < 0;
    EXPECT_FALSE(r.added_effect.has_value()) << k << ": " << r.summary;
    EXPECT_EQ(r.verdict, Verdict::kNoSignificantResidual) << k << ": " << r.summary;
  }
  EXPECT_GT(insignificant, 0);
  EXPECT_GT(would_add, 0) << "no draw exercised the rule: the effect is too small or too large";
}

// Draft-only rows of the disc at one depth, speed and tilt, gang angle swept (4 rows): here
// rolling resistance, tool friction and rate damping all scale the draft by a constant factor
// (synthetic_model.h), so any one of them fits the others' data exactly.
Dataset gang_only_draft(const scenarios::Effects& truth, std::uint64_t noise_seed,
                        const SyntheticModel& model = {}) {
  Dataset ds = testing::synthetic_dataset(model, truth, noise_seed, "gang_only");
  std::vector<DatasetRow> rows;
  for (auto& row : ds.rows) {
    const auto& p = row.points[0];
    if (p.tool != "disc" || p.depth_m != 0.0375 || p.speed_m_s != 2.22 || p.tilt_deg != 0) continue;
    for (std::size_t i = 0; i < kOutputCount; ++i)
      if (i != static_cast<std::size_t>(Output::kDraft)) row.measured[i].reset();
    rows.push_back(row);
  }
  ds.rows = rows;
  return ds;
}

TEST(LoopSynthetic, IndistinguishableEffectsAreAmbiguous) {
  // The data cannot tell the three draft-scaling effects apart: the loop must say so instead of
  // naming a winner.
  const SyntheticModel model;
  const Dataset ds = gang_only_draft(effects_with(find_effect("rolling_resistance"), 0.12), 6000);
  ASSERT_EQ(ds.rows.size(), 4u);
  const LoopReport r = run_synthetic(ds, model);
  std::cout << r.summary << "\n";
  EXPECT_EQ(r.verdict, Verdict::kAmbiguous) << r.summary;
  EXPECT_FALSE(r.added_effect.has_value());
}

TEST(LoopSynthetic, InsensitiveRivalThatFitsAsWellMakesItAmbiguous) {
  // The misattribution found on the DEM at mini (docs/loop.md, third round): the true effect is
  // screened "insensitive" (its response stays below min_snr x the model noise after its retry),
  // a rival that fits the data equally well is eligible, and the loop used to add the rival with
  // the verdict "explained", a confident false claim. Here: truth tool friction x2 on the
  // gang-only draft rows, where it is a draft factor 1.15 that rate damping (draft factor
  // 1 + 0.4 k v) reproduces exactly at k = 0.169 s/m. Sizes (3 % model noise of one run, 4
  // points): tool friction's retry probes (one-sided 1.5 / 2.0, or two-sided 0.2 / 2.0) move the
  // draft 15 - 27 %, SNR ~10 - 18; rate damping's first probes (0.2 / 0.4 s/m) move it 36 %,
  // SNR ~24, its retry (0.5 / 1.0) 89 %, SNR ~59. min_snr = 30 (a user's demand for a clean
  // fingerprint, as min_snr 8 was on the DEM) puts tool friction below it after its retry and
  // rate damping above it; both preconditions are asserted from the report. The two effects'
  // linearised fits explain the same residual (the data are exactly degenerate), so their BICs
  // are within the 6-BIC margin and the only honest verdict is "ambiguous".
  LoopOptions o;
  o.effects = {"rate_damping", "tool_friction"};
  o.min_snr = 30;
  const SyntheticModel model;
  for (int k = 0; k < 5; ++k) {
    const Dataset ds = gang_only_draft(effects_with(find_effect("tool_friction"), 2.0), 6100 + k);
    LoopPlanner planner(ds, o);
    const LoopReport r = run_loop(planner, model);
    if (k == 0) std::cout << to_markdown(r) << "\n";
    ASSERT_TRUE(r.before.test.significant) << k;  // draft +15 % against 4.3 % sigma, 4 points
    std::map<std::string, const EffectScore*> by_name;
    for (const auto& s : r.ranking) by_name[s.name] = &s;
    ASSERT_EQ(by_name.at("tool_friction")->status, "insensitive") << k;
    ASSERT_NE(by_name.at("rate_damping")->status, "insensitive") << k;
    EXPECT_LT(std::abs(by_name.at("tool_friction")->bic - by_name.at("rate_damping")->bic),
              o.ambiguity_bic_margin)
        << k;
    EXPECT_EQ(r.verdict, Verdict::kAmbiguous) << k << ": " << r.summary;
    EXPECT_FALSE(r.added_effect.has_value()) << k << ": " << r.summary;
    EXPECT_NE(r.decision.find("insensitive"), std::string::npos) << r.decision;
  }
}

// The confirmation at a finer fidelity (LoopOptions::confirm_fidelity). The loop runs at a
// fidelity whose own bias is a depth trend (forces x (1 + 0.25 (depth / 37.5 mm - 1)): coarse
// grains' error, say), the data hold no effect, and the strength-depth gradient fits the bias
// away, so at the loop's fidelity the verdict would be "explained". At the unbiased
// confirmation fidelity the fitted gradient makes the fit worse, not better: the claim must not
// stand (not_confirmed). With a real gradient in the data and no fidelity bias, the same
// confirmation holds (explained, confirmed). 5 noise draws each.
TEST(LoopSynthetic, AnEffectThatOnlyExplainsTheFidelitysOwnBiasIsNotConfirmed) {
  SyntheticModel biased;
  biased.biased_fidelity = "coarse";
  biased.fidelity_depth_bias = -0.25;
  const SyntheticModel unbiased;
  LoopOptions o;
  o.fidelity = "coarse";
  o.confirm_fidelity = "paper";
  int confirmed_runs = 0;
  for (int k = 0; k < 5; ++k) {
    const Dataset none = testing::synthetic_dataset(unbiased, {}, 7300 + k, "fidelity_bias");
    LoopPlanner p(none, o);
    const LoopReport r = run_loop(p, biased);
    if (k == 0) std::cout << to_markdown(r) << "\n";
    ASSERT_TRUE(r.added_effect.has_value()) << k << ": " << r.summary;  // the bias looks like one
    // The claim never stands. Where the gradient explained the residual at the loop's fidelity
    // the confirmation ran and refused it; where the fit left a residual (unexplained, a draw of
    // the measurement noise) nothing was claimed to confirm.
    EXPECT_NE(r.verdict, Verdict::kExplained) << k << ": " << r.summary;
    if (r.confirmation) {
      ++confirmed_runs;
      EXPECT_FALSE(r.confirmation->confirmed) << k << ": " << r.summary;
      EXPECT_EQ(r.verdict, Verdict::kNotConfirmed) << k << ": " << r.summary;
      EXPECT_GT(r.confirmation->bias_rms, 1.0) << k;  // the bias is what the loop explained
      EXPECT_EQ(r.simulations.at("confirm"), 2 * 17) << k;
    }

    const Dataset real = testing::synthetic_dataset(
        unbiased, effects_with(find_effect("strength_depth_gradient"), 12), 7400 + k, "gradient");
    LoopPlanner q(real, o);
    const LoopReport t = run_loop(q, unbiased);
    EXPECT_EQ(t.verdict, Verdict::kExplained) << k << ": " << t.summary;
    ASSERT_TRUE(t.confirmation.has_value()) << k;
    EXPECT_TRUE(t.confirmation->confirmed) << k << ": " << t.summary;
  }
  EXPECT_GE(confirmed_runs, 3) << "too few draws exercised the confirmation";
}

// Beds that respond unequally (bed_response_sd 0.3: each bed's whole response to the effects
// scaled by its own gain g_k, as a chaotic packing responds). The data are made with the mean
// response (gain 1). Rolling resistance is linear in its parameter for every output of the model.
// The fit runs on the first S sensitivity beds, whose paired differences respond with their mean
// gain, and lands at p_S with gbar_S p_S = truth; the final runs put p_S on all four beds, and
// the reported value is the mean of one Gauss-Newton step from p_S on each of them alone
// (docs/loop.md "The fitted parameter's interval"), with the four beds' own chord as the slope.
// For a linear response the step from bed k lands at p_S + (truth - g_k p_S) / gbar_4, so:
//  - the reported value is truth / gbar_4 for S = 1 and S = 4 alike (within the measurements'
//    part of the sigma, 3 of it): the sensitivity beds no longer set the parameter (before
//    25 December the reported value was p_S, 0.154 here for S = 1 against 0.109 for S = 4);
//  - the beds' part of the sigma is the spread of the four steps, p_S sd(g_k) / (gbar_4 sqrt 4),
//    up to the model's small parameter noise (25 %);
//  - the 95 % interval holds the truth, which truth / gbar_4 misses by the four beds' mean gain
//    (10 % here, beyond the measurements' part alone).
TEST(LoopSynthetic, FitFollowsTheMeanResponseOfTheFinalBedsAndItsIntervalTheirScatter) {
  SyntheticModel model;
  model.bed_response_sd = 0.3;
  const double truth = 0.12;
  const Dataset ds = testing::synthetic_dataset(
      model, effects_with(find_effect("rolling_resistance"), truth), 7100, "bed_gain");
  std::vector<double> gains;
  for (std::uint64_t k = 0; k < 4; ++k) gains.push_back(model.bed_gain(LoopOptions{}.base_seed + k));
  double g4 = 0, g1 = gains[0];
  for (double g : gains) g4 += g / 4;
  double sd_g = 0;
  for (double g : gains) sd_g += (g - g4) * (g - g4) / 3;
  sd_g = std::sqrt(sd_g);
  // The two fits' beds differ by far more than the fit's precision for this seed pair (asserted,
  // so the checks below tell "follows the final beds" from "follows the sensitivity beds").
  ASSERT_GT(std::abs(g1 - g4) / g4, 0.1);
  std::map<int, double> fitted, sigma_data;
  for (int beds : {1, 4}) {
    LoopOptions o;
    o.sensitivity_seeds = beds;
    LoopPlanner planner(ds, o);
    const LoopReport r = run_loop(planner, model);
    ASSERT_TRUE(r.added_effect.has_value()) << beds << ": " << r.summary;
    ASSERT_EQ(*r.added_effect, "rolling_resistance") << r.summary;
    ASSERT_TRUE(r.simulated_parameter && r.fitted_sigma_data && r.fitted_sigma_beds);
    std::cout << beds << " sensitivity bed(s): the fit at " << *r.simulated_parameter
              << ", reported " << *r.fitted_parameter << " +- " << *r.fitted_sigma << " (data "
              << *r.fitted_sigma_data << ", beds " << *r.fitted_sigma_beds << "; 95 % "
              << *r.fitted_low95 << " .. " << *r.fitted_high95 << "); truth / gbar_4 "
              << truth / g4 << "\n";
    EXPECT_NEAR(*r.fitted_parameter, truth / g4, 3 * *r.fitted_sigma_data) << beds;
    const double beds_part = *r.simulated_parameter * sd_g / (g4 * 2);
    EXPECT_NEAR(*r.fitted_sigma_beds / beds_part, 1.0, 0.25) << beds;
    EXPECT_LE(*r.fitted_low95, truth) << beds;
    EXPECT_GE(*r.fitted_high95, truth) << beds;
    fitted[beds] = *r.fitted_parameter;
    sigma_data[beds] = *r.fitted_sigma_data;
  }
  // The truth lies beyond 1.96 of the measurements' part alone: an interval without the beds'
  // part would miss it, so the interval checks above test the beds' part.
  for (int beds : {1, 4}) EXPECT_GT(std::abs(truth - fitted[beds]), 1.96 * sigma_data[beds]);
}

TEST(LoopSynthetic, RunoffRecoversAnEffectItsLinearisedFitMisjudged) {
  // Tool adhesion 6 kPa whose draft offset grows with the gang angle in proportion to its value
  // (adhesion_gang_growth 2): a chord over its probes has, at 6 kPa, the shape of another value,
  // so its linearised chi-square is tens of BIC too high, and on the four draft-only gang rows
  // rate damping (a constant draft factor) ranked first and was added, leaving the residual
  // unexplained or, worse, "explaining" it. The runoff fits both with real simulations before
  // deciding. Over ten noise draws: without the runoff the linearised ranking must mislead in
  // most (at least 6; else this case no longer tests the runoff); with it the loop must add
  // adhesion in at least 8 (the 95 % interval holding 6 kPa in at least 7: Binomial(8, 0.95)
  // falls below 7 in 6 %) and claim the wrong effect in at most one (the 6-BIC margin is a 20:1
  // evidence ratio; one draw of ten is the binomial's slack).
  SyntheticModel model;
  model.adhesion_gang_growth = 2;
  const double truth = 6000;
  int misled = 0, recovered = 0, covered = 0, wrong = 0;
  for (int k = 0; k < kDatasets; ++k) {
    const Dataset ds =
        gang_only_draft(effects_with(find_effect("tool_adhesion"), truth), 8100 + k, model);
    ASSERT_EQ(ds.rows.size(), 4u);
    for (double margin : {0.0, LoopOptions{}.runoff_bic_margin}) {
      LoopOptions o;
      o.effects = {"rolling_resistance", "tool_adhesion", "rate_damping"};
      o.runoff_bic_margin = margin;
      LoopPlanner planner(ds, o);
      const LoopReport r = run_loop(planner, model);
      ASSERT_TRUE(r.before.test.significant) << k;
      const bool adhesion = r.added_effect && *r.added_effect == "tool_adhesion" &&
                            r.verdict == Verdict::kExplained;
      if (margin == 0) {
        EXPECT_TRUE(r.runoff.empty());
        misled += !adhesion;
        continue;
      }
      if (k == 0) std::cout << to_markdown(r) << "\n";
      recovered += adhesion;
      wrong += r.verdict == Verdict::kExplained && !adhesion;
      if (adhesion) covered += *r.fitted_low95 <= truth && truth <= *r.fitted_high95;
      if (!r.runoff.empty()) {  // listed best simulated BIC first, two or more members, reported
        EXPECT_GE(r.runoff.size(), 2u);
        EXPECT_LE(r.runoff.front().bic, r.runoff.back().bic);
        EXPECT_NE(to_markdown(r).find("| " + r.runoff.front().name + " |"), std::string::npos);
        EXPECT_NE(to_json(r).find("\"linearised_bic\""), std::string::npos);
      }
    }
  }
  std::cout << "without the runoff misled " << misled << " / " << kDatasets << "; with it "
            << recovered << " recovered (" << covered << " covered), " << wrong << " wrong\n";
  EXPECT_GE(misled, 6);
  EXPECT_GE(recovered, 8);
  EXPECT_GE(covered, 7);
  EXPECT_LE(wrong, 1);
}

}  // namespace
}  // namespace furrow::loop
