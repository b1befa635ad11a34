// The loop's state machine: which simulations come next, and what their results mean: the
// baseline, the sensitivities and the ranking, the decision, the fit, the final runs, the
// confirmation and the batches (planner_state.h; the screen and the runoff have files of their
// own).
#include "planner_state.h"

namespace furrow::loop {

std::vector<std::uint64_t> LoopPlanner::State::seeds() const {
  std::vector<std::uint64_t> s;
  for (int i = 0; i <= options.replicates; ++i) s.push_back(options.base_seed + i);
  return s;
}

std::size_t LoopPlanner::State::sensitivity_seed_count() const {
  return static_cast<std::size_t>(options.sensitivity_seeds);
}

std::size_t LoopPlanner::State::bed_of(std::size_t u, std::size_t k) const {
  if (options.design == LoopDesign::kFull) return k;
  return (u + k) % (static_cast<std::size_t>(options.replicates) + 1);
}

void LoopPlanner::State::add_sensitivity_requests(Purpose purpose, const EffectInfo* effect,
                                                  double parameter, int iteration) {
  const auto s = seeds();
  for (std::size_t k = 0; k < sensitivity_seed_count(); ++k)
    for (std::size_t u = 0; u < points.size(); ++u)
      add_point_request(purpose, effect, parameter, s[bed_of(u, k)], iteration, u);
}

void LoopPlanner::State::add_requests(Purpose purpose, const EffectInfo* effect, double parameter,
                                      std::uint64_t seed, int iteration) {
  for (std::size_t u = 0; u < points.size(); ++u)
    add_point_request(purpose, effect, parameter, seed, iteration, u);
}

void LoopPlanner::State::add_point_request(Purpose purpose, const EffectInfo* effect,
                                           double parameter, std::uint64_t seed, int iteration,
                                           std::size_t u) {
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

Vec LoopPlanner::State::values_from(std::size_t first) const {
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

Vec LoopPlanner::State::sensitivity_values_from(std::size_t first) const {
  const std::size_t m = points.size(), beds = sensitivity_seed_count();
  Vec y(obs.size(), 0);
  for (std::size_t k = 0; k < beds; ++k) {
    const Vec yk = values_from(first + k * m);
    for (std::size_t i = 0; i < y.size(); ++i) y[i] += yk[i] / static_cast<double>(beds);
  }
  return y;
}

Vec LoopPlanner::State::slot_values(const std::vector<std::vector<Outputs>>& per_seed_points,
                                    std::size_t k) const {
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

Vec LoopPlanner::State::mean_of_sensitivity_beds(
    const std::vector<std::vector<Outputs>>& per_seed_points) const {
  const std::size_t beds = sensitivity_seed_count();
  Vec y(obs.size(), 0);
  for (std::size_t k = 0; k < beds; ++k) {
    const Vec yk = slot_values(per_seed_points, k);
    for (std::size_t i = 0; i < y.size(); ++i) y[i] += yk[i] / static_cast<double>(beds);
  }
  return y;
}

double LoopPlanner::State::sensitivity_snr(const Vec& d) const {
  return norm_over(d, base_noise.sd_single) *
         std::sqrt(static_cast<double>(sensitivity_seed_count()));
}

void LoopPlanner::State::plan_baseline() {
  const auto s = seeds();
  for (std::size_t k = 0; k < s.size(); ++k)
    add_requests(k == 0 ? Purpose::kBaseline : Purpose::kReplicate, nullptr, 0, s[k], 0);
}

std::vector<std::vector<Outputs>> LoopPlanner::State::point_outputs_per_seed() const {
  const std::size_t m = points.size();
  std::vector<std::vector<Outputs>> out(static_cast<std::size_t>(options.replicates) + 1);
  for (std::size_t k = 0; k < out.size(); ++k)
    for (std::size_t u = 0; u < m; ++u) out[k].push_back(*batch_results[k * m + u]);
  return out;
}

void LoopPlanner::State::finish_baseline() {
  const std::size_t m = points.size();
  std::vector<Vec> per_seed;
  for (std::size_t k = 0; k <= static_cast<std::size_t>(options.replicates); ++k)
    per_seed.push_back(values_from(k * m));
  judge_baseline(std::move(per_seed), point_outputs_per_seed());
  loop_base_mean = base_noise.mean;
  after_baseline();
}

void LoopPlanner::State::start_from_baseline(std::vector<Vec> per_seed,
                                             std::vector<std::vector<Outputs>> per_point) {
  judge_baseline(std::move(per_seed), std::move(per_point));
  after_baseline();
}

void LoopPlanner::State::after_baseline() {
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

void LoopPlanner::State::judge_baseline(std::vector<Vec> per_seed,
                                        std::vector<std::vector<Outputs>> per_point) {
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
                                 parameters_fitted_earlier, options.alpha_residual);
  chi2_base = report.before.test.chi2;
  for (auto& c : candidates) set_probes(c, c.info->fd_step);
}

bool LoopPlanner::State::two_sided(const EffectInfo& e) {
  const double ref = reference_of(e);
  return !e.is_switch && e.min < ref && ref < e.max;
}

void LoopPlanner::State::set_probes(Candidate& c, double step) {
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

auto LoopPlanner::State::ordered(const Candidate& c) -> Probes {
  std::array<std::pair<double, const Vec*>, 3> pts{
      {{reference_of(*c.info), &c.y_ref}, {c.p1, &c.y1}, {c.p2, &c.y2}}};
  std::sort(pts.begin(), pts.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  return {pts[0].first, pts[1].first, pts[2].first, pts[0].second, pts[1].second, pts[2].second};
}

double LoopPlanner::State::span(const Candidate& c) {
  const Probes p = ordered(c);
  return p.pc - p.pa;
}

double LoopPlanner::State::probe_gap(const Candidate& c) {
  const double ref = reference_of(*c.info);
  return std::min(std::abs(c.p1 - ref), std::abs(c.p2 - ref));
}

void LoopPlanner::State::measure_points() {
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

void LoopPlanner::State::pool_point_noise() {
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const auto& [row, output] = obs.keys[i];
    if (row_points[row].size() != 1) continue;
    point_sd[row_points[row][0]][static_cast<std::size_t>(output)] = base_noise.sd_single[i];
  }
}

void LoopPlanner::State::plan_sensitivity(bool retry) {
  for (auto& c : candidates) {
    if (!c.contender || c.probed || (retry && !c.retried)) continue;
    const auto& e = *c.info;
    if (e.is_switch && !retry)
      add_sensitivity_requests(Purpose::kSensitivityRef, &e, reference_of(e), 0);
    add_sensitivity_requests(Purpose::kSensitivityStep1, &e, c.p1, retry);
    add_sensitivity_requests(Purpose::kSensitivityStep2, &e, c.p2, retry);
  }
}

void LoopPlanner::State::finish_sensitivity(bool retry) {
  const std::size_t block = points.size() * sensitivity_seed_count();
  std::size_t at = 0;
  for (auto& c : candidates) {
    if (!c.contender || c.probed || (retry && !c.retried)) continue;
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
    if (!c.contender || c.probed || (retry && !c.retried)) continue;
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
  for (auto& c : candidates) c.probed = c.probed || c.contender;
  score_all();
  if (promote_screened()) return;
  decide();
}

bool LoopPlanner::State::enlarge(Candidate& c) const {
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

auto LoopPlanner::State::chord_stats(const Candidate& c) const -> ChordStats {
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

void LoopPlanner::State::score(Candidate& c) {
  ChordStats st = chord_stats(c);
  c.jacobian = std::move(st.jacobian);
  set_status(c.score, st.moves, st.snr, st.nonlinearity);
  fit_linearised(c);
  compare_with_screen(c);
}

void LoopPlanner::State::set_status(EffectScore& s, bool moves, double snr,
                                    double nonlinearity) const {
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

void LoopPlanner::State::fit_linearised(Candidate& c) {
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

void LoopPlanner::State::score_all() {
  for (auto& c : candidates)
    if (c.contender) score(c);
  rank();
}

void LoopPlanner::State::rank() {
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

bool LoopPlanner::State::passes_add_tests(double lrt_p_value, double delta_bic) const {
  const double level = options.alpha_add / static_cast<double>(candidates.size());
  return lrt_p_value < level && delta_bic < 0;
}

bool LoopPlanner::State::significant(const EffectScore& s) const {
  return eligible(s) && passes_add_tests(s.lrt_p_value, s.delta_bic) &&
         s.cv_chi2 < report.before.cv_chi2;
}

void LoopPlanner::State::decide() {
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
        << num(report.before.test.chi2) << " on " << report.before.test.dof
        << " dof, p = " << num(report.before.test.p_value) << " >= alpha "
        << num(report.before.test.alpha) << "): there is nothing to explain, so no effect is added";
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
                       ", delta BIC = " + num(best->delta_bic) + ", CV chi2 " + num(best->cv_chi2) +
                       " vs baseline " + num(report.before.cv_chi2) + ")"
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
        << num(rival->bic - best->bic) << " < margin " << num(options.ambiguity_bic_margin) << ")";
    if (rival->status == "screened out")
      why << "; " << rival->name << " was screened out (ranked by the screen's surrogate, not "
          << "probed at every point), but it cannot be excluded either";
    else if (!eligible(*rival))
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

void LoopPlanner::State::begin_fit(Candidate& c) {
  chosen = &c;
  const auto& e = *c.info;
  evaluations = {{reference_of(e), c.y_ref}, {c.p1, c.y1}, {c.p2, c.y2}};
  fit.clear();
  current = c.score.parameter;
  fit_sigma = c.score.parameter_sigma;
  stage = Stage::kFit;
}

Vec LoopPlanner::State::corrected(const Vec& y_beds) const {
  Vec y(obs.size());
  for (std::size_t i = 0; i < obs.size(); ++i)
    y[i] = base_noise.mean[i] + (y_beds[i] - base_sensitivity_mean[i]);
  return y;
}

Vec LoopPlanner::State::secant_at(double p, const Vec& y_p) const {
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

void LoopPlanner::State::plan_fit() {
  add_sensitivity_requests(Purpose::kFitIteration, chosen->info, current,
                           static_cast<int>(fit.size()) + 1);
}

void LoopPlanner::State::finish_fit() {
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

void LoopPlanner::State::plan_final() {
  for (auto s : seeds()) add_requests(Purpose::kFinal, chosen->info, current, s, 0);
}

void LoopPlanner::State::finish_final() {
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
  Assessment after = detail::assess(obs, noise.mean, sigma_model, cv, parameters_fitted_earlier + k,
                                    options.alpha_residual);
  const double dof = std::max(1.0, static_cast<double>(n) - parameters_fitted_earlier - k);
  // The slope the bed-by-bed estimate steps with: the final beds' own mean response where it
  // can be had, the chord from the baseline on the same beds (the effect's neutral, so not for a
  // switch, whose baseline is off) when the fit moved far enough from it and the response is
  // straight enough for a chord from neutral to be the local slope (its probes' nonlinearity
  // within max_nonlinearity); else the fit's secant, local but from the sensitivity beds, whose
  // mean response may differ from these beds' by their scatter.
  Vec j_beds = j;
  report.fitted_slope = "secant";
  if (!e.is_switch && std::abs(current - e.neutral) >= probe_gap(*chosen) / 2 &&
      chosen->score.nonlinearity <= options.max_nonlinearity) {
    for (std::size_t i = 0; i < n; ++i)
      j_beds[i] = (noise.mean[i] - base_noise.mean[i]) / (current - e.neutral);
    report.fitted_slope = "chord";
  }
  const auto est = detail::bedwise_estimate(obs, per_seed, j_beds, sig, current, e.min, e.max,
                                            after.test.chi2 / dof);
  report.simulated_parameter = current;
  report.fitted_parameter = est.parameter;
  report.fitted_sigma = est.sigma;
  report.fitted_low95 = est.low95;
  report.fitted_high95 = est.high95;
  report.fitted_sigma_data = est.sigma_data;
  report.fitted_sigma_beds = est.sigma_beds;
  report.fitted_dof = est.dof;
  report.fitted_per_bed = est.per_bed;
  report.fit = fit;
  report.verdict = after.test.significant ? Verdict::kUnexplained : Verdict::kExplained;
  report.after = std::move(after);
  final_sigma = sig;
  final_dof = dof;
  bedwise = est;
  if (options.profile_interval && choose_profile_values()) {
    stage = Stage::kProfile;
    return;
  }
  after_final();
}

void LoopPlanner::State::after_final() {
  if (report.verdict == Verdict::kExplained && !options.confirm_fidelity.empty()) {
    stage = Stage::kConfirm;
    return;
  }
  finish();
}

void LoopPlanner::State::plan_confirm() {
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

void LoopPlanner::State::finish_confirm() {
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
  c.bar = std::max(chi_square_isf(options.alpha_add / static_cast<double>(candidates.size()), k),
                   k * std::log(static_cast<double>(n)));
  c.bias_rms = std::sqrt(bias2 / static_cast<double>(n));
  c.effect_rms_loop = std::sqrt(lo2 / static_cast<double>(n));
  c.effect_rms_confirm = std::sqrt(hi2 / static_cast<double>(n));
  c.confirmed = c.delta_chi2 >= c.bar;
  if (!c.confirmed) report.verdict = Verdict::kNotConfirmed;
  report.confirmation = c;
  finish();
}

void LoopPlanner::State::finish() {
  stage = Stage::kDone;
  std::ostringstream s;
  const auto& b = report.before.test;
  s << "Baseline: chi2 = " << num(b.chi2) << " on " << b.dof << " dof (p = " << num(b.p_value)
    << "), " << (b.significant ? "more than noise" : "consistent with noise") << " at alpha "
    << num(b.alpha) << ". ";
  s << report.decision << " ";
  if (report.after) {
    const auto& a = report.after->test;
    s << "After adding " << *report.added_effect << " = " << num(*report.fitted_parameter) << " +- "
      << num(*report.fitted_sigma)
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
      s << verdict
        << "unexplained; the residual is more than noise and no registry effect "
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

void LoopPlanner::State::complete_batch() {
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
    case Stage::kProfile:
      finish_profile();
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
  if (options.effects.empty()) options.effects = default_candidates();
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
                 {"confirm_fidelity", o.confirm_fidelity.empty() ? "none" : o.confirm_fidelity},
                 {"profile_interval", o.profile_interval ? "true" : "false"}};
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
           "unexplained. The fitted value is the mean of one Gauss-Newton step from the final "
           "runs' value on each bed alone, its sigma the measurements' part and the beds' "
           "spread together, the 95 % interval Student's t on their Welch-Satterthwaite dof.";
  if (o.profile_interval)
    rules << " Profile: the added effect also runs at the final value -+ max(3 sigma, the "
             "probes' gap) on every bed, and the parabola of the chi-square through the three "
             "sets the value and the measurements' part of the sigma; an interval end beyond "
             "the profiled values runs to the range's bound.";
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
             "the ambiguity rule; one that comes within that window of the best once the "
             "contenders' probes have replaced their surrogates is probed in its turn.";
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
    last.chosen->info->apply(o.base_effects, *r.simulated_parameter);  // the runs it starts from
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
    case Stage::kProfile:
      s.plan_profile();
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
