#pragma once
// The loop planner's state for one stage (LoopPlanner::State) and the helpers its stages share.
// Declared here; defined by stage: planner.cpp (the baseline, the sensitivities and the ranking,
// the decision, the fit, the final runs, the confirmation, the batches), planner_screen.cpp (the
// sequential design's screen and its fidelity correction) and planner_runoff.cpp (the runoff).
// Internal to the loop library.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "furrow/loop/effects.h"
#include "furrow/loop/planner.h"
#include "furrow/loop/statistics.h"
#include "internal.h"

namespace furrow::loop {

// What the stages share, formerly file-local to planner.cpp.
namespace planning {

using Vec = std::vector<double>;

enum class Stage {
  kBaseline,
  kScreen,
  kSensitivity,
  kSensitivityRetry,
  kFit,
  kFinal,
  kProfile,
  kConfirm,
  kDone
};

inline std::string stage_name(Stage s) {
  switch (s) {
    case Stage::kBaseline:
      return "baseline";
    case Stage::kScreen:
      return "screen";
    case Stage::kSensitivity:
      return "sensitivity";
    case Stage::kSensitivityRetry:
      return "sensitivity_retry";
    case Stage::kFit:
      return "fit";
    case Stage::kFinal:
      return "final";
    case Stage::kProfile:
      return "profile";
    case Stage::kConfirm:
      return "confirm";
    case Stage::kDone:
      return "done";
  }
  return "?";
}

inline std::string num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

// The non-neutral fields of an Effects, for the report ("none" = furrow's baseline).
inline std::string describe(const scenarios::Effects& e) {
  std::ostringstream os;
  for (const auto& row : scenarios::effect_table()) {
    const auto value = row.value_in(e);
    if (!value) continue;
    if (os.tellp() > 0) os << ", ";
    if (row.is_switch) os << row.name << ", ";
    os << row.field << " = " << *value;
  }
  return os.tellp() > 0 ? os.str() : "none";
}

inline double norm_over(const Vec& v, const Vec& sigma) {
  double s = 0;
  for (std::size_t i = 0; i < v.size(); ++i) s += (v[i] / sigma[i]) * (v[i] / sigma[i]);
  return std::sqrt(s);
}

// One effect's sensitivity runs (on the sensitivity beds) and its screening.
struct Candidate {
  const EffectInfo* info = nullptr;
  double step = 0;        // nominal step (signed for a one-sided probe; see set_probes)
  double p1 = 0, p2 = 0;  // parameters of the two probe runs (step1, step2)
  // Means over the sensitivity beds; y_ref = their baseline mean for continuous effects.
  Vec y_ref, y1, y2;
  bool retried = false;
  // Sequential design: probed at every point (the full design's probes) only if a contender
  // after the screen; the others keep their surrogate score.
  bool contender = true;
  // Sequential design: its probes at every point are done (a candidate promoted to contender
  // later is probed alone, not the earlier contenders again).
  bool probed = false;
  // Sequential design, the screen's runs per design point: the switch on at its reference, and
  // the probes at p1 (two-sided effects only) and p2; `screen_again` marks a candidate whose
  // screen is repeated with the step enlarged (weak or bent at the design points).
  std::vector<Outputs> screen_on, screen_p1, screen_p2;
  bool screen_again = false;
  // The screen's fingerprint (kept when a contender's probes replace it, to report how well the
  // screen predicted them): the slope per observation and the switch's jump.
  Vec screen_jacobian, screen_shift;
  EffectScore score;
  Vec jacobian;  // per observation, d(model)/d(parameter)
};

// A simulated configuration: one effect setting, values per observation (mean over the
// sensitivity beds).
struct Evaluation {
  double parameter = 0;
  Vec y;
};

}  // namespace planning

// The planner's translation units read the helpers unqualified, as they did when they were
// file-local.
using namespace planning;

struct LoopPlanner::State {
  Dataset dataset;
  LoopOptions options;
  detail::ObservationSet obs;
  // Distinct operating points (rows sharing a point share its runs), the first (row, sub) using
  // each, the points of each row, and the outputs each point's runs must deliver.
  std::vector<PointSpec> points;
  std::vector<std::pair<std::size_t, std::size_t>> point_origin;
  std::vector<std::vector<std::size_t>> row_points;
  std::vector<std::array<bool, kOutputCount>> point_needs;
  std::vector<Candidate> candidates;
  Stage stage = Stage::kBaseline;
  std::uint64_t next_id = 1;
  std::vector<SimRequest> batch;
  std::map<std::uint64_t, std::size_t> batch_index;
  std::vector<std::optional<Outputs>> batch_results;
  std::size_t outstanding = 0;
  bool batch_issued = false;

