// The loop's state machine: which simulations come next, and what their results mean.
#include "furrow/loop/planner.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "furrow/loop/effects.h"
#include "furrow/loop/statistics.h"
#include "internal.h"

namespace furrow::loop {
namespace {

using Vec = std::vector<double>;

enum class Stage {
  kBaseline,
  kScreen,
  kSensitivity,
  kSensitivityRetry,
  kFit,
  kFinal,
  kConfirm,
  kDone
};

std::string stage_name(Stage s) {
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
    case Stage::kConfirm:
      return "confirm";
    case Stage::kDone:
      return "done";
  }
  return "?";
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

// The non-neutral fields of an Effects, for the report ("none" = furrow's baseline).
std::string describe(const scenarios::Effects& e) {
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

double norm_over(const Vec& v, const Vec& sigma) {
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

}  // namespace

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
  Vec base_sensitivity_mean;       // baseline mean over the sensitivity beds (the first S seeds)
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
  // furrow's baseline as the loop began (the first stage's base effects and its baseline's seed
  // mean), what the confirmation compares the fitted model with.
  scenarios::Effects loop_base_effects;
  Vec loop_base_mean;
  std::vector<std::vector<Outputs>> final_points;
  // Parameters the earlier stages fitted (charged in this stage's chi-square degrees of freedom).
  int parameters_fitted_earlier = 0;

  LoopReport report;

  static std::unique_ptr<State> make(Dataset dataset, LoopOptions options);

  std::vector<std::uint64_t> seeds() const {
    std::vector<std::uint64_t> s;
    for (int i = 0; i <= options.replicates; ++i) s.push_back(options.base_seed + i);
    return s;
  }
  std::size_t sensitivity_seed_count() const {
    return static_cast<std::size_t>(options.sensitivity_seeds);
  }

  // The seed index of point u's k-th sensitivity run (k < sensitivity_seeds). The full design
  // runs slot k on bed k at every point. The sequential design rotates the beds over the points,
  // (u + k) mod seeds, so that even one slot samples every bed: the fit then follows the mean
  // bed's response (the bias one common bed gives, docs/loop.md) at the cost of one bed's runs,
  // its bed-to-bed scatter left in the fit's residual instead of in an unreported bias.
  std::size_t bed_of(std::size_t u, std::size_t k) const {
    if (options.design == LoopDesign::kFull) return k;
    return (u + k) % (static_cast<std::size_t>(options.replicates) + 1);
  }

  // One configuration on every sensitivity bed (blocks of points.size() requests, slot by slot).
  void add_sensitivity_requests(Purpose purpose, const EffectInfo* effect, double parameter,
                                int iteration) {
    const auto s = seeds();
    for (std::size_t k = 0; k < sensitivity_seed_count(); ++k)
      for (std::size_t u = 0; u < points.size(); ++u)
        add_point_request(purpose, effect, parameter, s[bed_of(u, k)], iteration, u);
  }

  void add_requests(Purpose purpose, const EffectInfo* effect, double parameter, std::uint64_t seed,
                    int iteration) {
    for (std::size_t u = 0; u < points.size(); ++u)
      add_point_request(purpose, effect, parameter, seed, iteration, u);
  }
  void add_point_request(Purpose purpose, const EffectInfo* effect, double parameter,
                         std::uint64_t seed, int iteration, std::size_t u) {
    const auto [row, sub] = point_origin[u];
    SimRequest r;
    r.id = next_id++;
    r.purpose = purpose;
    r.effects = options.base_effects;
    if (effect) {
      r.effect = std::string(effect->name);
      r.parameter = parameter;
      effect->apply(r.effects, parameter);
    }
    r.point_index = u;
    r.row = row;
    r.sub_point = sub;
    r.point = points[u];
    r.seed = seed;
    r.iteration = iteration;
    r.fidelity = options.fidelity;
    batch.push_back(std::move(r));
  }

  // Observation values for the configuration whose requests start at batch[first].
  Vec values_from(std::size_t first) const {
    Vec y(obs.size(), 0);
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const auto& [row, output] = obs.keys[i];
      const auto& used = row_points[row];
      double sum = 0;
      for (std::size_t u : used) {
        const Outputs* out = &*batch_results[first + u];
        const auto& v = (*out)[output];
        if (!v) {
          const auto& req = batch[first];
          throw std::invalid_argument(
              "simulation results for row '" + dataset.rows[row].id + "' (" +
              std::string(purpose_name(req.purpose)) + ", seed " + std::to_string(req.seed) +
              ") lack output " + std::string(output_name(output)) + " which the dataset measures");
        }
        sum += *v;
      }
      y[i] = sum / static_cast<double>(used.size());
    }
    return y;
  }

  // Mean over the sensitivity beds of the configuration whose requests start at batch[first]
  // (laid out by add_sensitivity_requests).
  Vec sensitivity_values_from(std::size_t first) const {
    const std::size_t m = points.size(), beds = sensitivity_seed_count();
    Vec y(obs.size(), 0);
    for (std::size_t k = 0; k < beds; ++k) {
      const Vec yk = values_from(first + k * m);
      for (std::size_t i = 0; i < y.size(); ++i) y[i] += yk[i] / static_cast<double>(beds);
    }
    return y;
  }
  // Observation values of sensitivity slot k from per-seed, per-point outputs (the baseline's or
  // the final runs'): each point on its bed_of(u, k), summed as values_from does.
  Vec slot_values(const std::vector<std::vector<Outputs>>& per_seed_points, std::size_t k) const {
    Vec y(obs.size(), 0);
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const auto& [row, output] = obs.keys[i];
      const auto& used = row_points[row];
      double sum = 0;
      for (std::size_t u : used) sum += *per_seed_points[bed_of(u, k)][u][output];
      y[i] = sum / static_cast<double>(used.size());
    }
    return y;
  }
  // The same runs' mean over the sensitivity slots: the counterpart of sensitivity_values_from,
  // so a paired difference compares each point on the same bed.
  Vec mean_of_sensitivity_beds(const std::vector<std::vector<Outputs>>& per_seed_points) const {
    const std::size_t beds = sensitivity_seed_count();
    Vec y(obs.size(), 0);
    for (std::size_t k = 0; k < beds; ++k) {
      const Vec yk = slot_values(per_seed_points, k);
      for (std::size_t i = 0; i < y.size(); ++i) y[i] += yk[i] / static_cast<double>(beds);
    }
    return y;
  }
  // Noise of a sensitivity response: the sd of one run over sqrt(S), the beds averaged.
  double sensitivity_snr(const Vec& d) const {
    return norm_over(d, base_noise.sd_single) *
           std::sqrt(static_cast<double>(sensitivity_seed_count()));
  }

  // ---- stage: baseline -------------------------------------------------------------------
  void plan_baseline() {
    const auto s = seeds();
    for (std::size_t k = 0; k < s.size(); ++k)
      add_requests(k == 0 ? Purpose::kBaseline : Purpose::kReplicate, nullptr, 0, s[k], 0);
  }

  // The current batch's outputs per seed and point (a batch laid out seed by seed, every point).
  std::vector<std::vector<Outputs>> point_outputs_per_seed() const {
    const std::size_t m = points.size();
    std::vector<std::vector<Outputs>> out(static_cast<std::size_t>(options.replicates) + 1);
    for (std::size_t k = 0; k < out.size(); ++k)
      for (std::size_t u = 0; u < m; ++u) out[k].push_back(*batch_results[k * m + u]);
    return out;
  }

  void finish_baseline() {
    const std::size_t m = points.size();
    std::vector<Vec> per_seed;
    for (std::size_t k = 0; k <= static_cast<std::size_t>(options.replicates); ++k)
      per_seed.push_back(values_from(k * m));
    judge_baseline(std::move(per_seed), point_outputs_per_seed());
    loop_base_mean = base_noise.mean;
    after_baseline();
  }

  // A later stage starts here, on the previous stage's final runs (the same seeds and points with
  // the effects fitted so far): its baseline costs no simulation.
  void start_from_baseline(std::vector<Vec> per_seed, std::vector<std::vector<Outputs>> per_point) {
    judge_baseline(std::move(per_seed), std::move(per_point));
    after_baseline();
  }

  // The sequential design asks for no probe whose answer cannot change the verdict: with too
  // few rows, or a baseline residual consistent with the noise, decide() adds nothing whatever
  // the candidates' fits, so the screen is skipped and the ranking left empty.
  void after_baseline() {
    if (options.design == LoopDesign::kFull) {
      stage = Stage::kSensitivity;
      return;
    }
    if (static_cast<int>(obs.row_count) < options.min_rows_to_add ||
        !report.before.test.significant) {
      decide();
      return;
    }
    stage = Stage::kScreen;
  }

  void judge_baseline(std::vector<Vec> per_seed, std::vector<std::vector<Outputs>> per_point) {
    base_points = std::move(per_point);
    measure_points();
    base_per_seed = std::move(per_seed);
    base_noise = detail::estimate_noise(obs, base_per_seed);
    pool_point_noise();
    base_sensitivity_mean = mean_of_sensitivity_beds(base_points);
    const double n_seeds = static_cast<double>(base_per_seed.size());
    Vec sigma_model(obs.size());
    sigma.assign(obs.size(), 0);
    for (std::size_t i = 0; i < obs.size(); ++i) {
      sigma_model[i] = base_noise.sd_single[i] / std::sqrt(n_seeds);
      sigma[i] = std::hypot(obs.sigma_measured[i], sigma_model[i]);
    }
    report.model_noise = base_noise.per_output;
    report.before = detail::assess(obs, base_noise.mean, sigma_model, base_noise.mean,
                                   parameters_fitted_earlier,
                                   options.alpha_residual);
    chi2_base = report.before.test.chi2;
    for (auto& c : candidates) set_probes(c, c.info->fd_step);
  }

  static double reference_of(const EffectInfo& e) { return e.is_switch ? e.reference : e.neutral; }
  // Neutral strictly inside the plausible range (tool friction, the strength-depth gradient):
  // the response may differ on the two sides (it saturates on one), so the sensitivity is a
  // chord ACROSS the reference.
  static bool two_sided(const EffectInfo& e) {
    const double ref = reference_of(e);
    return !e.is_switch && e.min < ref && ref < e.max;
  }

