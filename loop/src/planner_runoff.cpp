// The runoff (docs/loop.md, "The loop, stage by stage", step 3): the contenders within
// runoff_bic_margin of the best fitted with real simulations, and the decision on their
// simulated chi-squares.
#include "planner_state.h"

namespace furrow::loop {

bool LoopPlanner::State::start_runoff(const EffectScore& best) {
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

void LoopPlanner::State::finish_runoff_member() {
  runoff_fits.push_back({chosen, evaluations, fit, current, fit_sigma});
  if (!runoff_queue.empty()) {
    Candidate* next = runoff_queue.front();
    runoff_queue.erase(runoff_queue.begin());
    begin_fit(*next);
    return;
  }
  decide_runoff();
}

void LoopPlanner::State::decide_runoff() {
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
  why << "runoff of " << report.runoff.size() << " contenders (their linearised BICs within "
      << num(options.runoff_bic_margin) << " of the best's), each fitted with real simulations: ";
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
        << num(win.bic) << " vs " << num(rival_bic) << ", difference " << num(rival_bic - win.bic)
        << " < margin " << num(options.ambiguity_bic_margin)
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

}  // namespace furrow::loop