  // Baseline
  std::vector<Vec> base_per_seed;  // [0] = common seed
  // Per seed and point, the baseline's outputs: a screen probe at point u on bed k is paired
  // with the baseline at (u, k), its common random numbers.
  std::vector<std::vector<Outputs>> base_points;
  std::vector<std::vector<double>> point_scale, point_sd;  // [u][output]: |mean| + sd, sd
  // Sequential design: the design points, the seed index each is probed on, and each point's
  // surrogate features (1, then its offsets from its tool's centre in the varying variables).
  std::vector<std::size_t> design, design_bed;
  std::vector<std::size_t> point_group;
  std::vector<Vec> features;
  int screen_round = 0;  // 0, then 1 for the enlarged probes of weak or bent candidates
  // A screen at another fidelity: its baseline at each design point (on the design point's bed)
  // and, per point and output, the factor carrying a response from there to the loop's fidelity.
  std::vector<Outputs> screen_base;
  std::vector<std::array<double, kOutputCount>> fidelity_gain;
  Vec base_sensitivity_mean;  // baseline mean over the sensitivity beds (the first S seeds)
  detail::NoiseEstimate base_noise;
  Vec sigma;  // combined sigma of the baseline judgement (measurement + model noise of the mean)
  double chi2_base = 0;

  // Fit
  Candidate* chosen = nullptr;
  std::vector<Evaluation> evaluations;  // sensitivity beds, effect on (switch effects: all on)
  std::vector<FitIteration> fit;
  // The runoff (LoopOptions::runoff_bic_margin): the contender being fitted is `chosen`, those
  // still to fit wait in runoff_queue, and each finished fit keeps its evaluations and iterates
  // so that the winner goes on to the final runs without a simulation repeated.
  struct RunoffState {
    Candidate* candidate = nullptr;
    std::vector<Evaluation> evaluations;
    std::vector<FitIteration> fit;
    double parameter = 0, sigma = 0;  // where its fit left `current` and `fit_sigma`
  };
  bool in_runoff = false;
  std::vector<Candidate*> runoff_queue;
  std::vector<RunoffState> runoff_fits;
  double current = 0;  // parameter of the pending fit iteration / final
  double fit_sigma = 0;
  std::vector<Vec> final_per_seed;  // the final runs per seed: the next stage's baseline
  Vec final_mean;                   // their seed mean
  // The profile (LoopOptions::profile_interval): the final judgement's sigma per observation,
  // its degrees of freedom, the bed-by-bed estimate, and the two values the profile runs at.
  Vec final_sigma;
  double final_dof = 1;
  detail::BedwiseEstimate bedwise;
  double profile_low = 0, profile_high = 0;
  // furrow's baseline as the loop began (the first stage's base effects and its baseline's seed
  // mean), what the confirmation compares the fitted model with.
  scenarios::Effects loop_base_effects;
  Vec loop_base_mean;
  std::vector<std::vector<Outputs>> final_points;
  // Parameters the earlier stages fitted (charged in this stage's chi-square degrees of freedom).
  int parameters_fitted_earlier = 0;

  LoopReport report;

  static std::unique_ptr<State> make(Dataset dataset, LoopOptions options);

  std::vector<std::uint64_t> seeds() const;
  std::size_t sensitivity_seed_count() const;

  // The seed index of point u's k-th sensitivity run (k < sensitivity_seeds). The full design
  // runs slot k on bed k at every point. The sequential design rotates the beds over the points,
  // (u + k) mod seeds, so that even one slot samples every bed: the fit then follows the mean
  // bed's response (the bias one common bed gives, docs/loop.md) at the cost of one bed's runs,
  // its bed-to-bed scatter left in the fit's residual instead of in an unreported bias.
  std::size_t bed_of(std::size_t u, std::size_t k) const;

  // One configuration on every sensitivity bed (blocks of points.size() requests, slot by slot).
  void add_sensitivity_requests(Purpose purpose, const EffectInfo* effect, double parameter,
                                int iteration);

