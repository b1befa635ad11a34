// LoopReport -> JSON (nlohmann_json stays a private dependency: callers get text).
#include <nlohmann/json.hpp>

#include "furrow/loop/report.h"

namespace furrow::loop {
namespace {

using nlohmann::json;

json opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json to_j(const Observation& o) {
  return {{"row", o.row},
          {"row_id", o.row_id},
          {"tool", o.tool},
          {"output", output_name(o.output)},
          {"gang_deg", o.gang_deg},
          {"tilt_deg", o.tilt_deg},
          {"depth_m", o.depth_m},
          {"speed_m_s", o.speed_m_s},
          {"measured", o.measured},
          {"sigma_measured", o.sigma_measured},
          {"sigma_defaulted", o.sigma_defaulted},
          {"model", o.model},
          {"sigma_model", o.sigma_model},
          {"sigma", o.sigma},
          {"residual", o.residual},
          {"normalised", o.normalised}};
}

json to_j(const Assessment& a) {
  json j;
  j["observations"] = json::array();
  for (const auto& o : a.observations) j["observations"].push_back(to_j(o));
  j["chi_square"] = {{"chi2", a.test.chi2},
                     {"dof", a.test.dof},
                     {"p_value", a.test.p_value},
                     {"alpha", a.test.alpha},
                     {"significant", a.test.significant}};
  j["rms_normalised"] = a.rms_normalised;
  j["cv_chi2"] = a.cv_chi2;
  json st;
  st["bias"] = json::array();
  for (const auto& b : a.structure.bias)
    st["bias"].push_back({{"output", output_name(b.output)},
                          {"n", b.n},
                          {"mean_residual", b.mean_residual},
                          {"mean_normalised", b.mean_normalised},
                          {"z", b.z}});
  st["trends"] = json::array();
  for (const auto& t : a.structure.trends)
    st["trends"].push_back({{"output", output_name(t.output)},
                            {"variable", t.variable},
                            {"n", t.n},
                            {"slope", t.slope},
                            {"slope_se", t.slope_se},
                            {"t", t.t}});
  st["tools"] = json::array();
  for (const auto& t : a.structure.tools)
    st["tools"].push_back({{"tool", t.tool},
                           {"output", output_name(t.output)},
                           {"n", t.n},
                           {"mean_normalised", t.mean_normalised},
                           {"z", t.z}});
  st["notable"] = a.structure.notable;
  j["structure"] = st;
  j["errors"] = json::array();
  for (const auto& e : a.errors)
    j["errors"].push_back({{"output", output_name(e.output)},
                           {"n", e.n},
                           {"rmse", e.rmse},
                           {"mare", e.mare},
                           {"rmse_cv", e.rmse_cv},
                           {"mare_cv", e.mare_cv}});
  return j;
}

json report_j(const LoopReport& r) {
  json j;
  j["dataset"] = r.dataset;
  j["fidelity"] = r.fidelity;
  j["options"] = r.options;
  j["rules"] = r.rules;
  j["model_noise"] = json::array();
  for (const auto& m : r.model_noise)
    j["model_noise"].push_back(
        {{"output", output_name(m.output)}, {"dof", m.dof}, {"relative_sd", m.relative_sd}});
  j["before"] = to_j(r.before);
  j["ranking"] = json::array();
  for (const auto& s : r.ranking)
    j["ranking"].push_back({{"rank", s.rank},
                            {"effect", s.name},
                            {"kind", s.kind},
                            {"status", s.status},
                            {"step", s.step},
                            {"snr", s.snr},
                            {"nonlinearity", s.nonlinearity},
                            {"parameter", s.parameter},
                            {"parameter_sigma", s.parameter_sigma},
                            {"detectable", s.detectable},
                            {"at_bound", s.at_bound},
                            {"chi2", s.chi2},
                            {"delta_chi2", s.delta_chi2},
                            {"parameters_charged", s.parameters_charged},
                            {"lrt_p_value", s.lrt_p_value},
                            {"bic", s.bic},
                            {"delta_bic", s.delta_bic},
                            {"cv_chi2", s.cv_chi2},
                            {"screen_size_ratio", opt(s.screen_size_ratio)},
                            {"screen_cosine", opt(s.screen_cosine)}});
  j["decision"] = r.decision;
  j["added_effect"] = r.added_effect ? json(*r.added_effect) : json(nullptr);
  if (r.fitted_parameter) {
    j["fitted"] = {{"parameter", *r.fitted_parameter},
                   {"sigma", *r.fitted_sigma},
                   {"low95", *r.fitted_low95},
                   {"high95", *r.fitted_high95}};
    if (r.simulated_parameter) {
      j["fitted"]["simulated_parameter"] = *r.simulated_parameter;
      j["fitted"]["per_bed"] = r.fitted_per_bed;
      j["fitted"]["sigma_data"] = *r.fitted_sigma_data;
      j["fitted"]["sigma_beds"] = *r.fitted_sigma_beds;
      j["fitted"]["dof"] = *r.fitted_dof;
      j["fitted"]["slope"] = r.fitted_slope;
    }
    if (r.profile)
      j["fitted"]["profile"] = {{"parameter", r.profile->parameter},
                                {"chi2", r.profile->chi2},
                                {"curvature", r.profile->curvature},
                                {"bounded_low", r.profile->bounded_low},
                                {"bounded_high", r.profile->bounded_high}};
  }
  j["fit_iterations"] = json::array();
  for (const auto& f : r.fit)
    j["fit_iterations"].push_back(
        {{"iteration", f.iteration}, {"parameter", f.parameter}, {"chi2", f.chi2}});
  j["runoff"] = json::array();
  for (const auto& f : r.runoff)
    j["runoff"].push_back({{"name", f.name},
                           {"linearised_bic", f.linearised_bic},
                           {"parameter", f.parameter},
                           {"chi2", f.chi2},
                           {"bic", f.bic},
                           {"iterations", f.iterations}});
  j["after"] = r.after ? to_j(*r.after) : json(nullptr);
  j["verdict"] = verdict_name(r.verdict);
  j["summary"] = r.summary;
  j["simulations"] = r.simulations;
  j["simulations_by_fidelity"] = r.simulations_by_fidelity;
  j["screen_fidelity"] = r.screen_fidelity.empty() ? json(nullptr) : json(r.screen_fidelity);
  j["fidelity_corrections"] = json::array();
  for (const auto& c : r.fidelity_corrections)
    j["fidelity_corrections"].push_back({{"tool", c.tool},
                                         {"output", output_name(c.output)},
                                         {"design_points", c.points},
                                         {"gain", c.gain},
                                         {"misfit", c.misfit}});
  j["crn_noise_ratio"] = r.crn_noise_ratio;
  if (r.confirmation) {
    const auto& c = *r.confirmation;
    j["confirmation"] = {{"fidelity", c.fidelity},
                         {"chi2_baseline", c.chi2_baseline},
                         {"chi2_fitted", c.chi2_fitted},
                         {"delta_chi2", c.delta_chi2},
                         {"bar", c.bar},
                         {"bias_rms_sigma", c.bias_rms},
                         {"effect_rms_sigma_loop", c.effect_rms_loop},
                         {"effect_rms_sigma_confirm", c.effect_rms_confirm},
                         {"confirmed", c.confirmed}};
  }
  j["further_stages"] = json::array();
  for (const auto& stage : r.further_stages) j["further_stages"].push_back(report_j(stage));
  return j;
}

}  // namespace

std::string to_json(const LoopReport& r, int indent) { return report_j(r).dump(indent); }

}  // namespace furrow::loop
