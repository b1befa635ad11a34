#pragma once
// What a loop study found: plain data, serialisable to JSON and Markdown (src/report_*.cpp).
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "furrow/loop/outputs.h"
#include "furrow/loop/sim_request.h"

namespace furrow::loop {

// One (row, output) comparison.
struct Observation {
  std::size_t row = 0;
  std::string row_id;
  std::string tool;
  Output output = Output::kDraft;
  double gang_deg = 0, tilt_deg = 0, depth_m = 0, speed_m_s = 0;  // mean over the row's points
  double measured = 0;
  double sigma_measured = 0;
  bool sigma_defaulted = false;  // the row gave no uncertainty: default relative one applied
  double model = 0;              // model value (mean over seeds)
  double sigma_model = 0;        // model noise of `model` (from replicate seeds)
  double sigma = 0;              // combined: sqrt(sigma_measured^2 + sigma_model^2)
  double residual = 0;           // measured - model
  double normalised = 0;         // residual / sigma
};

struct ChiSquareTest {
  double chi2 = 0;
  int dof = 0;
  double p_value = 1;
  double alpha = 0;
  bool significant = false;  // p_value < alpha
};

struct OutputBias {
  Output output = Output::kDraft;
  int n = 0;
  double mean_residual = 0;    // in the output's unit
  double mean_normalised = 0;  // in sigmas
  double z = 0;                // sum of normalised residuals / sqrt(n)
};
struct Trend {
  Output output = Output::kDraft;
  std::string variable;  // gang_deg, tilt_deg, depth_m, speed_m_s
  int n = 0;
  double slope = 0, slope_se = 0, t = 0;  // normalised residual per unit of the variable
};
struct ToolBias {
  std::string tool;
  Output output = Output::kDraft;
  int n = 0;
  double mean_normalised = 0, z = 0;
};
struct ResidualStructure {
  std::vector<OutputBias> bias;
  std::vector<Trend> trends;
  std::vector<ToolBias> tools;
  std::vector<std::string> notable;  // |z| or |t| above 2, in words
};

struct OutputError {
  Output output = Output::kDraft;
  int n = 0;
  double rmse = 0;     // in-sample, output unit
  double mare = 0;     // mean |residual| / |measured| (rows with measured != 0)
  double rmse_cv = 0;  // leave-one-row-out (equal to in-sample when nothing is fitted)
  double mare_cv = 0;
};

// A model state judged against the data.
struct Assessment {
  std::vector<Observation> observations;
  ChiSquareTest test;
  ResidualStructure structure;
  std::vector<OutputError> errors;
  double rms_normalised = 0;  // sqrt(chi2 / N)
  double cv_chi2 = 0;         // leave-one-row-out chi-square (== chi2 without fitted parameter)
};

struct ModelNoise {
  Output output = Output::kDraft;
  int dof = 0;             // pooled degrees of freedom
  double relative_sd = 0;  // pooled sd of one run / |mean|
};

// The screening of one effect (linearised around its reference with the sensitivity runs).
struct EffectScore {
  std::string name;
  std::string kind;    // "effect" or "unstated input" (effects.h, CandidateKind)
  std::string status;  // "ok", "insensitive", "nonlinear", "not applicable"
  double step = 0;     // step used (after any enlargement)
  double snr = 0;      // size of the 2-step response over the model noise (root sum of squares)
  double nonlinearity = 0;  // |y2 - 2 y1 + y0| / |y2 - y0| (sigma-weighted norms)
  double parameter = 0, parameter_sigma = 0;
  bool at_bound = false;
  double chi2 = 0, delta_chi2 = 0;  // delta = baseline - effect
  int parameters_charged = 1;
  double lrt_p_value = 1;         // P(chi2_k >= delta_chi2)
  double bic = 0, delta_bic = 0;  // delta = effect - baseline (negative = better)
  double cv_chi2 = 0;
  int rank = 0;  // 1 = best BIC
  // The smallest departure from the reference this dataset's design can detect (50 % power):
  // the one at which the expected drop in chi-square, (departure / sigma)^2 with the fit's
  // noise-only sigma (not inflated by a poor fit), reaches the add rules' bar, the larger of the
  // likelihood-ratio test's (chi-square quantile at alpha_add / candidates, k dof) and the
  // BIC's (k ln N). In the parameter's unit; infinite when the effect moves nothing. Depends on
  // the rows, their uncertainties, the fidelity's noise and the beds, not on the measured values:
  // docs/loop.md's detectability table is made of it.
  double detectable = 0;
  // Sequential design, a contender probed at every point after the screen: how its screen
  // fingerprint (the surrogate's response, carried over from the screen fidelity where that is
  // another) compares with the probes': the response each predicts at the probes' outer step
  // (a switch's jump included), sigma-weighted, as a size ratio screen / probes (1 = the screen
  // predicted the response's size) and the cosine between the two (1 = the same shape over
  // the observations). Unset for a candidate the screen left out, or without
  // a screen.
  std::optional<double> screen_size_ratio, screen_cosine;
};

// The sequential design's screen at another fidelity (LoopOptions::screen_fidelity): per tool
// and output, the factor carrying a response from the screen fidelity to the loop's, learned
// from the baselines both ran at the design points on the same beds (least squares through the
// origin: loop = gain x screen), and how far those baselines are from that proportion.
struct FidelityCorrection {
  std::string tool;
  Output output = Output::kDraft;
  int points = 0;       // design points it was learned from
  double gain = 1;      // d(loop fidelity) / d(screen fidelity)
  double misfit = 0;    // RMS of (loop - gain x screen) over RMS of loop, at those points
};

// The runoff (LoopOptions::runoff_bic_margin): a contender fitted with real simulations before
// the decision, because its linearised fit came too close to the best's to trust the ranking.
struct RunoffFit {
  std::string name;
  double linearised_bic = 0;  // its ranking's BIC (the fingerprint's linearised fit)
  double parameter = 0;       // the simulated iterate with the smallest chi-square
  double chi2 = 0;            // that iterate's chi-square (sensitivity beds, baseline's sigmas)
  double bic = 0;             // chi2 + k ln N: what the runoff's decision compares
  int iterations = 0;         // its Gauss-Newton iterates (each one run per point and bed)
};

struct FitIteration {
  int iteration = 0;
  double parameter = 0;
  double chi2 = 0;  // with the common-seed correction, against the final uncertainties
};

enum class Verdict {
  kNoSignificantResidual,  // nothing more than noise; nothing added
  kExplained,              // an effect was added and the residual is now consistent with noise
  kAmbiguous,              // effects explain it but none beats the next by the margin
  kUnexplained,            // significant residual that no registry effect removes
  // Explained at the loop's fidelity, but at the confirmation fidelity the fitted effect does
  // not improve the fit by the add rules' margin: the loop fidelity's own bias, not missing
  // physics, may be what it explained, so nothing is claimed.
  kNotConfirmed,
};
std::string_view verdict_name(Verdict v);

// One loop's report. The top level is its first stage (the first effect), except `after`,
// `verdict`, `summary` and `simulations`, which are the whole loop's; with max_effects > 1 each
// later stage is a report of its own in `further_stages`, its `before` the previous stage's fit.
struct LoopReport {
  std::string dataset;
  std::string fidelity;
  std::map<std::string, std::string> options;  // every option, as text
  std::string rules;                           // the decision rules, in words
  std::vector<ModelNoise> model_noise;
  Assessment before;
  std::vector<EffectScore> ranking;  // best first
  std::string decision;              // why the loop added what it added (or nothing)
  std::optional<std::string> added_effect;
  std::optional<double> fitted_parameter, fitted_sigma, fitted_low95, fitted_high95;
  // Where the fitted value comes from (docs/loop.md "The fitted parameter's interval"): the final
  // runs ran the effect at `simulated_parameter` on every bed (`after` judges that model, and a
  // further stage starts from it); `fitted_parameter` is the mean of one Gauss-Newton step from it
  // on each final bed alone (`fitted_per_bed`), `fitted_sigma` the hypot of the measurements' part
  // and the beds' spread, the interval Student's t on `fitted_dof` degrees of freedom.
  std::optional<double> simulated_parameter, fitted_sigma_data, fitted_sigma_beds, fitted_dof;
  std::vector<double> fitted_per_bed;
  // The slope the per-bed steps took: "chord" (the final beds' own, from the baseline) or
  // "secant" (the fit's, from the sensitivity beds: noisy where they are few and the bed chaotic,
  // which makes the measurements' sigma too small; the profile measures it instead).
  std::string fitted_slope;
  // The profile of real simulations (LoopOptions::profile_interval): the chi-square of the
  // beds' mean at three values, the simulated one in the middle, with the final judgement's
  // sigmas; the parabola through them sets `fitted_parameter` (its minimum, within the values)
  // and `fitted_sigma_data` (its curvature, sqrt(inflation / a)). An interval end the parabola
  // puts beyond the profiled values is not bounded by them and goes to the range's bound.
  struct Profile {
    std::array<double, 3> parameter{}, chi2{};
    double curvature = 0;  // a of chi2 = c + b (p - p1) + a (p - p1)^2
    bool bounded_low = false, bounded_high = false;
  };
  std::optional<Profile> profile;
  std::vector<FitIteration> fit;
  std::vector<RunoffFit> runoff;  // best simulated BIC first; empty when there was no runoff
  std::optional<Assessment> after;
  Verdict verdict = Verdict::kNoSignificantResidual;
  std::string summary;                     // one paragraph
  std::map<std::string, int> simulations;  // per purpose
  std::map<std::string, int> simulations_by_fidelity;
  // How well common random numbers cancel the bed noise, per output, from the final runs: sd over
  // seeds of (fitted - baseline) on the same seed, over sqrt(2) x the sd of one run. 0: perfect
  // cancellation; about 1: none (the sensitivities were then as noisy as independent runs).
  std::map<std::string, double> crn_noise_ratio;
  std::vector<LoopReport> further_stages;  // the second effect's stage, then the third's
  // The explained verdict checked at a finer fidelity (LoopOptions::confirm_fidelity): every
  // point with furrow's baseline and with the fitted effects, on the common bed, judged against
  // the measurements. All chi-squares use sigma = sqrt(sigma_measured^2 + sd_one_run^2), the
  // loop fidelity's one-run sd standing in for the finer one's (one seed there gives none).
  struct Confirmation {
    std::string fidelity;
    double chi2_baseline = 0, chi2_fitted = 0;  // at the confirmation fidelity, N observations
    double delta_chi2 = 0;                      // baseline - fitted
    double bar = 0;  // the add rules' bar: max(LRT quantile at alpha_add / candidates, k ln N)
    // RMS over the observations, in sigmas: the loop fidelity's bias against the confirmation
    // fidelity (baseline there minus the baseline's seed mean here), and the fitted effects'
    // change of the model at each fidelity.
    double bias_rms = 0, effect_rms_loop = 0, effect_rms_confirm = 0;
    bool confirmed = false;
  };
  std::optional<Confirmation> confirmation;
  // The fidelity the screen ran at (the loop's own unless screen_fidelity was given) and, where
  // it was another, the corrections that carried its responses over.
  std::string screen_fidelity;
  std::vector<FidelityCorrection> fidelity_corrections;
};

// Every effect the loop added, stage by stage, with its fitted parameter and 95 % interval.
struct AddedEffect {
  std::string name;
  double parameter = 0, sigma = 0, low95 = 0, high95 = 0;
};
std::vector<AddedEffect> added_effects(const LoopReport& report);

std::string to_json(const LoopReport& report, int indent = 2);
std::string to_markdown(const LoopReport& report);

}  // namespace furrow::loop
