// The sequential design's screen (docs/loop.md, "The sequential design"): the design points,
// the screen's probes there (at the loop's fidelity or a cheaper one, carried over by the
// fidelity correction its paired baselines give), the surrogate score and the contenders.
#include "planner_state.h"

namespace furrow::loop {

void LoopPlanner::State::choose_design() {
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
          if (z(u, v) == end && (best == m || off_axis(u, v) < off_axis(best, v) - 1e-12)) best = u;
        if (std::find(chosen.begin(), chosen.end(), best) == chosen.end()) chosen.push_back(best);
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

std::size_t LoopPlanner::State::screen_bed_count() const {
  if (options.screen_beds > 0) return static_cast<std::size_t>(options.screen_beds);
  return screen_elsewhere() ? seeds().size() : 1;
}

std::size_t LoopPlanner::State::screen_bed(std::size_t j, std::size_t b) const {
  return (design_bed[j] + b) % seeds().size();
}

void LoopPlanner::State::add_screen_request(const EffectInfo* effect, double parameter,
                                            std::size_t j) {
  for (std::size_t b = 0; b < screen_bed_count(); ++b) {
    add_point_request(Purpose::kScreen, effect, parameter, seeds()[screen_bed(j, b)], screen_round,
                      design[j]);
    if (screen_elsewhere()) batch.back().fidelity = options.screen_fidelity;
  }
}

Outputs LoopPlanner::State::next_screen_mean(std::size_t& at) const {
  const std::size_t beds = screen_bed_count();
  Outputs mean;
  for (std::size_t b = 0; b < beds; ++b, ++at)
    for (std::size_t o = 0; o < kOutputCount; ++o)
      if (const auto& v = (*batch_results[at]).values[o])
        mean.values[o] = mean.values[o].value_or(0) + *v / static_cast<double>(beds);
  return mean;
}

Outputs LoopPlanner::State::loop_base_at(std::size_t j) const {
  const std::size_t beds = screen_bed_count();
  Outputs mean;
  for (std::size_t b = 0; b < beds; ++b)
    for (std::size_t o = 0; o < kOutputCount; ++o)
      if (const auto& v = base_points[screen_bed(j, b)][design[j]].values[o])
        mean.values[o] = mean.values[o].value_or(0) + *v / static_cast<double>(beds);
  return mean;
}

void LoopPlanner::State::plan_screen() {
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

double LoopPlanner::State::gain(std::size_t j, std::size_t o) const {
  return screen_elsewhere() ? fidelity_gain[j][o] : 1.0;
}

void LoopPlanner::State::learn_fidelity_correction() {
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

Vec LoopPlanner::State::surrogate(const std::vector<Outputs>& response) const {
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
      auto scale = [&](std::size_t u, bool relative) { return relative ? point_scale[u][o] : 1.0; };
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

auto LoopPlanner::State::screen_chord(const Candidate& c, std::size_t j) const -> ScreenChord {
  const auto& e = *c.info;
  const Outputs* ref = e.is_switch ? &c.screen_on[j] : &screen_reference(j);
  if (two_sided(e)) return {c.p1, c.p2, &c.screen_p1[j], &c.screen_p2[j], ref};
  if (c.p2 > reference_of(e)) return {reference_of(e), c.p2, ref, &c.screen_p2[j], ref};
  return {c.p2, reference_of(e), &c.screen_p2[j], ref, ref};
}

void LoopPlanner::State::finish_screen() {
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

auto LoopPlanner::State::screen_stats(const Candidate& c) const -> ScreenStats {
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

void LoopPlanner::State::score_from_screen(Candidate& c) {
  const auto& e = *c.info;
  std::vector<Outputs> jump(design.size()), slope(design.size());
  for (std::size_t j = 0; j < design.size(); ++j) {
    const std::size_t u = design[j];
    const ScreenChord ch = screen_chord(c, j);
    const Outputs& base = screen_reference(j);
    for (std::size_t o = 0; o < kOutputCount; ++o) {
      if (!point_needs[u][o]) continue;
      jump[j].values[o] = gain(j, o) * (*ch.ref->values[o] - *base.values[o]);
      slope[j].values[o] = gain(j, o) * (*ch.yc->values[o] - *ch.ya->values[o]) / (ch.pc - ch.pa);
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

double LoopPlanner::State::contender_bar() const {
  double best_bic = std::numeric_limits<double>::infinity();
  for (const auto& c : candidates)
    if (c.score.status != "not applicable") best_bic = std::min(best_bic, c.score.bic);
  return best_bic + options.ambiguity_bic_margin + options.contender_window_bic;
}

void LoopPlanner::State::make_contender(Candidate& c) {
  c.contender = true;
  // A contender is probed as the full design would probe it: from the nominal step, with the
  // full design's own enlargement rule. The screen's enlargement was for the few design points'
  // weaker signal; carried over, it changed the chord a contender is linearised on (a synthetic
  // two-effect case went from explained to ambiguous).
  if (c.retried) {
    set_probes(c, c.info->fd_step);
    c.retried = false;
  }
}

void LoopPlanner::State::pick_contenders() {
  const double bar = contender_bar();
  bool any = false;
  for (auto& c : candidates) {
    c.contender = false;
    if (c.score.status == "not applicable") continue;
    if (c.score.bic <= bar)
      make_contender(c);
    else
      c.score.status = "screened out";
    any = any || c.contender;
  }
  if (any) {
    stage = Stage::kSensitivity;
    return;
  }
  rank();
  decide();
}

// A contender's probes at every point replace its screen's surrogate and may move its BIC (on a
// free-rolling disc's 8-row design from under 36.4 on the screen to 50.5), so that a candidate
// screened out against the screen's best is now within the window of the probed best: it is
// probed in its turn, rather than left to decide the verdict on its surrogate alone through the
// ambiguity rule (which there made the loop "ambiguous" on a rival never probed).
bool LoopPlanner::State::promote_screened() {
  const double bar = contender_bar();
  bool any = false;
  for (auto& c : candidates) {
    if (c.contender || c.score.status != "screened out" || c.score.bic > bar) continue;
    make_contender(c);
    any = true;
  }
  if (any) stage = Stage::kSensitivity;
  return any;
}

void LoopPlanner::State::compare_with_screen(Candidate& c) const {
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

}  // namespace furrow::loop