  // The two probe parameters for a nominal step. Two-sided: max(min, ref - step) and
  // min(max, ref + step) (each side as far as the range allows, so the span stays as wide
  // as one-sided probing would give). One-sided (reference at a bound): ref + step and
  // ref + 2 step, with the step flipped or shrunk to keep ref + 2 step inside the range.
  static void set_probes(Candidate& c, double step) {
    const auto& e = *c.info;
    const double ref = reference_of(e);
    if (two_sided(e)) {
      c.step = std::abs(step);
      c.p1 = std::max(e.min, ref - c.step);
      c.p2 = std::min(e.max, ref + c.step);
      return;
    }
    c.step = step;
    if (ref + 2 * c.step > e.max) {
      if (ref - 2 * c.step >= e.min)
        c.step = -c.step;
      else
        c.step = (e.max - ref) / 2;
    }
    c.p1 = ref + c.step;
    c.p2 = ref + 2 * c.step;
  }

  // The three sensitivity points (reference and both probes) in parameter order.
  struct Probes {
    double pa, pb, pc;
    const Vec *ya, *yb, *yc;
  };
  static Probes ordered(const Candidate& c) {
    std::array<std::pair<double, const Vec*>, 3> pts{
        {{reference_of(*c.info), &c.y_ref}, {c.p1, &c.y1}, {c.p2, &c.y2}}};
    std::sort(pts.begin(), pts.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    return {pts[0].first, pts[1].first, pts[2].first, pts[0].second, pts[1].second, pts[2].second};
  }
  static double span(const Candidate& c) {
    const Probes p = ordered(c);
    return p.pc - p.pa;
  }
  // The smallest distance between the reference and a probe (the secant's minimum gap is half).
  static double probe_gap(const Candidate& c) {
    const double ref = reference_of(*c.info);
    return std::min(std::abs(c.p1 - ref), std::abs(c.p2 - ref));
  }

  // ---- sequential design: the screen ---------------------------------------------------
  // Per point and output: the baseline's scale (|mean| + sd over the seeds: the surrogate's
  // relative form works on responses relative to it, so a response that grows with the force
  // needs no curvature, and an output near zero is scaled by its noise, not by its mean) and
  // its noise.
  // The noise is the pooled sd of one run of a row made of this point alone where there is one
  // (the pool is better estimated than 4 seeds at one point), else the point's own sd.
  void measure_points() {
    const std::size_t m = points.size(), seeds_n = base_points.size();
    point_scale.assign(m, Vec(kOutputCount, 1));
    point_sd.assign(m, Vec(kOutputCount, 0));
    for (std::size_t u = 0; u < m; ++u)
      for (std::size_t o = 0; o < kOutputCount; ++o) {
        if (!point_needs[u][o]) continue;
        double mean = 0, var = 0;
        for (std::size_t k = 0; k < seeds_n; ++k)
          mean += *base_points[k][u].values[o] / static_cast<double>(seeds_n);
        for (std::size_t k = 0; k < seeds_n; ++k) {
          const double d = *base_points[k][u].values[o] - mean;
          var += d * d / static_cast<double>(seeds_n - 1);
        }
        point_sd[u][o] = std::sqrt(var);
        point_scale[u][o] = std::abs(mean) + std::sqrt(var);
        if (!(point_scale[u][o] > 0)) point_scale[u][o] = 1;
      }
  }
  // After estimate_noise: the pooled sd where a single-point row measures the output.
  void pool_point_noise() {
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const auto& [row, output] = obs.keys[i];
      if (row_points[row].size() != 1) continue;
      point_sd[row_points[row][0]][static_cast<std::size_t>(output)] = base_noise.sd_single[i];
    }
  }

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
  void choose_design() {
    const std::size_t m = points.size();
    auto coords = [](const PointSpec& p) {
      return std::array<double, 4>{p.gang_deg, p.tilt_deg, p.depth_m, p.speed_m_s};
    };
    point_group.assign(m, 0);
    features.assign(m, Vec{});
    std::vector<std::pair<std::string, std::string>> groups;
    for (std::size_t u = 0; u < m; ++u) {
      const std::pair key{points[u].tool, points[u].soil};
      auto it = std::find(groups.begin(), groups.end(), key);
      point_group[u] = static_cast<std::size_t>(it - groups.begin());
      if (it == groups.end()) groups.push_back(key);
    }
    const std::size_t seeds_n = static_cast<std::size_t>(options.replicates) + 1;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      std::vector<std::size_t> members;
      for (std::size_t u = 0; u < m; ++u)
        if (point_group[u] == g) members.push_back(u);
      std::array<double, 4> lo, hi;
      lo.fill(std::numeric_limits<double>::infinity());
      hi.fill(-std::numeric_limits<double>::infinity());
      for (auto u : members)
        for (std::size_t v = 0; v < 4; ++v) {
          lo[v] = std::min(lo[v], coords(points[u])[v]);
          hi[v] = std::max(hi[v], coords(points[u])[v]);
        }
      std::vector<std::size_t> varying;
      for (std::size_t v = 0; v < 4; ++v)
        if (hi[v] > lo[v]) varying.push_back(v);
      auto z = [&](std::size_t u, std::size_t v) {
        return (coords(points[u])[v] - lo[v]) / (hi[v] - lo[v]);
      };
      std::array<double, 4> mid{};
      for (auto u : members)
        for (auto v : varying) mid[v] += z(u, v) / static_cast<double>(members.size());
      // Squared distance from the centre in every varying variable but `skip`.
      auto off_axis = [&](std::size_t u, std::size_t skip) {
        double d = 0;
        for (auto v : varying)
          if (v != skip) d += (z(u, v) - mid[v]) * (z(u, v) - mid[v]);
        return d;
      };
      std::vector<std::size_t> chosen;
      for (auto v : varying)
        for (double end : {0.0, 1.0}) {
          std::size_t best = m;
          for (auto u : members)
            if (z(u, v) == end && (best == m || off_axis(u, v) < off_axis(best, v) - 1e-12))
              best = u;
          if (std::find(chosen.begin(), chosen.end(), best) == chosen.end())
            chosen.push_back(best);
        }
      if (chosen.empty()) chosen.push_back(members.front());  // one point: nothing varies
      for (auto u : members) {
        features[u] = {1.0};
        for (auto v : varying) features[u].push_back(z(u, v) - mid[v]);
      }
      // The bed of a point's first sensitivity slot (bed_of(u, 0)): a contender's step-2 run
      // there is then this very run, which a run cache (furrow_loop_run --run-cache, the
      // service's run reuse) does not simulate twice.
      for (auto u : chosen) {
        design_bed.push_back(u % seeds_n);
        design.push_back(u);
      }
    }
  }

  // The screen at another fidelity than the loop's (LoopOptions::screen_fidelity).
  bool screen_elsewhere() const { return !options.screen_fidelity.empty(); }
  // Beds each design point is screened on (LoopOptions::screen_beds; 0: every bed at another
  // fidelity, whose paired differences are noisier, else one), and the b-th of them.
  std::size_t screen_bed_count() const {
    if (options.screen_beds > 0) return static_cast<std::size_t>(options.screen_beds);
    return screen_elsewhere() ? seeds().size() : 1;
  }
  std::size_t screen_bed(std::size_t j, std::size_t b) const {
    return (design_bed[j] + b) % seeds().size();
  }
  void add_screen_request(const EffectInfo* effect, double parameter, std::size_t j) {
    for (std::size_t b = 0; b < screen_bed_count(); ++b) {
      add_point_request(Purpose::kScreen, effect, parameter, seeds()[screen_bed(j, b)],
                        screen_round, design[j]);
      if (screen_elsewhere()) batch.back().fidelity = options.screen_fidelity;
    }
  }
  // The mean of the next screen_bed_count() results from batch_results[at] (one configuration
  // at one design point on its screen beds); advances `at`.
  Outputs next_screen_mean(std::size_t& at) const {
    const std::size_t beds = screen_bed_count();
    Outputs mean;
    for (std::size_t b = 0; b < beds; ++b, ++at)
      for (std::size_t o = 0; o < kOutputCount; ++o)
        if (const auto& v = (*batch_results[at]).values[o])
          mean.values[o] = mean.values[o].value_or(0) + *v / static_cast<double>(beds);
    return mean;
  }
  // The loop fidelity's baseline at design point j, over its screen beds.
  Outputs loop_base_at(std::size_t j) const {
    const std::size_t beds = screen_bed_count();
    Outputs mean;
    for (std::size_t b = 0; b < beds; ++b)
      for (std::size_t o = 0; o < kOutputCount; ++o)
        if (const auto& v = base_points[screen_bed(j, b)][design[j]].values[o])
          mean.values[o] = mean.values[o].value_or(0) + *v / static_cast<double>(beds);
    return mean;
  }

  // The screen's probes at the design points: a two-sided effect on both sides of its
  // reference (a response that saturates on one side, like the mini DEM's tool friction above
  // 1, would otherwise look flat), a one-sided one at p2, a switch also on at its reference.
  // In the retry round only the candidates marked screen_again, at their enlarged probes.
  // At another screen fidelity the first round starts with the baseline there at every design
  // point, each probe's pair and the correction's data.
  void plan_screen() {
    if (screen_elsewhere() && screen_round == 0)
      for (std::size_t j = 0; j < design.size(); ++j) add_screen_request(nullptr, 0, j);
    for (auto& c : candidates) {
      if (screen_round > 0 && !c.screen_again) continue;
      const auto& e = *c.info;
      for (std::size_t j = 0; j < design.size(); ++j) {
        if (e.is_switch && screen_round == 0) add_screen_request(&e, reference_of(e), j);
        if (two_sided(e)) add_screen_request(&e, c.p1, j);
        add_screen_request(&e, c.p2, j);
      }
    }
  }

  // The baseline a screen probe at design point j is paired with (on the same beds): the loop
  // fidelity's, or the screen fidelity's.
  const Outputs& screen_reference(std::size_t j) const { return screen_base[j]; }
  // A response at the screen fidelity in the loop fidelity's terms (1 without a screen fidelity).
  double gain(std::size_t j, std::size_t o) const {
    return screen_elsewhere() ? fidelity_gain[j][o] : 1.0;
  }

  // Per tool and output, loop = gain x screen through the origin over the design points' paired
  // baselines: a response relative to the force taken as the same at both fidelities (a finer
  // bed carries a smaller force for the same relative effect). Where the screen fidelity's
  // baseline is zero throughout, 1.
  void learn_fidelity_correction() {
    fidelity_gain.assign(design.size(), {});
    for (auto& g : fidelity_gain) g.fill(1);
    std::size_t groups = 0;
    for (auto g : point_group) groups = std::max(groups, g + 1);
    for (std::size_t g = 0; g < groups; ++g)
      for (std::size_t o = 0; o < kOutputCount; ++o) {
        double sxy = 0, sxx = 0, syy = 0;
        int n = 0;
        std::vector<std::size_t> members;
        for (std::size_t j = 0; j < design.size(); ++j) {
          if (point_group[design[j]] != g || !point_needs[design[j]][o]) continue;
          const double x = *screen_base[j].values[o];
          const double y = *loop_base_at(j).values[o];
          sxy += x * y;
          sxx += x * x;
          syy += y * y;
          ++n;
          members.push_back(j);
        }
        if (n == 0) continue;
        const double k = sxx > 0 ? sxy / sxx : 1.0;
        double miss = 0;
        for (auto j : members) {
          const double e = *loop_base_at(j).values[o] - k * *screen_base[j].values[o];
          miss += e * e;
        }
        for (auto j : members) fidelity_gain[j][o] = k;
        FidelityCorrection fc;
        fc.tool = points[design[members[0]]].tool;
        fc.output = static_cast<Output>(o);
        fc.points = n;
        fc.gain = k;
        fc.misfit = syy > 0 ? std::sqrt(miss / syy) : 0;
        report.fidelity_corrections.push_back(fc);
      }
  }

  // The surrogate of one response over the operating point: per tool and output, a least-squares
  // fit in the features (1, and each varying variable) through the design points' responses,
  // then the prediction at every point. Two forms are fitted, the response in force units and
  // relative to the baseline's scale (|mean| + sd: a response that grows with the force, as a
  // friction's does, is linear in it where the force is not); the one whose residual at the
  // design points is smaller (in force units) is used, the relative one on a tie (a square
  // design fits both exactly). Returns the prediction per observation (a row over several
  // points: their mean).
  Vec surrogate(const std::vector<Outputs>& response) const {
    const std::size_t m = points.size();
    std::vector<Vec> at_point(m, Vec(kOutputCount, 0));
    std::size_t groups = 0;
    for (auto g : point_group) groups = std::max(groups, g + 1);
    for (std::size_t g = 0; g < groups; ++g)
      for (std::size_t o = 0; o < kOutputCount; ++o) {
        std::vector<std::size_t> rows;
        for (std::size_t j = 0; j < design.size(); ++j)
          if (point_group[design[j]] == g && response[j].values[o]) rows.push_back(j);
        if (rows.empty()) continue;
        const std::size_t dim = std::min(rows.size(), features[design[rows[0]]].size());
        Eigen::MatrixXd a(rows.size(), dim);
        for (std::size_t r = 0; r < rows.size(); ++r)
          for (std::size_t q = 0; q < dim; ++q) a(r, q) = features[design[rows[r]]][q];
        const auto qr = a.colPivHouseholderQr();
        auto scale = [&](std::size_t u, bool relative) {
          return relative ? point_scale[u][o] : 1.0;
        };
        Eigen::VectorXd beta[2];
        double misfit[2] = {0, 0};
        for (int relative : {0, 1}) {
          Eigen::VectorXd b(rows.size());
          for (std::size_t r = 0; r < rows.size(); ++r)
            b(r) = *response[rows[r]].values[o] / scale(design[rows[r]], relative);
          beta[relative] = qr.solve(b);
          const Eigen::VectorXd fitted = a * beta[relative];
          for (std::size_t r = 0; r < rows.size(); ++r) {
            const double e = (fitted(r) - b(r)) * scale(design[rows[r]], relative);
            misfit[relative] += e * e;
          }
        }
        const bool relative = misfit[1] <= misfit[0] * (1 + 1e-9) + 1e-300;
        for (std::size_t u = 0; u < m; ++u) {
          if (point_group[u] != g) continue;
          double r = 0;
          for (std::size_t q = 0; q < dim; ++q) r += beta[relative](q) * features[u][q];
          at_point[u][o] = r * scale(u, relative);
        }
      }
    Vec y(obs.size(), 0);
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const auto& [row, output] = obs.keys[i];
      for (std::size_t u : row_points[row])
        y[i] += at_point[u][static_cast<std::size_t>(output)] /
                static_cast<double>(row_points[row].size());
    }
    return y;
  }

  // The screen's outer probes and their parameters at design point j: (low, high) in
  // parameter order, and the reference's outputs (the baseline, or the switch on).
  struct ScreenChord {
    double pa, pc;
    const Outputs *ya, *yc, *ref;
  };
  ScreenChord screen_chord(const Candidate& c, std::size_t j) const {
    const auto& e = *c.info;
    const Outputs* ref = e.is_switch ? &c.screen_on[j] : &screen_reference(j);
    if (two_sided(e)) return {c.p1, c.p2, &c.screen_p1[j], &c.screen_p2[j], ref};
    if (c.p2 > reference_of(e)) return {reference_of(e), c.p2, ref, &c.screen_p2[j], ref};
    return {c.p2, reference_of(e), &c.screen_p2[j], ref, ref};
  }

  void finish_screen() {
    std::size_t at = 0;
    if (screen_round == 0) {
      screen_base.clear();
      for (std::size_t j = 0; j < design.size(); ++j)
        screen_base.push_back(screen_elsewhere() ? next_screen_mean(at) : loop_base_at(j));
      if (screen_elsewhere()) learn_fidelity_correction();
    }
    for (auto& c : candidates) {
      if (screen_round > 0 && !c.screen_again) continue;
      const auto& e = *c.info;
      if (screen_round == 0) {
        c.screen_on.assign(design.size(), {});
        c.screen_p1.assign(design.size(), {});
        c.screen_p2.assign(design.size(), {});
      }
      for (std::size_t j = 0; j < design.size(); ++j) {
        if (e.is_switch && screen_round == 0) c.screen_on[j] = next_screen_mean(at);
        if (two_sided(e)) c.screen_p1[j] = next_screen_mean(at);
        c.screen_p2[j] = next_screen_mean(at);
      }
    }
    if (screen_round == 0) {
      bool any_again = false;
      for (auto& c : candidates) {
        const ScreenStats st = screen_stats(c);
        const bool weak = st.snr < options.min_snr && st.snr > 0;
        const bool bent = st.snr > 0 && st.nonlinearity > options.max_nonlinearity;
        if ((weak || bent) && enlarge(c)) c.screen_again = any_again = true;
      }
      if (any_again) {
        screen_round = 1;
        return;  // the same stage again, for the enlarged probes
      }
    }
    for (auto& c : candidates) score_from_screen(c);
    pick_contenders();
  }

  // SNR of the screen's chord over the design points (each a mean over its screen beds, so
  // against the sd of that mean), and its bend: the reference's deviation from the chord
  // (two-sided effects only).
  struct ScreenStats {
    double snr = 0, nonlinearity = 0;
    bool moves = false;
  };
  ScreenStats screen_stats(const Candidate& c) const {
    ScreenStats st;
    double span2 = 0, curv2 = 0;
    for (std::size_t j = 0; j < design.size(); ++j) {
      const std::size_t u = design[j];
      const ScreenChord ch = screen_chord(c, j);
      const Outputs& base = screen_reference(j);
      const double t = (reference_of(*c.info) - ch.pa) / (ch.pc - ch.pa);
      for (std::size_t o = 0; o < kOutputCount; ++o) {
        if (!point_needs[u][o] || !(point_sd[u][o] > 0)) continue;
        const double ya = *ch.ya->values[o], yc = *ch.yc->values[o], yr = *ch.ref->values[o];
        st.moves = st.moves || ya != yc || yr != *base.values[o];
        // Against the loop fidelity's noise of a mean over the screen beds: would the response
        // stand out there.
        const double to_sd =
            gain(j, o) * std::sqrt(static_cast<double>(screen_bed_count())) / point_sd[u][o];
        const double d = (yc - ya) * to_sd;
        const double curv = two_sided(*c.info) ? 2 * (yr - ya - t * (yc - ya)) * to_sd : 0;
        span2 += d * d;
        curv2 += curv * curv;
      }
    }
    st.snr = std::sqrt(span2);
    st.nonlinearity = span2 > 0 ? std::sqrt(curv2 / span2) : 0;
    return st;
  }

  // The candidate's fingerprint from its screen: the chord's slope and (a switch) its jump at
  // every point through the surrogate, then the same linearised fit as a full probe gives.
  void score_from_screen(Candidate& c) {
    const auto& e = *c.info;
    std::vector<Outputs> jump(design.size()), slope(design.size());
    for (std::size_t j = 0; j < design.size(); ++j) {
      const std::size_t u = design[j];
      const ScreenChord ch = screen_chord(c, j);
      const Outputs& base = screen_reference(j);
      for (std::size_t o = 0; o < kOutputCount; ++o) {
        if (!point_needs[u][o]) continue;
        jump[j].values[o] = gain(j, o) * (*ch.ref->values[o] - *base.values[o]);
        slope[j].values[o] =
            gain(j, o) * (*ch.yc->values[o] - *ch.ya->values[o]) / (ch.pc - ch.pa);
      }
    }
    c.jacobian = surrogate(slope);
    c.y_ref = base_sensitivity_mean;
    c.screen_shift.assign(obs.size(), 0);
    if (e.is_switch) {
      c.screen_shift = surrogate(jump);
      for (std::size_t i = 0; i < obs.size(); ++i) c.y_ref[i] += c.screen_shift[i];
    }
    c.screen_jacobian = c.jacobian;
    const ScreenStats st = screen_stats(c);
    set_status(c.score, st.moves, st.snr, st.nonlinearity);
    fit_linearised(c);
  }

  // Contenders: every candidate that responds and whose surrogate BIC is within the ambiguity
  // margin plus the surrogate's slack of the best; only their fits can decide the verdict.
  void pick_contenders() {
    double best_bic = std::numeric_limits<double>::infinity();
    for (const auto& c : candidates)
      if (c.score.status != "not applicable") best_bic = std::min(best_bic, c.score.bic);
    bool any = false;
    for (auto& c : candidates) {
      c.contender = c.score.status != "not applicable" &&
                    c.score.bic <= best_bic + options.ambiguity_bic_margin +
                                       options.contender_window_bic;
      if (!c.contender && c.score.status != "not applicable") c.score.status = "screened out";
      // A contender is probed as the full design would probe it: from the nominal step, with
      // the full design's own enlargement rule. The screen's enlargement was for the few design
      // points' weaker signal; carried over, it changed the chord a contender is linearised on
      // (a synthetic two-effect case went from explained to ambiguous).
      if (c.contender && c.retried) {
        set_probes(c, c.info->fd_step);
        c.retried = false;
      }
      any = any || c.contender;
    }
    if (any) {
      stage = Stage::kSensitivity;
      return;
    }
    rank();
    decide();
  }

  // ---- stage: sensitivity ----------------------------------------------------------------
  void plan_sensitivity(bool retry) {
    for (auto& c : candidates) {
      if (!c.contender || (retry && !c.retried)) continue;
      const auto& e = *c.info;
      if (e.is_switch && !retry)
        add_sensitivity_requests(Purpose::kSensitivityRef, &e, reference_of(e), 0);
      add_sensitivity_requests(Purpose::kSensitivityStep1, &e, c.p1, retry);
      add_sensitivity_requests(Purpose::kSensitivityStep2, &e, c.p2, retry);
    }
  }

  void finish_sensitivity(bool retry) {
    const std::size_t block = points.size() * sensitivity_seed_count();
    std::size_t at = 0;
    for (auto& c : candidates) {
      if (!c.contender || (retry && !c.retried)) continue;
      if (c.info->is_switch && !retry) {
        c.y_ref = sensitivity_values_from(at);
        at += block;
      } else if (!c.info->is_switch) {
        c.y_ref = base_sensitivity_mean;
      }
      c.y1 = sensitivity_values_from(at);
      c.y2 = sensitivity_values_from(at + block);
      at += 2 * block;
    }
    bool any_retry = false;
    for (auto& c : candidates) {
      if (!c.contender || (retry && !c.retried)) continue;
      const ChordStats st = chord_stats(c);
      const bool weak = st.snr < options.min_snr && st.snr > 0;
      const bool bent = st.snr > 0 && st.nonlinearity > options.max_nonlinearity;
      if (retry || !(weak || bent)) continue;
      // One retry with the step enlarged 4x, as far as the range allows (one-sided: in the same
      // direction, up to half the room), only if the probes' span actually grows. Weak: a
      // response below the noise. Bent: the response curves within the probes' span (it
      // saturates, or turns on, near the reference), so a chord that short says little about
      // the response over the range the screening fit searches; the 4x chord is the secant over
      // more of that range (the mini DEM's tool friction: flat at 0.75 .. 1.25, steep below 0.5).
      if (enlarge(c)) any_retry = true;
    }
    if (!retry && any_retry) {
      stage = Stage::kSensitivityRetry;
      return;
    }
    score_all();
    decide();
  }

  // Enlarges the candidate's step 4x, as far as the range allows (one-sided: in the same
  // direction, up to half the room), if the probes' span actually grows; marks it retried.
  bool enlarge(Candidate& c) const {
    const auto& e = *c.info;
    Candidate bigger = c;
    if (two_sided(e)) {
      set_probes(bigger, 4 * c.step);
    } else {
      const double ref = reference_of(e);
      const double room = c.step > 0 ? (e.max - ref) / 2 : (ref - e.min) / 2;
      const double size = std::min(4 * std::abs(c.step), room);
      set_probes(bigger, c.step > 0 ? size : -size);
    }
    if (!(span(bigger) > 1.01 * span(c))) return false;
    c.step = bigger.step;
    c.p1 = bigger.p1;
    c.p2 = bigger.p2;
    c.retried = true;
    return true;
  }

  // Chord over the outer two of the three sensitivity points (reference and probes), and the
  // middle point's deviation from it: for one-sided probes (ref, ref + step, ref + 2 step)
  // J = (y2 - y_ref) / (2 step) and 2 dev = -(y2 - 2 y1 + y_ref), the second difference.
  struct ChordStats {
    Vec jacobian;
    double snr = 0, nonlinearity = 0;
    bool moves = false;
  };
  ChordStats chord_stats(const Candidate& c) const {
    const std::size_t n = obs.size();
    const Probes pr = ordered(c);
    const double t = (pr.pb - pr.pa) / (pr.pc - pr.pa);
    ChordStats st;
    Vec d2(n), curv(n);
    st.jacobian.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      d2[i] = (*pr.yc)[i] - (*pr.ya)[i];
      curv[i] = 2 * ((*pr.yb)[i] - (*pr.ya)[i] - t * d2[i]);
      st.jacobian[i] = d2[i] / (pr.pc - pr.pa);
      st.moves = st.moves || c.y2[i] != c.y_ref[i] || c.y1[i] != c.y_ref[i] ||
                 c.y_ref[i] != base_sensitivity_mean[i];
    }
    st.snr = sensitivity_snr(d2);
    const double d2n = norm_over(d2, sigma);
    st.nonlinearity = d2n > 0 ? norm_over(curv, sigma) / d2n : 0;
    return st;
  }

  void score(Candidate& c) {
    ChordStats st = chord_stats(c);
    c.jacobian = std::move(st.jacobian);
    set_status(c.score, st.moves, st.snr, st.nonlinearity);
    fit_linearised(c);
    compare_with_screen(c);
  }

  // A contender's screen fingerprint against its probes': the response each predicts at the
  // probes' outer parameter, sigma-weighted (EffectScore::screen_size_ratio, screen_cosine).
  void compare_with_screen(Candidate& c) const {
    if (c.screen_jacobian.empty()) return;
    const double dp = c.p2 - reference_of(*c.info);
    double ss = 0, pp = 0, sp = 0;
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const double rs = (c.screen_shift[i] + c.screen_jacobian[i] * dp) / sigma[i];
      const double rp = (c.y_ref[i] - base_sensitivity_mean[i] + c.jacobian[i] * dp) / sigma[i];
      ss += rs * rs;
      pp += rp * rp;
      sp += rs * rp;
    }
    if (!(pp > 0)) return;
    c.score.screen_size_ratio = std::sqrt(ss / pp);
    if (ss > 0) c.score.screen_cosine = sp / std::sqrt(ss * pp);
  }

  void set_status(EffectScore& s, bool moves, double snr, double nonlinearity) const {
    s.snr = snr;
    s.nonlinearity = nonlinearity;
    if (!moves)
      s.status = "not applicable";
    else if (s.snr < options.min_snr)
      s.status = "insensitive";
    else if (s.nonlinearity > options.max_nonlinearity)
      s.status = "nonlinear";
    else
      s.status = "ok";
  }

  // The candidate's one-parameter fit on its fingerprint (c.jacobian, c.y_ref): parameter,
  // chi-square, likelihood ratio, BIC and the leave-one-row-out chi-square.
  void fit_linearised(Candidate& c) {
    const auto& e = *c.info;
    const std::size_t n = obs.size();
    const double ref = e.is_switch ? e.reference : e.neutral;
    EffectScore& s = c.score;
    s.name = std::string(e.name);
    s.kind = std::string(kind_name(e.kind));
    s.step = c.step;
    s.parameters_charged = e.is_switch ? 2 : 1;
    // Linearised model around the reference:
    // y(p) = ybar + (y_ref - y_base,sensitivity beds) + J (p - ref).
    Vec a(n), b(n), y0(n);
    for (std::size_t i = 0; i < n; ++i) {
      y0[i] = base_noise.mean[i] + (c.y_ref[i] - base_sensitivity_mean[i]);
      a[i] = c.jacobian[i] / sigma[i];
      b[i] = (obs.measured[i] - y0[i]) / sigma[i];
    }
    const LinearFit1 f = fit_one_parameter(a, b, e.min - ref, e.max - ref);
    s.parameter = ref + f.delta;
    s.at_bound = f.at_bound;
    const double dof =
        std::max(1.0, static_cast<double>(n) - parameters_fitted_earlier - s.parameters_charged);
    s.parameter_sigma = f.sigma * std::max(1.0, std::sqrt(f.chi2 / dof));
    const double k = s.parameters_charged;
    const double bar =
        std::max(chi_square_isf(options.alpha_add / static_cast<double>(candidates.size()), k),
                 k * std::log(static_cast<double>(n)));
    s.detectable = std::sqrt(bar) * f.sigma;
    s.chi2 = f.chi2;
    s.delta_chi2 = chi2_base - f.chi2;
    s.lrt_p_value = chi_square_sf(std::max(0.0, s.delta_chi2), s.parameters_charged);
    s.bic = f.chi2 + s.parameters_charged * std::log(static_cast<double>(n));
    s.delta_bic = s.bic - chi2_base;
    s.cv_chi2 = 0;
    detail::loo_predictions(obs, y0, c.jacobian, sigma, e.min - ref, e.max - ref, s.cv_chi2);
  }

  // Scores every contender from its probes at every point (a non-contender keeps its surrogate
  // score from the screen) and ranks them all by BIC.
  void score_all() {
    for (auto& c : candidates)
      if (c.contender) score(c);
    rank();
  }
  void rank() {
    std::vector<EffectScore> ranking;
    for (const auto& c : candidates) ranking.push_back(c.score);
    std::stable_sort(ranking.begin(), ranking.end(),
                     [](const EffectScore& x, const EffectScore& y) { return x.bic < y.bic; });
    for (std::size_t k = 0; k < ranking.size(); ++k) ranking[k].rank = static_cast<int>(k + 1);
    for (auto& c : candidates)
      for (const auto& r : ranking)
        if (r.name == c.score.name) c.score.rank = r.rank;
    report.ranking = ranking;
  }

  static bool eligible(const EffectScore& s) { return s.status == "ok" || s.status == "nonlinear"; }

  // The add rule's likelihood-ratio and BIC tests (one home: the ranking's linearised fits and
  // the runoff's simulated ones are judged by it alike): the LRT at alpha_add over the number of
  // candidates (Bonferroni), and the BIC lowered.
  bool passes_add_tests(double lrt_p_value, double delta_bic) const {
    const double level = options.alpha_add / static_cast<double>(candidates.size());
    return lrt_p_value < level && delta_bic < 0;
  }

  bool significant(const EffectScore& s) const {
    return eligible(s) && passes_add_tests(s.lrt_p_value, s.delta_bic) &&
           s.cv_chi2 < report.before.cv_chi2;
  }

  void decide() {
    const EffectScore* best = nullptr;
    for (const auto& s : report.ranking)
      if (eligible(s) && !best) best = &s;
    std::ostringstream why;
    if (static_cast<int>(obs.row_count) < options.min_rows_to_add) {
      why << "the dataset has " << obs.row_count << " measured row(s), fewer than "
          << options.min_rows_to_add
          << ": leave-one-row-out cross-validation has nothing to hold out against, so no "
             "effect can be added from it (the ranking shows which effects could close the "
             "gap)";
      if (best)
        why << "; best candidate " << best->name << " (delta chi2 " << num(best->delta_chi2) << ")";
      why << ".";
      report.decision = why.str();
      report.verdict =
          report.before.test.significant ? Verdict::kUnexplained : Verdict::kNoSignificantResidual;
      finish();
      return;
    }
    // An effect is added only to explain a residual: when the baseline's is consistent with the
    // noise, a candidate's likelihood-ratio test (one degree of freedom, more powerful than the
    // omnibus chi-square) could still pass and would explain noise (issue 20: on a 6-row disc
    // grid with a residual at p 0.029, tool friction passed every add test).
    if (!report.before.test.significant) {
      why << "the baseline's residual is consistent with the noise (chi2 "
          << num(report.before.test.chi2) << " on " << report.before.test.dof << " dof, p = "
          << num(report.before.test.p_value) << " >= alpha " << num(report.before.test.alpha)
          << "): there is nothing to explain, so no effect is added";
      if (best)
        why << " (best candidate " << best->name << ", LRT p = " << num(best->lrt_p_value) << ")";
      why << ".";
      report.decision = why.str();
      report.verdict = Verdict::kNoSignificantResidual;
      finish();
      return;
    }
    if (!best || !significant(*best)) {
      why << (best ? "best candidate " + best->name +
                         " is not significant (LRT p = " + num(best->lrt_p_value) +
                         ", delta BIC = " + num(best->delta_bic) + ", CV chi2 " +
                         num(best->cv_chi2) + " vs baseline " + num(report.before.cv_chi2) + ")"
                   : std::string("no candidate responds above the model noise"))
          << "; nothing added.";
      report.decision = why.str();
      report.verdict =
          report.before.test.significant ? Verdict::kUnexplained : Verdict::kNoSignificantResidual;
      finish();
      return;
    }
    if (start_runoff(*best)) return;
    // The ambiguity rule counts every rival that responds at all, eligible or not: an
    // "insensitive" effect (response below min_snr x the model noise even after its retry) cannot
    // win, because its fingerprint is too noisy to fit with confidence, but if its linearised fit
    // explains the residual within the margin of the best, the data cannot exclude it either, and
    // naming the best would be a confident claim the evidence does not support.
    const EffectScore* rival = nullptr;
    for (const auto& s : report.ranking)
      if (&s != best && s.status != "not applicable" && (!rival || s.bic < rival->bic)) rival = &s;
    if (rival && rival->bic - best->bic < options.ambiguity_bic_margin) {
      why << best->name << " and " << rival->name << " explain the residual about equally "
          << "(BIC " << num(best->bic) << " vs " << num(rival->bic) << ", difference "
          << num(rival->bic - best->bic) << " < margin " << num(options.ambiguity_bic_margin)
          << ")";
      if (!eligible(*rival))
        why << "; " << rival->name << " was screened as " << rival->status << " (SNR "
            << num(rival->snr) << " < " << num(options.min_snr)
            << "), so it cannot be fitted with confidence, but it cannot be excluded either";
      why << "; the data cannot tell them apart, so nothing is added.";
      report.decision = why.str();
      report.verdict = Verdict::kAmbiguous;
      finish();
      return;
    }
    why << best->name << " explains the residual best: delta chi2 = " << num(best->delta_chi2)
        << " (LRT p = " << num(best->lrt_p_value) << "), delta BIC = " << num(best->delta_bic)
        << ", CV chi2 " << num(best->cv_chi2) << " vs baseline " << num(report.before.cv_chi2);
    if (rival)
      why << "; next best " << rival->name << (eligible(*rival) ? "" : " (" + rival->status + ")")
          << " is " << num(rival->bic - best->bic) << " BIC behind";
    why << ".";
    report.decision = why.str();
    for (auto& c : candidates)
      if (c.score.name == best->name) begin_fit(c);
    report.added_effect = best->name;
  }

  // The Gauss-Newton fit of `c` with real simulations, from its linearised fit; its three
  // sensitivity runs are the first evaluations.
  void begin_fit(Candidate& c) {
    chosen = &c;
    const auto& e = *c.info;
    evaluations = {{reference_of(e), c.y_ref}, {c.p1, c.y1}, {c.p2, c.y2}};
    fit.clear();
    current = c.score.parameter;
    fit_sigma = c.score.parameter_sigma;
    stage = Stage::kFit;
  }

  // ---- the runoff ------------------------------------------------------------------------
  // The ranking's chi-squares are linearised fits on each candidate's fingerprint; for a
  // response that bends within its probes' span the fit extrapolates a chord, and the ranking
  // can prefer the wrong effect or miss a tie (docs/loop.md, "Detectable is not
  // distinguishable"). When the best passes the add rules, every contender within
  // runoff_bic_margin of it is fitted with real simulations and the decision compares their
  // simulated BICs. Returns true when a runoff started.
  bool start_runoff(const EffectScore& best) {
    if (!(options.runoff_bic_margin > 0)) return false;
    std::vector<Candidate*> members;
    for (auto& c : candidates)
      if (c.contender && eligible(c.score) && c.score.bic - best.bic < options.runoff_bic_margin)
        members.push_back(&c);
    if (members.size() < 2) return false;
    std::stable_sort(members.begin(), members.end(), [](const Candidate* x, const Candidate* y) {
      return x->score.bic < y->score.bic;
    });
    in_runoff = true;
    runoff_queue.assign(members.begin() + 1, members.end());
    begin_fit(*members.front());
    return true;
  }

  // A runoff member's fit is done: keep it, then fit the next or decide.
  void finish_runoff_member() {
    runoff_fits.push_back({chosen, evaluations, fit, current, fit_sigma});
    if (!runoff_queue.empty()) {
      Candidate* next = runoff_queue.front();
      runoff_queue.erase(runoff_queue.begin());
      begin_fit(*next);
      return;
    }
    decide_runoff();
  }

  // The add rules and the ambiguity rule again, on the members' simulated chi-squares (the
  // smallest over each one's iterates); the rivals outside the runoff keep their linearised BICs.
  void decide_runoff() {
    const double ln_n = std::log(static_cast<double>(obs.size()));
    for (const auto& f : runoff_fits) {
      const auto best_it = std::min_element(
          f.fit.begin(), f.fit.end(),
          [](const FitIteration& x, const FitIteration& y) { return x.chi2 < y.chi2; });
      const EffectScore& sc = f.candidate->score;
      report.runoff.push_back({sc.name, sc.bic, best_it->parameter, best_it->chi2,
                               best_it->chi2 + sc.parameters_charged * ln_n,
                               static_cast<int>(f.fit.size())});
    }
    std::stable_sort(report.runoff.begin(), report.runoff.end(),
                     [](const RunoffFit& x, const RunoffFit& y) { return x.bic < y.bic; });
    const RunoffFit& win = report.runoff.front();
    const RunoffState* ws = nullptr;
    for (const auto& f : runoff_fits)
      if (f.candidate->score.name == win.name) ws = &f;
    const EffectScore& sc = ws->candidate->score;
    std::ostringstream why;
    why << "runoff of " << report.runoff.size()
        << " contenders (their linearised BICs within " << num(options.runoff_bic_margin)
        << " of the best's), each fitted with real simulations: ";
    for (std::size_t k = 0; k < report.runoff.size(); ++k)
      why << (k ? ", " : "") << report.runoff[k].name << " BIC " << num(report.runoff[k].bic)
          << " (linearised " << num(report.runoff[k].linearised_bic) << ")";
    why << "; ";
    const double delta_chi2 = chi2_base - win.chi2;
    const double p = chi_square_sf(std::max(0.0, delta_chi2), sc.parameters_charged);
    if (!passes_add_tests(p, win.bic - chi2_base)) {
      why << "the best of them, " << win.name << ", is not significant with its simulated fit "
          << "(LRT p = " << num(p) << ", delta BIC = " << num(win.bic - chi2_base)
          << "); nothing added.";
      report.decision = why.str();
      report.verdict = Verdict::kUnexplained;
      finish();
      return;
    }
    // the closest rival: another member by its simulated BIC, or a candidate outside the runoff
    // that responds at all by its linearised one
    std::string rival;
    double rival_bic = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < report.runoff.size(); ++k)
      if (report.runoff[k].bic < rival_bic) {
        rival = report.runoff[k].name;
        rival_bic = report.runoff[k].bic;
      }
    for (const auto& c : candidates) {
      bool member = false;
      for (const auto& f : runoff_fits) member = member || f.candidate == &c;
      if (!member && c.score.status != "not applicable" && c.score.bic < rival_bic) {
        rival = c.score.name;
        rival_bic = c.score.bic;
      }
    }
    // The ambiguity rule guards a claim: where the winner's fit leaves the residual significant
    // the verdict is unexplained whichever of the two is added, and with max_effects > 1 the
    // next stage fits the runner-up on top (two effects in the data make the single fits of
    // either about equally poor; that is not a choice between them).
    const double dof = std::max(
        1.0, static_cast<double>(obs.size()) - parameters_fitted_earlier - sc.parameters_charged);
    const bool leaves_residual = chi_square_sf(win.chi2, dof) < options.alpha_residual;
    if (!rival.empty() && rival_bic - win.bic < options.ambiguity_bic_margin && !leaves_residual) {
      why << win.name << " and " << rival << " explain the residual about equally (BIC "
          << num(win.bic) << " vs " << num(rival_bic) << ", difference "
          << num(rival_bic - win.bic) << " < margin " << num(options.ambiguity_bic_margin)
          << "); the data cannot tell them apart, so nothing is added.";
      report.decision = why.str();
      report.verdict = Verdict::kAmbiguous;
      finish();
      return;
    }
    why << win.name << " explains the residual best: delta chi2 = " << num(delta_chi2)
        << " (LRT p = " << num(p) << "), delta BIC = " << num(win.bic - chi2_base);
    if (!rival.empty())
      why << "; next best " << rival << " is " << num(rival_bic - win.bic) << " BIC behind"
          << (rival_bic - win.bic < options.ambiguity_bic_margin
                  ? " (within the margin, but the winner leaves the residual significant: "
                    "no claim rests on the choice)"
                  : "");
    why << ".";
    report.decision = why.str();
    report.added_effect = win.name;
    chosen = ws->candidate;
    evaluations = ws->evaluations;
    fit = ws->fit;
    current = ws->parameter;
    fit_sigma = ws->sigma;
    in_runoff = false;
    stage = Stage::kFinal;
  }

  // ---- stage: fit (Gauss-Newton with real simulations) -----------------------------------
  // Model value at an evaluated parameter: baseline mean + the paired difference on the
  // sensitivity beds, so the noise of the beds mostly cancels (common random numbers).
  Vec corrected(const Vec& y_beds) const {
    Vec y(obs.size());
    for (std::size_t i = 0; i < obs.size(); ++i)
      y[i] = base_noise.mean[i] + (y_beds[i] - base_sensitivity_mean[i]);
    return y;
  }

  // Secant Jacobian at `p` from the evaluated point nearest to it but at least half a step away.
  Vec secant_at(double p, const Vec& y_p) const {
    const double min_gap = probe_gap(*chosen) / 2;
    const Evaluation* other = nullptr;
    for (const auto& ev : evaluations) {
      const double gap = std::abs(ev.parameter - p);
      if (gap < min_gap) continue;
      if (!other || gap < std::abs(other->parameter - p)) other = &ev;
    }
    if (!other) return chosen->jacobian;
    Vec j(obs.size());
    for (std::size_t i = 0; i < obs.size(); ++i)
      j[i] = (y_p[i] - other->y[i]) / (p - other->parameter);
    return j;
  }

  void plan_fit() {
    add_sensitivity_requests(Purpose::kFitIteration, chosen->info, current,
                             static_cast<int>(fit.size()) + 1);
  }

  void finish_fit() {
    const auto& e = *chosen->info;
    const Vec y_beds = sensitivity_values_from(0);
    const Vec y = corrected(y_beds);
    const Vec j = secant_at(current, y_beds);
    evaluations.push_back({current, y_beds});
    const std::size_t n = obs.size();
    Vec a(n), b(n);
    double chi2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = j[i] / sigma[i];
      b[i] = (obs.measured[i] - y[i]) / sigma[i];
      chi2 += b[i] * b[i];
    }
    fit.push_back({static_cast<int>(fit.size()) + 1, current, chi2});
    const LinearFit1 f = fit_one_parameter(a, b, e.min - current, e.max - current);
    const double next = current + f.delta;
    fit_sigma = f.sigma;
    const bool converged = std::abs(f.delta) < options.fit_tolerance_sigmas * f.sigma;
    if (converged || static_cast<int>(fit.size()) >= options.max_fit_iterations) {
      // Safeguard: if the last iterate is worse than an earlier one, Gauss-Newton overshot;
      // keep the best simulated iterate instead of extrapolating from a bad one.
      const auto best = std::min_element(
          fit.begin(), fit.end(),
          [](const FitIteration& x, const FitIteration& y) { return x.chi2 < y.chi2; });
      current = best->iteration == fit.back().iteration ? next : best->parameter;
      if (in_runoff) {
        finish_runoff_member();
        return;
      }
      stage = Stage::kFinal;
    } else {
      current = next;
    }
  }

  // ---- stage: final re-simulation --------------------------------------------------------
  void plan_final() {
    for (auto s : seeds()) add_requests(Purpose::kFinal, chosen->info, current, s, 0);
  }

  void finish_final() {
    const auto& e = *chosen->info;
    const std::size_t m = points.size(), n = obs.size();
    std::vector<Vec> per_seed;
    for (std::size_t k = 0; k <= static_cast<std::size_t>(options.replicates); ++k)
      per_seed.push_back(values_from(k * m));
    const auto noise = detail::estimate_noise(obs, per_seed);
    final_per_seed = per_seed;
    final_mean = noise.mean;
    final_points = point_outputs_per_seed();
    const double n_seeds = static_cast<double>(per_seed.size());
    Vec sigma_model(n), sig(n);
    for (std::size_t i = 0; i < n; ++i) {
      sigma_model[i] = noise.sd_single[i] / std::sqrt(n_seeds);
      sig[i] = std::hypot(obs.sigma_measured[i], sigma_model[i]);
    }
    std::map<Output, std::pair<double, double>> crn;  // output -> (sum var(diff), sum 2 var(y))
    for (std::size_t i = 0; i < n; ++i) {
      Vec d(per_seed.size());
      double md = 0;
      for (std::size_t k = 0; k < per_seed.size(); ++k) {
        d[k] = per_seed[k][i] - base_per_seed[k][i];
        md += d[k] / n_seeds;
      }
      double vd = 0;
      for (double x : d) vd += (x - md) * (x - md) / (n_seeds - 1);
      auto& [num_v, den_v] = crn[obs.keys[i].output];
      num_v += vd;
      den_v += 2 * base_noise.sd_single[i] * base_noise.sd_single[i];
    }
    for (const auto& [output, nd] : crn)
      if (nd.second > 0)
        report.crn_noise_ratio[std::string(output_name(output))] = std::sqrt(nd.first / nd.second);
    const Vec j = secant_at(current, mean_of_sensitivity_beds(final_points));
    double cv_chi2 = 0;
    const Vec cv =
        detail::loo_predictions(obs, noise.mean, j, sig, e.min - current, e.max - current, cv_chi2);
    const int k = chosen->score.parameters_charged;
    Assessment after = detail::assess(obs, noise.mean, sigma_model, cv,
                                      parameters_fitted_earlier + k, options.alpha_residual);
    double saa = 0;
    for (std::size_t i = 0; i < n; ++i) saa += (j[i] / sig[i]) * (j[i] / sig[i]);
    const double dof = std::max(1.0, static_cast<double>(n) - parameters_fitted_earlier - k);
    const double s = saa > 0 ? std::max(1.0, std::sqrt(after.test.chi2 / dof)) / std::sqrt(saa)
                             : std::numeric_limits<double>::infinity();
    report.fitted_parameter = current;
    report.fitted_sigma = s;
    report.fitted_low95 = std::max(e.min, current - 1.96 * s);
    report.fitted_high95 = std::min(e.max, current + 1.96 * s);
    report.fit = fit;
    report.verdict = after.test.significant ? Verdict::kUnexplained : Verdict::kExplained;
    report.after = std::move(after);
    if (report.verdict == Verdict::kExplained && !options.confirm_fidelity.empty()) {
      stage = Stage::kConfirm;
      return;
    }
    finish();
  }

  // ---- stage: confirmation at a finer fidelity -------------------------------------------
  // Every point on the common bed at the confirmation fidelity, twice: with furrow's baseline
  // (the first stage's base effects) and with every effect fitted so far (this stage's base
  // effects plus its own), so the pair shares its bed and the effect's change there is a
  // paired difference.
  void plan_confirm() {
    scenarios::Effects fitted = options.base_effects;
    chosen->info->apply(fitted, current);
    for (const auto* fx : {&loop_base_effects, &fitted})
      for (std::size_t u = 0; u < points.size(); ++u) {
        const auto [row, sub] = point_origin[u];
        SimRequest r;
        r.id = next_id++;
        r.purpose = Purpose::kConfirm;
        r.effects = *fx;
        if (fx == &fitted) {
          r.effect = std::string(chosen->info->name);
          r.parameter = current;
        }
        r.point_index = u;
        r.row = row;
        r.sub_point = sub;
        r.point = points[u];
        r.seed = options.base_seed;
        r.fidelity = options.confirm_fidelity;
        batch.push_back(std::move(r));
      }
  }

  void finish_confirm() {
    const std::size_t n = obs.size(), m = points.size();
    const Vec base_hi = values_from(0), fitted_hi = values_from(m);
    const Vec& fitted_lo = final_mean;
    LoopReport::Confirmation c;
    c.fidelity = options.confirm_fidelity;
    double bias2 = 0, lo2 = 0, hi2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double sig = std::hypot(obs.sigma_measured[i], base_noise.sd_single[i]);
      const double rb = (obs.measured[i] - base_hi[i]) / sig;
      const double rf = (obs.measured[i] - fitted_hi[i]) / sig;
      c.chi2_baseline += rb * rb;
      c.chi2_fitted += rf * rf;
      bias2 += std::pow((base_hi[i] - loop_base_mean[i]) / sig, 2);
      lo2 += std::pow((fitted_lo[i] - loop_base_mean[i]) / sig, 2);
      hi2 += std::pow((fitted_hi[i] - base_hi[i]) / sig, 2);
    }
    c.delta_chi2 = c.chi2_baseline - c.chi2_fitted;
    const double k = parameters_fitted_earlier + chosen->score.parameters_charged;
    c.bar = std::max(
        chi_square_isf(options.alpha_add / static_cast<double>(candidates.size()), k),
        k * std::log(static_cast<double>(n)));
    c.bias_rms = std::sqrt(bias2 / static_cast<double>(n));
    c.effect_rms_loop = std::sqrt(lo2 / static_cast<double>(n));
    c.effect_rms_confirm = std::sqrt(hi2 / static_cast<double>(n));
    c.confirmed = c.delta_chi2 >= c.bar;
    if (!c.confirmed) report.verdict = Verdict::kNotConfirmed;
    report.confirmation = c;
    finish();
  }

  void finish() {
    stage = Stage::kDone;
    std::ostringstream s;
    const auto& b = report.before.test;
    s << "Baseline: chi2 = " << num(b.chi2) << " on " << b.dof << " dof (p = " << num(b.p_value)
      << "), " << (b.significant ? "more than noise" : "consistent with noise") << " at alpha "
      << num(b.alpha) << ". ";
    s << report.decision << " ";
    if (report.after) {
      const auto& a = report.after->test;
      s << "After adding " << *report.added_effect << " = " << num(*report.fitted_parameter)
        << " +- " << num(*report.fitted_sigma)
        << (chosen->info->unit == "1" ? std::string() : " " + std::string(chosen->info->unit))
        << ": chi2 = " << num(a.chi2) << " on " << a.dof << " dof (p = " << num(a.p_value)
        << "); RMS residual " << num(report.before.rms_normalised) << " -> "
        << num(report.after->rms_normalised) << " sigma. ";
    }
    if (report.confirmation) {
      const auto& c = *report.confirmation;
      s << "At the " << c.fidelity << " fidelity (furrow's baseline and the fitted model on the "
        << "common bed): chi2 " << num(c.chi2_baseline) << " -> " << num(c.chi2_fitted)
        << ", a drop of " << num(c.delta_chi2) << " against the bar " << num(c.bar) << " ("
        << (c.confirmed ? "confirmed" : "not confirmed") << "); the " << options.fidelity
        << " fidelity's own bias against it is " << num(c.bias_rms)
        << " sigma RMS, the fitted effects' change " << num(c.effect_rms_loop) << " sigma at the "
        << options.fidelity << " fidelity and " << num(c.effect_rms_confirm) << " at the "
        << c.fidelity << ". ";
    }
    // The fidelity is part of the verdict: a verdict at a coarse fidelity judges the model at
    // that fidelity, whose own bias against the next one may be larger than any effect.
    const std::string verdict = "Verdict at the " + options.fidelity + " fidelity: ";
    switch (report.verdict) {
      case Verdict::kNoSignificantResidual:
        s << verdict << "no significant residual; the model stands as it is.";
        break;
      case Verdict::kExplained:
        s << verdict << "explained by " << *report.added_effect << ".";
        break;
      case Verdict::kAmbiguous:
        s << verdict << "ambiguous; more measurements that separate the candidates are needed.";
        break;
      case Verdict::kNotConfirmed:
        s << verdict << "explained by " << *report.added_effect << ", but not confirmed at the "
          << report.confirmation->fidelity << " fidelity, so nothing is claimed.";
        break;
      case Verdict::kUnexplained: {
        s << verdict << "unexplained; the residual is more than noise and no registry effect "
             "removes it"
          << (report.added_effect ? " (" + *report.added_effect +
                                        " was the best available fit: do not read its "
                                        "parameter as a measurement)"
                                  : std::string())
          << ". Remaining pattern: ";
        const auto& st = report.after ? report.after->structure : report.before.structure;
        if (st.notable.empty()) s << "no single bias or trend stands out";
        for (std::size_t k = 0; k < st.notable.size(); ++k) s << (k ? "; " : "") << st.notable[k];
        s << ".";
        break;
      }
    }
    report.summary = s.str();
  }

  void complete_batch() {
    for (const auto& r : batch) {
      ++report.simulations[std::string(purpose_name(r.purpose))];
      ++report.simulations_by_fidelity[r.fidelity];
    }
    switch (stage) {
      case Stage::kBaseline:
        finish_baseline();
        break;
      case Stage::kScreen:
        finish_screen();
        break;
      case Stage::kSensitivity:
        finish_sensitivity(false);
        break;
      case Stage::kSensitivityRetry:
        finish_sensitivity(true);
        break;
      case Stage::kFit:
        finish_fit();
        break;
      case Stage::kFinal:
        finish_final();
        break;
      case Stage::kConfirm:
        finish_confirm();
        break;
      case Stage::kDone:
        break;
    }
    batch.clear();
    batch_index.clear();
    batch_results.clear();
    batch_issued = false;
  }
};

