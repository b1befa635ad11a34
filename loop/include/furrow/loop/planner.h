#pragma once
// The loop as a pure state machine. It never runs a simulation itself: next_batch() says which
// simulations it needs, submit_results() takes their outputs, and report() gives the findings.
// The server runs each batch as ordinary runs through its queue; run_loop() (driver.h) runs them
// through a function. Stages: baseline + replicate seeds -> sensitivities of every candidate
// (common random numbers on one or more beds; a step that stays below the noise or bends is
// enlarged once) -> ranking and decision -> Gauss-Newton iterations of the chosen effect (on the
// same beds) -> final re-simulation on every seed (-> with confirm_fidelity, the baseline and the
// fitted model at a finer fidelity); with max_effects > 1, the same again for a further effect on
// top of the fitted ones while the residual stays more than noise. The sequential design
// (LoopDesign) puts a surrogate screen before the sensitivities and probes only the contenders;
// the screen may run at a cheaper fidelity (screen_fidelity).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "furrow/loop/dataset.h"
#include "furrow/loop/report.h"
#include "furrow/loop/sim_request.h"

namespace furrow::loop {

// How the candidates' sensitivities are sampled (docs/loop.md "The sequential design").
enum class LoopDesign {
  // Every candidate probed at every operating point on every sensitivity bed.
  kFull,
  // The decision first, the probes where it needs them: no screening when the baseline already
  // fixes the verdict (its residual is consistent with noise, or too few rows); otherwise every
  // candidate probed once at a few design points (the centre of each tool's operating points
  // and the extreme of each variable that varies), each on another bed, and its response over
  // the operating point taken from a linear surrogate through them; only the contenders (within
  // the ambiguity margin plus contender_window_bic of the best) then get the full design's
  // probes at every point.
  kSequential,
};
std::string_view loop_design_name(LoopDesign design);
// Throws std::invalid_argument naming the allowed values.
LoopDesign parse_loop_design(std::string_view name);

struct LoopOptions {
  std::vector<std::string> effects;            // candidate names; empty = the whole registry
  std::uint64_t base_seed = 1;                 // the common bed seed
  int replicates = 3;                          // extra seeds base_seed+1 .. for model noise (>= 2)
  // Beds the sensitivity probes and the fit iterations run on (1 .. replicates + 1; the first
  // ones of base_seed ..): every response is the MEAN over these beds of the paired difference
  // (same bed, effect on minus off). 1 = the common bed only (cheapest). Where one bed's response
  // deviates much from the mean response (a chaotic packing: the report's crn_noise_ratio well
  // above ~0.2, as at the mini fidelity), a single bed biases the fitted parameter by that bed's
  // deviation, which no uncertainty of the fit includes; averaging over S beds cuts that bias by
  // sqrt(S) and puts the fit on the same beds as the final judgement (S = replicates + 1).
  int sensitivity_seeds = 1;
  double default_relative_uncertainty = 0.10;  // where a row gives no uncertainty
  double alpha_residual = 0.01;                // chi-square test "residual is more than noise"
  double alpha_add = 0.01;            // family level of the likelihood-ratio test to add an effect
                                      // (Bonferroni: each effect is tested at alpha_add / #effects)
  double ambiguity_bic_margin = 6;    // best must beat the second by this much BIC ("strong")
  double min_snr = 3;                 // a sensitivity step must stand this far above the noise
  double max_nonlinearity = 0.25;     // above: flagged nonlinear (fit still refined by real runs)
  int min_rows_to_add = 3;            // fewer measured rows cannot cross-validate an effect
  int max_fit_iterations = 3;         // Gauss-Newton steps with real simulations
  // The runoff: when the best candidate passes the add rules and other contenders' linearised
  // BICs are within this of the best's, each of them is fitted with real simulations before the
  // decision, which then compares their simulated BICs (the add and ambiguity rules again). A
  // linearised fit extrapolates a chord over the probes; where a response changes its shape
  // with its value it misjudges the chi-square by tens (the synthetic adhesion whose fingerprint
  // grows with its value: 26 BIC; loop_synthetic_test, RunoffRecoversAnEffectItsLinearised-
  // FitMisjudged), and on the DEM at mini a nonlinear free-rolling disc was added 12.7 BIC ahead
  // of tool friction (docs/loop.md "Detectable is not distinguishable"). 0: no runoff.
  double runoff_bic_margin = 30;
  double fit_tolerance_sigmas = 0.1;  // stop when a step is below this fraction of sigma_p
  std::string fidelity = "test";
  // The current model's effects (neutral = furrow's baseline).
  scenarios::Effects base_effects;
  // How many effects the loop may add (1 .. 3). Forward selection: when a stage has added an
  // effect and the residual is still more than noise, the next stage is a loop of its own with
  // the fitted effects in base_effects, the remaining candidates, and the previous stage's final
  // runs as its baseline (no simulation is repeated); each stage's add test is charged as the
  // first's (likelihood ratio, BIC, cross-validation, Bonferroni over the candidates left).
  int max_effects = 1;
  LoopDesign design = LoopDesign::kFull;
  // Sequential design: a candidate whose surrogate BIC is within ambiguity_bic_margin plus this
  // of the best's is a contender (refined at every point); the slack covers the surrogate's own
  // error, so that a candidate the full design would have counted is not screened out.
  double contender_window_bic = 10;
  // The sequential design's screen at a cheaper fidelity ("" = the loop's own): the screen's
  // probes and a baseline at each design point run there on the design point's bed, and their
  // responses are carried to the loop's fidelity by a correction learned from those paired
  // baselines (per tool and output, loop-fidelity baseline over screen-fidelity baseline: a
  // relative response assumed the same at both fidelities; report.h, FidelityCorrection). The
  // contenders' probes, the fit and the decision stay at `fidelity`. Needs design kSequential.
  std::string screen_fidelity;
  // Beds each design point is screened on (0 .. replicates + 1), the screen's responses their
  // mean: 0 = every bed where the screen runs at another fidelity (its paired differences there
  // are noisier: a coarser bed's chaos), else one (the bed of a contender's first slot).
  int screen_beds = 0;
  // A finer fidelity to confirm an explained verdict at ("" = none; not `fidelity` itself):
  // every point with furrow's baseline and with the fitted effects on the common bed (2 runs a
  // point), and the claim stands only if the fitted effects improve the chi-square there by the
  // add rules' bar; otherwise the verdict is not_confirmed (report.h, Confirmation).
  std::string confirm_fidelity;
  // The fitted parameter's interval from a profile of real simulations (docs/loop.md "The
  // fitted parameter's interval"): after the final runs, every point on every bed at two more
  // values, the simulated value -+ max(3 sigma, the probes' gap), and the chi-square's parabola
  // through the three gives the value, the measurements' sigma and where the interval ends. Where
  // the response's slope is itself noisy (a switch effect's secant from two sensitivity beds in
  // a chaotic bed) the linearised sigma is too small; the profile measures how fast the
  // chi-square actually rises. Costs 2 x points x beds runs.
  bool profile_interval = false;
};

class LoopPlanner {
 public:
  // Throws std::invalid_argument on an empty dataset, unknown effect or bad option (the message
  // names the option and its allowed range).
  LoopPlanner(Dataset dataset, LoopOptions options);
  ~LoopPlanner();
  LoopPlanner(LoopPlanner&&) noexcept;
  LoopPlanner& operator=(LoopPlanner&&) noexcept;

  // The simulations needed next; empty when done(). Throws std::logic_error if the previous
  // batch still has results outstanding.
  std::vector<SimRequest> next_batch();
  // Results of the current batch, in any order and any number of calls. Throws
  // std::invalid_argument for an unknown id, a duplicate, or a missing output the dataset needs.
  void submit_results(std::span<const SimResult> results);
  bool done() const;
  std::string stage() const;  // for progress displays ("sensitivity", "fit (effect 2)", ...)
  // Throws std::logic_error before done().
  const LoopReport& report() const;

 private:
  struct State;  // one stage: the loop for one effect on top of the fitted ones
  std::vector<std::unique_ptr<State>> stages_;
  LoopReport report_;  // the whole loop's, made when the last stage is done
  void next_stage_or_finish();
};

}  // namespace furrow::loop
