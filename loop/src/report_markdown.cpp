// LoopReport -> Markdown, for `furrow loop report` and the HTML report.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "furrow/loop/report.h"

namespace furrow::loop {
namespace {

// Above this common-random-number noise ratio a single sensitivity bed misleads (docs/loop.md:
// the synthetic tests' 0.16 is harmless; the mini beds' 0.6 moved a fit from 18 to 12.7).
constexpr double kCrnWarnRatio = 0.3;

std::string g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

const OutputError* find_error(const Assessment& a, Output o) {
  for (const auto& e : a.errors)
    if (e.output == o) return &e;
  return nullptr;
}

void residual_table(std::ostringstream& md, const Assessment& a) {
  md << "| row | tool | output | gang deg | tilt deg | depth m | speed m/s | measured | sigma "
        "meas | model | sigma model | residual | normalised |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& o : a.observations)
    md << "| " << o.row_id << " | " << o.tool << " | " << output_name(o.output) << " | "
       << g(o.gang_deg) << " | " << g(o.tilt_deg) << " | " << g(o.depth_m) << " | "
       << g(o.speed_m_s) << " | " << g(o.measured) << " | " << g(o.sigma_measured)
       << (o.sigma_defaulted ? " (default)" : "") << " | " << g(o.model) << " | "
       << g(o.sigma_model) << " | " << g(o.residual) << " | " << g(o.normalised) << " |\n";
}

void structure(std::ostringstream& md, const Assessment& a) {
  md << "Chi-square " << g(a.test.chi2) << " on " << a.test.dof << " dof, p = " << g(a.test.p_value)
     << " (" << (a.test.significant ? "more than noise" : "consistent with noise") << " at alpha "
     << g(a.test.alpha) << "); RMS normalised residual " << g(a.rms_normalised) << ".\n\n";
  md << "| output | n | bias | bias / sigma | z |\n|---|---|---|---|---|\n";
  for (const auto& b : a.structure.bias)
    md << "| " << output_name(b.output) << " | " << b.n << " | " << g(b.mean_residual) << " | "
       << g(b.mean_normalised) << " | " << g(b.z) << " |\n";
  if (!a.structure.trends.empty()) {
    md << "\nResidual (in sigmas) against each operating variable:\n\n"
          "| output | variable | n | slope | se | t |\n|---|---|---|---|---|---|\n";
    for (const auto& t : a.structure.trends)
      md << "| " << output_name(t.output) << " | " << t.variable << " | " << t.n << " | "
         << g(t.slope) << " | " << g(t.slope_se) << " | " << g(t.t) << " |\n";
  }
  if (!a.structure.tools.empty()) {
    md << "\n| tool | output | n | mean / sigma | z |\n|---|---|---|---|---|\n";
    for (const auto& t : a.structure.tools)
      md << "| " << t.tool << " | " << output_name(t.output) << " | " << t.n << " | "
         << g(t.mean_normalised) << " | " << g(t.z) << " |\n";
  }
  md << "\nNotable: " << (a.structure.notable.empty() ? std::string("none") : "") << "\n";
  for (const auto& n : a.structure.notable) md << "- " << n << "\n";
  md << "\n";
}

// The sequential design's screen: the fidelity it ran at, the corrections that carried its
// responses to the loop's fidelity, and how well it predicted the contenders' probes.
void screen_section(std::ostringstream& md, const LoopReport& r) {
  if (r.screen_fidelity.empty()) return;
  md << "Screen at the " << r.screen_fidelity << " fidelity";
  if (!r.fidelity_corrections.empty()) {
    md << "; its responses carried to the " << r.fidelity
       << " fidelity by the factors its paired baselines give (" << r.fidelity << " = factor x "
       << r.screen_fidelity << "):\n\n| tool | output | design points | factor | misfit |\n"
                              "|---|---|---|---|---|\n";
    for (const auto& c : r.fidelity_corrections)
      md << "| " << c.tool << " | " << output_name(c.output) << " | " << c.points << " | "
         << g(c.gain) << " | " << g(c.misfit) << " |\n";
  } else {
    md << ".\n";
  }
  bool any = false;
  for (const auto& s : r.ranking) any = any || s.screen_size_ratio.has_value();
  if (any) {
    md << "\nThe screen against the contenders' probes at every point (response at the probes' "
          "outer step, sigma-weighted; 1 and 1 = predicted exactly):\n\n"
          "| candidate | size, screen / probes | cosine |\n|---|---|---|\n";
    for (const auto& s : r.ranking)
      if (s.screen_size_ratio)
        md << "| " << s.name << " | " << g(*s.screen_size_ratio) << " | "
           << (s.screen_cosine ? g(*s.screen_cosine) : std::string("-")) << " |\n";
  }
  md << "\n";
}

}  // namespace

std::string to_markdown(const LoopReport& r) {
  std::ostringstream md;
  md << "# Loop report: " << r.dataset << "\n\n";
  md << "Fidelity `" << r.fidelity << "`. Verdict: **" << verdict_name(r.verdict) << "**.\n\n"
     << r.summary << "\n\n";
  const auto added = added_effects(r);
  if (added.size() > 1) {
    md << "Effects added, stage by stage:\n\n| stage | effect | parameter | sigma | 95 % interval "
          "|\n|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < added.size(); ++k)
      md << "| " << k + 1 << " | " << added[k].name << " | " << g(added[k].parameter) << " | "
         << g(added[k].sigma) << " | " << g(added[k].low95) << " .. " << g(added[k].high95)
         << " |\n";
    md << "\nThe error table and the \"after\" section below are after the last stage's fit; "
          "the ranking and the fit iterations are the first stage's (each later stage follows "
          "the rules section).\n\n";
  }
  md << "## Error before and after\n\n"
        "| output | n | RMSE before | RMSE after | RMSE after (CV) | MARE before | MARE after | "
        "MARE after (CV) |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& b : r.before.errors) {
    const OutputError* a = r.after ? find_error(*r.after, b.output) : nullptr;
    auto pct = [](double v) { return g(100 * v) + " %"; };
    md << "| " << output_name(b.output) << " | " << b.n << " | " << g(b.rmse) << " | "
       << (a ? g(a->rmse) : "-") << " | " << (a ? g(a->rmse_cv) : "-") << " | " << pct(b.mare)
       << " | " << (a ? pct(a->mare) : "-") << " | " << (a ? pct(a->mare_cv) : "-") << " |\n";
  }
  md << "\nBefore, nothing is fitted, so its cross-validated error equals the in-sample one.\n\n";
  if (r.fitted_parameter) {
    md << "Fitted " << *r.added_effect << " = " << g(*r.fitted_parameter) << " +- "
       << g(*r.fitted_sigma) << " (95 % interval " << g(*r.fitted_low95) << " .. "
       << g(*r.fitted_high95) << ").";
    if (r.simulated_parameter) {
      md << " The final runs put it at " << g(*r.simulated_parameter)
         << " on every bed; one Gauss-Newton step from there on each bed alone gives";
      for (std::size_t k = 0; k < r.fitted_per_bed.size(); ++k)
        md << (k ? ", " : " ") << g(r.fitted_per_bed[k]);
      md << " (the steps' slope "
         << (r.fitted_slope == "chord" ? "the final beds' own chord from the baseline"
                                       : "the fit's secant on the sensitivity beds")
         << "), whose spread is the beds' part of the sigma, " << g(*r.fitted_sigma_beds) << ".";
      if (r.profile) {
        const auto& p = *r.profile;
        md << " Profile of real simulations (every point on every bed): chi2 " << g(p.chi2[0])
           << " / " << g(p.chi2[1]) << " / " << g(p.chi2[2]) << " at " << g(p.parameter[0])
           << " / " << g(p.parameter[1]) << " / " << g(p.parameter[2])
           << "; the parabola's minimum is the value, its curvature (" << g(p.curvature)
           << ") the measurements' part of the sigma, " << g(*r.fitted_sigma_data);
        if (!p.bounded_low || !p.bounded_high)
          md << "; the interval's " << (!p.bounded_low && !p.bounded_high ? "two ends lie"
                                        : !p.bounded_low                 ? "lower end lies"
                                                                         : "upper end lies")
             << " beyond the profiled values, so it runs to the range's bound";
        md << ".";
      } else {
        md << " The value is the steps' mean, the measurements' part of the sigma "
           << g(*r.fitted_sigma_data) << " (from the slope"
           << (r.fitted_slope == "chord"
                   ? ")."
                   : ", whose noise makes it too small where the sensitivity beds are few and "
                     "chaotic: loop.profile_interval measures it with real runs).");
      }
      md << " The interval: Student's t on " << g(*r.fitted_dof) << " degrees of freedom.";
    }
    md << "\n\n";
  }
  md << "## Ranking of candidate effects\n\n" << r.decision << "\n\n";
  md << "| rank | candidate | kind | status | step | SNR | nonlin. | parameter | sigma | detectable "
        "| delta chi2 | LRT p | delta BIC | CV chi2 |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : r.ranking)
    md << "| " << s.rank << " | " << s.name << " | " << s.kind << " | " << s.status << " | " << g(s.step) << " | "
       << g(s.snr) << " | " << g(s.nonlinearity) << " | " << g(s.parameter)
       << (s.at_bound ? " (bound)" : "") << " | " << g(s.parameter_sigma) << " | "
       << g(s.detectable) << " | "
       << g(s.delta_chi2) << " | " << g(s.lrt_p_value) << " | " << g(s.delta_bic) << " | "
       << g(s.cv_chi2) << " |\n";
  md << "\nBaseline CV chi2 " << g(r.before.cv_chi2) << ".\n\n";
  screen_section(md, r);
  if (!r.fit.empty()) {
    const auto beds_option = r.options.find("sensitivity_seeds");
    const std::string beds = beds_option == r.options.end() ? "1" : beds_option->second;
    md << "Fit iterations (real simulations, mean over the first " << beds
       << " bed(s); chi2 with the baseline's sigmas):\n\n| iteration | parameter | chi2 "
          "|\n|---|---|---|\n";
    for (const auto& f : r.fit)
      md << "| " << f.iteration << " | " << g(f.parameter) << " | " << g(f.chi2) << " |\n";
    md << "\n";
  }
  if (!r.runoff.empty()) {
    md << "Runoff (the closest contenders fitted with real simulations before the decision, "
          "their linearised fits being too close to trust; best simulated BIC first):\n\n"
          "| candidate | linearised BIC | fitted parameter | chi2 | BIC | iterations |\n"
          "|---|---|---|---|---|---|\n";
    for (const auto& f : r.runoff)
      md << "| " << f.name << " | " << g(f.linearised_bic) << " | " << g(f.parameter) << " | "
         << g(f.chi2) << " | " << g(f.bic) << " | " << f.iterations << " |\n";
    md << "\n";
  }
  md << "## Before: residuals and structure\n\n";
  structure(md, r.before);
  residual_table(md, r.before);
  if (r.after) {
    md << "\n## After: residuals and structure\n\n";
    structure(md, *r.after);
    residual_table(md, *r.after);
  }
  md << "\n## Model noise (replicate seeds)\n\n| output | dof | relative sd of one run "
        "|\n|---|---|---|\n";
  for (const auto& m : r.model_noise)
    md << "| " << output_name(m.output) << " | " << m.dof << " | " << g(m.relative_sd) << " |\n";
  if (!r.crn_noise_ratio.empty()) {
    md << "\nCommon-random-number noise ratio (0 = bed noise cancels in differences, 1 = none): ";
    bool first_crn = true;
    for (const auto& [o, v] : r.crn_noise_ratio) {
      md << (first_crn ? "" : ", ") << o << " " << g(v);
      first_crn = false;
    }
    md << ".\n";
    // One sensitivity bed with a large ratio: the fingerprints and the fit carry that bed's own
    // deviation from the mean response (docs/loop.md, fourth round: 12.7 fitted for 18 at mini).
    const auto beds_option = r.options.find("sensitivity_seeds");
    // The sequential design rotates its slot's beds over the points: one slot is every bed.
    const auto design_option = r.options.find("design");
    const bool rotated = design_option != r.options.end() && design_option->second == "sequential";
    const bool one_bed =
        !rotated && (beds_option == r.options.end() || beds_option->second == "1");
    double worst = 0;
    for (const auto& [o, v] : r.crn_noise_ratio) worst = std::max(worst, v);
    if (one_bed && worst > kCrnWarnRatio)
      md << "\n**Warning:** the sensitivities and the fit ran on ONE bed, and its response to "
            "the effects deviates from the mean bed's (noise ratio up to "
         << g(worst) << ", above " << g(kCrnWarnRatio)
         << "): the ranking and the fitted parameter carry that bed's deviation, which no "
            "reported sigma includes. Rerun with more sensitivity beds (the service's "
            "`loop.sensitivity_beds`, up to replicates + 1; docs/loop.md).\n";
  }
  if (r.confirmation) {
    const auto& c = *r.confirmation;
    md << "\n## Confirmation at the " << c.fidelity << " fidelity\n\n"
       << "| | baseline | fitted | drop | bar | the loop fidelity's bias (RMS sigma) | effect, "
          "loop fidelity | effect, " << c.fidelity << " |\n|---|---|---|---|---|---|---|---|\n"
       << "| chi2 | " << g(c.chi2_baseline) << " | " << g(c.chi2_fitted) << " | "
       << g(c.delta_chi2) << " | " << g(c.bar) << " | " << g(c.bias_rms) << " | "
       << g(c.effect_rms_loop) << " | " << g(c.effect_rms_confirm) << " |\n\n"
       << (c.confirmed ? "Confirmed: the fitted effects improve the fit at this fidelity by the "
                         "add rules' bar."
                       : "Not confirmed: at this fidelity the fitted effects do not improve the "
                         "fit by the add rules' bar, so the verdict claims nothing.")
       << "\n";
  }
  md << "\n## Simulations\n\n";
  for (const auto& [purpose, n] : r.simulations) md << "- " << purpose << ": " << n << "\n";
  if (r.simulations_by_fidelity.size() > 1) {
    md << "\nBy fidelity: ";
    bool first_f = true;
    for (const auto& [fidelity, n] : r.simulations_by_fidelity) {
      md << (first_f ? "" : ", ") << fidelity << " " << n;
      first_f = false;
    }
    md << ".\n";
  }
  md << "\n## Rules\n\n" << r.rules << "\n\nOptions: ";
  bool first = true;
  for (const auto& [k, v] : r.options) {
    md << (first ? "" : ", ") << k << " = " << v;
    first = false;
  }
  md << ".\n";
  for (std::size_t k = 0; k < r.further_stages.size(); ++k) {
    // Each later stage's own report, its headings one level down.
    std::string stage = to_markdown(r.further_stages[k]);
    std::string shifted;
    std::istringstream lines(stage);
    for (std::string line; std::getline(lines, line);)
      shifted += (line.rfind("#", 0) == 0 ? "#" + line : line) + "\n";
    md << "\n# Stage " << k + 2 << " (effect " << k + 2 << ", on top of the fitted ones)\n\n"
       << shifted.substr(shifted.find('\n') + 1);
  }
  return md.str();
}

}  // namespace furrow::loop