std::unique_ptr<LoopPlanner::State> LoopPlanner::State::make(Dataset dataset, LoopOptions options) {
  auto state = std::make_unique<State>();
  auto& s = *state;
  auto bad = [](const std::string& what) { throw std::invalid_argument("loop options: " + what); };
  if (options.replicates < 2 || options.replicates > 100)
    bad("replicates must be in [2, 100] (model noise needs several seeds)");
  if (options.sensitivity_seeds < 1 || options.sensitivity_seeds > options.replicates + 1)
    bad("sensitivity_seeds must be in [1, replicates + 1 = " +
        std::to_string(options.replicates + 1) + "] (beds the sensitivities run on), got " +
        std::to_string(options.sensitivity_seeds));
  if (!(options.default_relative_uncertainty > 0 && options.default_relative_uncertainty <= 1))
    bad("default_relative_uncertainty must be in (0, 1]");
  for (auto [name, v] : {std::pair{"alpha_residual", options.alpha_residual},
                         std::pair{"alpha_add", options.alpha_add}})
    if (!(v > 0 && v < 0.5)) bad(std::string(name) + " must be in (0, 0.5)");
  if (!(options.ambiguity_bic_margin >= 0)) bad("ambiguity_bic_margin must be >= 0");
  if (!(options.min_snr > 0)) bad("min_snr must be > 0");
  if (options.min_rows_to_add < 2) bad("min_rows_to_add must be >= 2");
  if (options.max_fit_iterations < 1 || options.max_fit_iterations > 20)
    bad("max_fit_iterations must be in [1, 20]");
  if (!options.confirm_fidelity.empty() && options.confirm_fidelity == options.fidelity)
    bad("confirm_fidelity must differ from fidelity (" + options.fidelity +
        "): a finer one, to check an explained verdict at");
  if (!options.screen_fidelity.empty() && options.screen_fidelity == options.fidelity)
    bad("screen_fidelity must differ from fidelity (" + options.fidelity +
        "): a cheaper one to screen at, or empty for the loop's own");
  if (options.screen_beds < 0 || options.screen_beds > options.replicates + 1)
    bad("screen_beds must be in [0, replicates + 1 = " + std::to_string(options.replicates + 1) +
        "] (0: every bed at another screen fidelity, else one), got " +
        std::to_string(options.screen_beds));
  if (!options.screen_fidelity.empty() && options.design != LoopDesign::kSequential)
    bad("screen_fidelity needs design sequential (the full design has no screen)");
  if (!(options.runoff_bic_margin >= 0))
    bad("runoff_bic_margin must be >= 0 (BIC window of the runoff; 0: no runoff)");
  if (!(options.contender_window_bic >= 0))
    bad("contender_window_bic must be >= 0 (BIC slack of the sequential design's screen)");
  if (options.max_effects < 1 || options.max_effects > 3)
    bad("max_effects must be in [1, 3] (effects the loop may add), got " +
        std::to_string(options.max_effects));
  if (dataset.rows.empty()) throw std::invalid_argument("dataset " + dataset.name + " is empty");

  s.obs = detail::build_observations(dataset, options.default_relative_uncertainty);
  if (options.effects.empty())
    options.effects = default_candidates();
  for (const auto& name : options.effects) {
    Candidate c;
    c.info = &find_effect(name);
    for (const auto& other : s.candidates)
      if (other.info == c.info) bad("effect '" + name + "' listed twice");
    s.candidates.push_back(c);
  }
  for (std::size_t r = 0; r < dataset.rows.size(); ++r)
    for (std::size_t k = 0; k < dataset.rows[r].points.size(); ++k) {
      const PointSpec& p = dataset.rows[r].points[k];
      std::size_t u = 0;
      while (u < s.points.size() &&
             !(s.points[u].tool == p.tool && s.points[u].soil == p.soil &&
               s.points[u].gang_deg == p.gang_deg && s.points[u].tilt_deg == p.tilt_deg &&
               s.points[u].depth_m == p.depth_m && s.points[u].speed_m_s == p.speed_m_s))
        ++u;
      if (u == s.points.size()) {
        s.points.push_back(p);
        s.point_origin.push_back({r, k});
        s.point_needs.push_back({});
      }
      if (s.row_points.size() <= r) s.row_points.resize(r + 1);
      s.row_points[r].push_back(u);
      for (std::size_t o = 0; o < kOutputCount; ++o)
        if (dataset.rows[r].measured[o]) s.point_needs[u][o] = true;
    }
  s.dataset = std::move(dataset);
  s.options = std::move(options);
  if (s.options.design == LoopDesign::kSequential) s.choose_design();
  s.loop_base_effects = s.options.base_effects;

  auto& rep = s.report;
  const auto& o = s.options;
  rep.dataset = s.dataset.name;
  rep.fidelity = o.fidelity;
  std::string names;
  for (const auto& n : o.effects) names += (names.empty() ? "" : ",") + n;
  rep.options = {{"effects", names},
                 {"base_seed", std::to_string(o.base_seed)},
                 {"replicates", std::to_string(o.replicates)},
                 {"sensitivity_seeds", std::to_string(o.sensitivity_seeds)},
                 {"default_relative_uncertainty", num(o.default_relative_uncertainty)},
                 {"alpha_residual", num(o.alpha_residual)},
                 {"alpha_add", num(o.alpha_add)},
                 {"ambiguity_bic_margin", num(o.ambiguity_bic_margin)},
                 {"min_snr", num(o.min_snr)},
                 {"max_nonlinearity", num(o.max_nonlinearity)},
                 {"min_rows_to_add", std::to_string(o.min_rows_to_add)},
                 {"max_fit_iterations", std::to_string(o.max_fit_iterations)},
                 {"runoff_bic_margin", num(o.runoff_bic_margin)},
                 {"fit_tolerance_sigmas", num(o.fit_tolerance_sigmas)},
                 {"fidelity", o.fidelity},
                 {"base_effects", describe(o.base_effects)},
                 {"max_effects", std::to_string(o.max_effects)},
                 {"design", std::string(loop_design_name(o.design))},
                 {"contender_window_bic", num(o.contender_window_bic)},
                 {"screen_fidelity", o.screen_fidelity.empty() ? o.fidelity : o.screen_fidelity},
                 {"screen_beds", std::to_string(o.screen_beds)},
                 {"confirm_fidelity", o.confirm_fidelity.empty() ? "none" : o.confirm_fidelity}};
  if (o.design == LoopDesign::kSequential)
    rep.screen_fidelity = o.screen_fidelity.empty() ? o.fidelity : o.screen_fidelity;
  std::ostringstream rules;
  rules << "Residuals are normalised by sqrt(sigma_measured^2 + sigma_model^2); sigma_measured is "
           "the row's standard error (else sd/sqrt(count), else sd, else "
        << num(o.default_relative_uncertainty)
        << " x |value|); sigma_model is the replicate-seed sd of one run (pooled per output) "
           "over sqrt(number of seeds). The residual is more than noise when P(chi2_N >= chi2) "
           "< "
        << num(o.alpha_residual)
        << ". Each candidate is fitted (one parameter, clamped to its range) on its "
           "finite-difference fingerprint, the mean paired difference over the first "
        << o.sensitivity_seeds
        << " bed(s) (common random numbers); the Gauss-Newton fit with real simulations runs on "
           "the same beds. An effect is added only if its "
           "likelihood-ratio test P(chi2_k >= delta chi2) < "
        << num(o.alpha_add) << " / " << s.candidates.size()
        << " (Bonferroni over the candidates), its BIC = chi2 + k ln N is below the baseline's "
           "(k = 1, 2 for a switch effect) and its leave-one-row-out chi2 is below the "
           "baseline's, and the dataset has at least "
        << o.min_rows_to_add << " rows. If another candidate (eligible or insensitive) is within "
        << num(o.ambiguity_bic_margin)
        << " BIC of the best, the result is ambiguous and nothing is added.";
  if (o.runoff_bic_margin > 0)
    rules << " When the best passes those rules and other contenders' linearised BICs are "
             "within "
          << num(o.runoff_bic_margin)
          << " of its, each of them is first fitted with real simulations (a runoff) and the "
             "rules are applied to their simulated chi-squares (the ambiguity rule where the "
             "winner's fit would explain the residual; otherwise no claim rests on the choice).";
  rules << " Candidates whose "
           "2-step response is below "
        << num(o.min_snr)
        << " x the model noise of that mean (one run's sd over sqrt(beds)) after one 4x step "
           "enlargement are insensitive and cannot win (the enlargement is also made when the "
           "response bends within the probes' span, nonlinearity above "
        << num(o.max_nonlinearity)
        << "), but one whose fit comes within the margin of the best still makes the result "
           "ambiguous. An effect whose neutral value lies inside its range is probed on both "
           "sides of it (a chord across the neutral value); one whose neutral value is a bound "
           "at 1 and 2 steps. "
           "After the fit, a residual still significant at the same alpha (dof N - k) is "
           "unexplained.";
  if (o.max_effects > 1)
    rules << " Up to " << o.max_effects
          << " effects are added by forward selection: while an added effect leaves the residual "
             "more than noise, a further stage fits one more on top of the fitted ones, its "
             "baseline the previous stage's final runs, with the same rules over the candidates "
             "left.";
  if (o.design == LoopDesign::kSequential)
    rules << " Sequential design: no candidate is probed when the baseline already fixes the "
             "verdict (fewer rows than the minimum, or a residual consistent with the noise); "
             "otherwise each is probed at "
          << s.design.size()
          << " design point(s) (per tool the lowest and the highest value of each varying "
             "variable, each starting on another bed, on "
          << s.screen_bed_count()
          << " bed(s) a point, paired with the baseline on each bed), "
             "its response at every point taken from a surrogate linear in the operating "
             "variables (in force units or relative to the baseline's |mean| + sd, whichever "
             "fits the design points better), and only the candidates "
             "within "
          << num(o.ambiguity_bic_margin + o.contender_window_bic)
          << " BIC of the best are probed at every point as in the full design; the others are "
             "ranked by their surrogate fit (\"screened out\") and still count as rivals in "
             "the ambiguity rule.";
  if (!o.screen_fidelity.empty())
    rules << " The screen runs at the " << o.screen_fidelity
          << " fidelity, with a baseline there at each design point on its bed; its responses "
             "are carried to the "
          << o.fidelity
          << " fidelity by a factor per tool and output learned from those paired baselines "
             "(loop = factor x screen, least squares through the origin), a relative response "
             "taken as the same at both.";
  if (!o.confirm_fidelity.empty())
    rules << " An explained verdict is confirmed at the " << o.confirm_fidelity
          << " fidelity: every point there with furrow's baseline and with the fitted effects, on "
             "the common bed; the claim stands only if the fitted effects lower the chi-square "
             "there by the add rules' bar, else the verdict is not_confirmed.";
  rep.rules = rules.str();
  return state;
}