  void add_requests(Purpose purpose, const EffectInfo* effect, double parameter, std::uint64_t seed,
                    int iteration);
  void add_point_request(Purpose purpose, const EffectInfo* effect, double parameter,
                         std::uint64_t seed, int iteration, std::size_t u);

  // Observation values for the configuration whose requests start at batch[first].
  Vec values_from(std::size_t first) const;

  // Mean over the sensitivity beds of the configuration whose requests start at batch[first]
  // (laid out by add_sensitivity_requests).
  Vec sensitivity_values_from(std::size_t first) const;
  // Observation values of sensitivity slot k from per-seed, per-point outputs (the baseline's or
  // the final runs'): each point on its bed_of(u, k), summed as values_from does.
  Vec slot_values(const std::vector<std::vector<Outputs>>& per_seed_points, std::size_t k) const;
  // The same runs' mean over the sensitivity slots: the counterpart of sensitivity_values_from,
  // so a paired difference compares each point on the same bed.
  Vec mean_of_sensitivity_beds(const std::vector<std::vector<Outputs>>& per_seed_points) const;
  // Noise of a sensitivity response: the sd of one run over sqrt(S), the beds averaged.
  double sensitivity_snr(const Vec& d) const;

  // ---- stage: baseline -------------------------------------------------------------------
  void plan_baseline();

  // The current batch's outputs per seed and point (a batch laid out seed by seed, every point).
  std::vector<std::vector<Outputs>> point_outputs_per_seed() const;

  void finish_baseline();

  // A later stage starts here, on the previous stage's final runs (the same seeds and points with
  // the effects fitted so far): its baseline costs no simulation.
  void start_from_baseline(std::vector<Vec> per_seed, std::vector<std::vector<Outputs>> per_point);

  // The sequential design asks for no probe whose answer cannot change the verdict: with too
  // few rows, or a baseline residual consistent with the noise, decide() adds nothing whatever
  // the candidates' fits, so the screen is skipped and the ranking left empty.
  void after_baseline();

  void judge_baseline(std::vector<Vec> per_seed, std::vector<std::vector<Outputs>> per_point);

  static double reference_of(const EffectInfo& e) { return e.is_switch ? e.reference : e.neutral; }
  // Neutral strictly inside the plausible range (tool friction, the strength-depth gradient):
  // the response may differ on the two sides (it saturates on one), so the sensitivity is a
  // chord ACROSS the reference.
  static bool two_sided(const EffectInfo& e);

  // The two probe parameters for a nominal step. Two-sided: max(min, ref - step) and
  // min(max, ref + step) (each side as far as the range allows, so the span stays as wide
  // as one-sided probing would give). One-sided (reference at a bound): ref + step and
  // ref + 2 step, with the step flipped or shrunk to keep ref + 2 step inside the range.
  static void set_probes(Candidate& c, double step);

  // The three sensitivity points (reference and both probes) in parameter order.
  struct Probes {
    double pa, pb, pc;
    const Vec *ya, *yb, *yc;
  };
  static Probes ordered(const Candidate& c);
  static double span(const Candidate& c);
  // The smallest distance between the reference and a probe (the secant's minimum gap is half).
  static double probe_gap(const Candidate& c);

  // ---- sequential design: the screen ---------------------------------------------------
  // Per point and output: the baseline's scale (|mean| + sd over the seeds: the surrogate's
  // relative form works on responses relative to it, so a response that grows with the force
  // needs no curvature, and an output near zero is scaled by its noise, not by its mean) and
  // its noise.
  // The noise is the pooled sd of one run of a row made of this point alone where there is one
  // (the pool is better estimated than 4 seeds at one point), else the point's own sd.
  void measure_points();
  // After estimate_noise: the pooled sd where a single-point row measures the output.
  void pool_point_noise();

  // The design points: per tool and soil, for each variable that varies among its operating
  // points, the point at its lowest and the point at its highest value (of those, the one
  // nearest the centre in the other variables, scaled to 0 .. 1): a one-at-a-time sweep gives
  // its ends, a grid its edges. The surrogate, linear in those variables, then interpolates
  // between probed points instead of extrapolating (a response that saturates with the gang
  // angle, like the free-rolling disc's, was mispredicted by half when one end was taken from
  // the centre), and with 2 points per variable for 1 + (varying) coefficients its least
  // squares has residual degrees of freedom. Design points are probed on the beds the
  // sequential design rotates over the points, so the screen samples the mean bed's response
  // rather than one bed's.
  void choose_design();