LoopPlanner::LoopPlanner(Dataset dataset, LoopOptions options) {
  stages_.push_back(State::make(std::move(dataset), std::move(options)));
}

void LoopPlanner::next_stage_or_finish() {
  State& last = *stages_.back();
  const LoopReport& r = last.report;
  const bool another = r.added_effect && r.verdict == Verdict::kUnexplained &&
                       static_cast<int>(stages_.size()) < last.options.max_effects &&
                       last.candidates.size() > 1;
  if (another) {
    LoopOptions o = last.options;
    last.chosen->info->apply(o.base_effects, *r.fitted_parameter);
    o.effects.clear();
    for (const auto& c : last.candidates)
      if (&c != last.chosen) o.effects.emplace_back(c.info->name);
    auto next = State::make(last.dataset, std::move(o));
    next->next_id = last.next_id;
    next->loop_base_effects = last.loop_base_effects;
    next->loop_base_mean = last.loop_base_mean;
    next->parameters_fitted_earlier =
        last.parameters_fitted_earlier + last.chosen->score.parameters_charged;
    next->start_from_baseline(last.final_per_seed, last.final_points);
    stages_.push_back(std::move(next));
    return;
  }
  report_ = stages_.front()->report;
  for (std::size_t k = 1; k < stages_.size(); ++k) {
    const LoopReport& stage = stages_[k]->report;
    report_.further_stages.push_back(stage);
    report_.summary += " Effect " + std::to_string(k + 1) + ": " + stage.summary;
    for (const auto& [purpose, n] : stage.simulations) report_.simulations[purpose] += n;
    for (const auto& [fidelity, n] : stage.simulations_by_fidelity)
      report_.simulations_by_fidelity[fidelity] += n;
    if (stage.after) report_.after = stage.after;
    report_.verdict = stage.verdict;
    report_.confirmation = stage.confirmation;  // only the last stage confirms
  }
}

LoopPlanner::~LoopPlanner() = default;
LoopPlanner::LoopPlanner(LoopPlanner&&) noexcept = default;
LoopPlanner& LoopPlanner::operator=(LoopPlanner&&) noexcept = default;

std::vector<SimRequest> LoopPlanner::next_batch() {
  if (done()) return {};
  auto& s = *stages_.back();
  if (s.stage == Stage::kDone) return {};
  if (s.batch_issued) {
    if (s.outstanding > 0)
      throw std::logic_error("loop: " + std::to_string(s.outstanding) +
                             " results of the current batch are still outstanding");
  }
  s.batch.clear();
  switch (s.stage) {
    case Stage::kBaseline:
      s.plan_baseline();
      break;
    case Stage::kScreen:
      s.plan_screen();
      break;
    case Stage::kSensitivity:
      s.plan_sensitivity(false);
      break;
    case Stage::kSensitivityRetry:
      s.plan_sensitivity(true);
      break;
    case Stage::kFit:
      s.plan_fit();
      break;
    case Stage::kFinal:
      s.plan_final();
      break;
    case Stage::kConfirm:
      s.plan_confirm();
      break;
    case Stage::kDone:
      return {};
  }
  s.batch_index.clear();
  for (std::size_t k = 0; k < s.batch.size(); ++k) s.batch_index[s.batch[k].id] = k;
  s.batch_results.assign(s.batch.size(), std::nullopt);
  s.outstanding = s.batch.size();
  s.batch_issued = true;
  return s.batch;
}