  // The screen at another fidelity than the loop's (LoopOptions::screen_fidelity).
  bool screen_elsewhere() const { return !options.screen_fidelity.empty(); }
  // Beds each design point is screened on (LoopOptions::screen_beds; 0: every bed at another
  // fidelity, whose paired differences are noisier, else one), and the b-th of them.
  std::size_t screen_bed_count() const;
  std::size_t screen_bed(std::size_t j, std::size_t b) const;
  void add_screen_request(const EffectInfo* effect, double parameter, std::size_t j);
  // The mean of the next screen_bed_count() results from batch_results[at] (one configuration
  // at one design point on its screen beds); advances `at`.
  Outputs next_screen_mean(std::size_t& at) const;
  // The loop fidelity's baseline at design point j, over its screen beds.
  Outputs loop_base_at(std::size_t j) const;

  // The screen's probes at the design points: a two-sided effect on both sides of its
  // reference (a response that saturates on one side, like the mini DEM's tool friction above
  // 1, would otherwise look flat), a one-sided one at p2, a switch also on at its reference.
  // In the retry round only the candidates marked screen_again, at their enlarged probes.
  // At another screen fidelity the first round starts with the baseline there at every design
  // point, each probe's pair and the correction's data.
  void plan_screen();

  // The baseline a screen probe at design point j is paired with (on the same beds): the loop
  // fidelity's, or the screen fidelity's.
  const Outputs& screen_reference(std::size_t j) const { return screen_base[j]; }
  // A response at the screen fidelity in the loop fidelity's terms (1 without a screen fidelity).
  double gain(std::size_t j, std::size_t o) const;

  // Per tool and output, loop = gain x screen through the origin over the design points' paired
  // baselines: a response relative to the force taken as the same at both fidelities (a finer
  // bed carries a smaller force for the same relative effect). Where the screen fidelity's
  // baseline is zero throughout, 1.
  void learn_fidelity_correction();

  // The surrogate of one response over the operating point: per tool and output, a least-squares
  // fit in the features (1, and each varying variable) through the design points' responses,
  // then the prediction at every point. Two forms are fitted, the response in force units and
  // relative to the baseline's scale (|mean| + sd: a response that grows with the force, as a
  // friction's does, is linear in it where the force is not); the one whose residual at the
  // design points is smaller (in force units) is used, the relative one on a tie (a square
  // design fits both exactly). Returns the prediction per observation (a row over several
  // points: their mean).
  Vec surrogate(const std::vector<Outputs>& response) const;

  // The screen's outer probes and their parameters at design point j: (low, high) in
  // parameter order, and the reference's outputs (the baseline, or the switch on).
  struct ScreenChord {
    double pa, pc;
    const Outputs *ya, *yc, *ref;
  };
  ScreenChord screen_chord(const Candidate& c, std::size_t j) const;

  void finish_screen();

  // SNR of the screen's chord over the design points (each a mean over its screen beds, so
  // against the sd of that mean), and its bend: the reference's deviation from the chord
  // (two-sided effects only).
  struct ScreenStats {
    double snr = 0, nonlinearity = 0;
    bool moves = false;
  };
  ScreenStats screen_stats(const Candidate& c) const;

  // The candidate's fingerprint from its screen: the chord's slope and (a switch) its jump at
  // every point through the surrogate, then the same linearised fit as a full probe gives.
  void score_from_screen(Candidate& c);

  // Contenders: every candidate that responds and whose surrogate BIC is within the ambiguity
  // margin plus the surrogate's slack of the best; only their fits can decide the verdict.
  // Sequential design: the BIC a candidate's surrogate must not exceed to be a contender (the
  // best responding candidate's plus the ambiguity margin and the contender window).
  double contender_bar() const;
  void make_contender(Candidate& c);
  void pick_contenders();
  bool promote_screened();

  // ---- stage: sensitivity ----------------------------------------------------------------
  void plan_sensitivity(bool retry);

  void finish_sensitivity(bool retry);