void LoopPlanner::submit_results(std::span<const SimResult> results) {
  auto& s = *stages_.back();
  if (!s.batch_issued) throw std::logic_error("loop: no batch is waiting for results");
  for (const auto& r : results) {
    const auto it = s.batch_index.find(r.request_id);
    if (it == s.batch_index.end())
      throw std::invalid_argument("loop: result for unknown request id " +
                                  std::to_string(r.request_id));
    auto& slot = s.batch_results[it->second];
    if (slot)
      throw std::invalid_argument("loop: duplicate result for request id " +
                                  std::to_string(r.request_id));
    // Check before storing, so a bad result leaves the planner as it was.
    const auto& req = s.batch[it->second];
    const auto& row = s.dataset.rows[req.row];
    for (std::size_t k = 0; k < kOutputCount; ++k)
      if (s.point_needs[req.point_index][k] && !r.outputs.values[k])
        throw std::invalid_argument(
            "loop: result for request id " + std::to_string(r.request_id) + " (row '" + row.id +
            "', " + std::string(purpose_name(req.purpose)) + ") lacks output " +
            std::string(output_name(static_cast<Output>(k))) + " which the dataset measures");
    slot = r.outputs;
    --s.outstanding;
  }
  if (s.outstanding == 0) {
    s.complete_batch();
    if (s.stage == Stage::kDone) next_stage_or_finish();
  }
}

// Done when the last stage is and no further one was started (next_stage_or_finish).
bool LoopPlanner::done() const { return stages_.back()->stage == Stage::kDone; }

std::string LoopPlanner::stage() const {
  const std::string name = stage_name(stages_.back()->stage);
  return stages_.size() == 1 ? name : name + " (effect " + std::to_string(stages_.size()) + ")";
}

const LoopReport& LoopPlanner::report() const {
  if (!done()) throw std::logic_error("loop: report() before the loop is done");
  return report_;
}

std::string_view loop_design_name(LoopDesign design) {
  return design == LoopDesign::kSequential ? "sequential" : "full";
}

LoopDesign parse_loop_design(std::string_view name) {
  if (name == "full") return LoopDesign::kFull;
  if (name == "sequential") return LoopDesign::kSequential;
  throw std::invalid_argument("unknown loop design '" + std::string(name) +
                              "'; allowed: full, sequential");
}

std::vector<AddedEffect> added_effects(const LoopReport& report) {
  std::vector<AddedEffect> added;
  auto add = [&added](const LoopReport& r) {
    if (r.added_effect && r.fitted_parameter)
      added.push_back({*r.added_effect, *r.fitted_parameter, *r.fitted_sigma, *r.fitted_low95,
                       *r.fitted_high95});
  };
  add(report);
  for (const auto& stage : report.further_stages) add(stage);
  return added;
}

}  // namespace furrow::loop