  // Enlarges the candidate's step 4x, as far as the range allows (one-sided: in the same
  // direction, up to half the room), if the probes' span actually grows; marks it retried.
  bool enlarge(Candidate& c) const;

  // Chord over the outer two of the three sensitivity points (reference and probes), and the
  // middle point's deviation from it: for one-sided probes (ref, ref + step, ref + 2 step)
  // J = (y2 - y_ref) / (2 step) and 2 dev = -(y2 - 2 y1 + y_ref), the second difference.
  struct ChordStats {
    Vec jacobian;
    double snr = 0, nonlinearity = 0;
    bool moves = false;
  };
  ChordStats chord_stats(const Candidate& c) const;

  void score(Candidate& c);

  // A contender's screen fingerprint against its probes': the response each predicts at the
  // probes' outer parameter, sigma-weighted (EffectScore::screen_size_ratio, screen_cosine).
  void compare_with_screen(Candidate& c) const;

  void set_status(EffectScore& s, bool moves, double snr, double nonlinearity) const;

  // The candidate's one-parameter fit on its fingerprint (c.jacobian, c.y_ref): parameter,
  // chi-square, likelihood ratio, BIC and the leave-one-row-out chi-square.
  void fit_linearised(Candidate& c);

  // Scores every contender from its probes at every point (a non-contender keeps its surrogate
  // score from the screen) and ranks them all by BIC.
  void score_all();
  void rank();

  static bool eligible(const EffectScore& s) { return s.status == "ok" || s.status == "nonlinear"; }

  // The add rule's likelihood-ratio and BIC tests (one home: the ranking's linearised fits and
  // the runoff's simulated ones are judged by it alike): the LRT at alpha_add over the number of
  // candidates (Bonferroni), and the BIC lowered.
  bool passes_add_tests(double lrt_p_value, double delta_bic) const;

  bool significant(const EffectScore& s) const;

  void decide();

  // The Gauss-Newton fit of `c` with real simulations, from its linearised fit; its three
  // sensitivity runs are the first evaluations.
  void begin_fit(Candidate& c);

  // ---- the runoff ------------------------------------------------------------------------
  // The ranking's chi-squares are linearised fits on each candidate's fingerprint; for a
  // response that bends within its probes' span the fit extrapolates a chord, and the ranking
  // can prefer the wrong effect or miss a tie (docs/loop.md, "Detectable is not
  // distinguishable"). When the best passes the add rules, every contender within
  // runoff_bic_margin of it is fitted with real simulations and the decision compares their
  // simulated BICs. Returns true when a runoff started.
  bool start_runoff(const EffectScore& best);

  // A runoff member's fit is done: keep it, then fit the next or decide.
  void finish_runoff_member();

  // The add rules and the ambiguity rule again, on the members' simulated chi-squares (the
  // smallest over each one's iterates); the rivals outside the runoff keep their linearised BICs.
  void decide_runoff();

  // ---- stage: fit (Gauss-Newton with real simulations) -----------------------------------
  // Model value at an evaluated parameter: baseline mean + the paired difference on the
  // sensitivity beds, so the noise of the beds mostly cancels (common random numbers).
  Vec corrected(const Vec& y_beds) const;

  // Secant Jacobian at `p` from the evaluated point nearest to it but at least half a step away.
  Vec secant_at(double p, const Vec& y_p) const;

  void plan_fit();

  void finish_fit();

  // ---- stage: final re-simulation --------------------------------------------------------
  void plan_final();

  void finish_final();
  // After the final runs (and the profile): the confirmation if asked for and explained, else done.
  void after_final();

  // ---- stage: the profile (LoopOptions::profile_interval; planner_profile.cpp) --------------
  // Whether a profile can run (the effect's range leaves room on both sides of the simulated
  // value), setting profile_low and profile_high.
  bool choose_profile_values();
  void plan_profile();
  void finish_profile();

  // ---- stage: confirmation at a finer fidelity -------------------------------------------
  // Every point on the common bed at the confirmation fidelity, twice: with furrow's baseline
  // (the first stage's base effects) and with every effect fitted so far (this stage's base
  // effects plus its own), so the pair shares its bed and the effect's change there is a
  // paired difference.
  void plan_confirm();

  void finish_confirm();

  void finish();

  void complete_batch();
};

}  // namespace furrow::loop
