// `furrow report STUDY`: the self-contained HTML report (inline SVG plots and tables; the plots
// drawn with svg_plot.h, the disturbance pictures' kit).
#include "report_html.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "cli_text.h"
#include "furrow/spec/expand.h"
#include "html_escape.h"
#include "loop_report.h"
#include "pictures.h"
#include "svg_plot.h"

namespace furrow::client {

namespace v1 = furrow::v1;

namespace {

using svg::Series;

// "fidelity F, seed S, model M" of the runs a plot draws (each distinct value once).
std::string runs_caption(const std::vector<const v1::Run*>& runs) {
  std::set<std::string> fidelities, seeds, models;
  for (const v1::Run* r : runs) {
    fidelities.insert(r->summary().fidelity());
    seeds.insert(std::to_string(r->summary().seed()));
    models.insert(r->summary().model_version());
  }
  auto list = [](const std::set<std::string>& v) {
    std::string t;
    for (const auto& x : v) t += (t.empty() ? "" : ", ") + x;
    return t.empty() ? std::string("-") : t;
  };
  return "fidelity " + list(fidelities) + "; seed " + list(seeds) + "; model " + list(models);
}

// A run's value on a swept axis.
double axis_value(const v1::OperatingPoint& p, const std::string& axis) {
  if (axis == "gang_angle_deg") return p.gang_angle_deg();
  if (axis == "tilt_angle_deg") return p.tilt_angle_deg();
  if (axis == "depth_m") return p.depth_m();
  return p.speed_m_s();
}

// The first grid value of a swept axis ("gang_angle_deg", "tilt_angle_deg", "depth_m",
// "speed_m_s").
double grid_first(const v1::StudySpec& spec, const std::string& axis) {
  const auto& g = spec.grid();
  return axis == "gang_angle_deg"   ? g.gang_angle_deg(0)
         : axis == "tilt_angle_deg" ? g.tilt_angle_deg(0)
         : axis == "depth_m"        ? g.depth_m(0)
                                    : g.speed_m_s(0);
}

// Title, study line and the model versions that produced the numbers.
std::string report_heading(const std::string& study_id, const v1::GetResultsResponse& res) {
  const auto& spec = res.study().spec();
  std::ostringstream h;
  h << "<!DOCTYPE html><html><head><meta charset='utf-8'><title>furrow study " << esc(study_id)
    << "</"
       "title><style>body{font-family:sans-serif;max-width:1000px;margin:auto}table{border-"
       "collapse:collapse}"
       "td,th{border:1px solid #ccc;padding:2px 6px;font-size:12px}</style></head><body>";
  h << "<h1>" << esc(spec.name().empty() ? study_id : spec.name()) << "</h1>";
  h << "<p>Study " << esc(study_id) << ": " << esc(v1::StudyKind_Name(spec.kind())) << ", "
    << res.study().runs_total() << " runs";
  if (res.study().runs_reused() > 0)
    h << " (" << res.study().runs_reused()
      << " reused from the store: the results of identical earlier runs, not simulated again)";
  h << ", state " << state_name(res.study().state())
    << ", requested fidelity " << furrow::spec::fidelity_name(spec.fidelity()) << ", seed "
    << spec.seed() << ".</p>";
  std::set<std::string> models;
  for (const auto& r : res.runs()) {
    if (r.has_summary())
      models.insert(r.summary().model_version() + " (fidelity " + r.summary().fidelity() + ")");
  }
  h << "<p>Numbers produced by: ";
  for (const auto& m : models) h << esc(m) << "; ";
  h << "</p>";
  return h.str();
}

// Each force output against the first swept axis, one line per tool; empty without a sweep.
std::string sweep_plots(const v1::GetResultsResponse& res, const std::vector<std::string>& axes) {
  if (axes.empty()) return "";
  const auto& spec = res.study().spec();
  const std::string axis = axes.front();
  std::ostringstream h;
  const char* outputs[] = {"draft_n", "vertical_n", "lateral_n"};
  for (const char* out : outputs) {
    std::map<std::string, Series> by_tool;
    std::vector<const v1::Run*> drawn;
    for (const auto& r : res.runs()) {
      if (r.state() != v1::RUN_STATE_SUCCEEDED) continue;
      // Other axes at their first value: one line per tool.
      bool on_slice = true;
      for (size_t k = 1; k < axes.size(); ++k)
        on_slice = on_slice && axis_value(r.spec().point(), axes[k]) == grid_first(spec, axes[k]);
      if (!on_slice) continue;
      const auto& m = r.summary();
      const v1::Stat& st = std::string(out) == "draft_n"      ? m.draft_n()
                           : std::string(out) == "vertical_n" ? m.vertical_n()
                                                              : m.lateral_n();
      drawn.push_back(&r);
      auto& s = by_tool[furrow::spec::tool_name(r.spec().tool())];
      s.name = furrow::spec::tool_name(r.spec().tool());
      s.x.push_back(axis_value(r.spec().point(), axis));
      s.y.push_back(st.mean());
      s.err.push_back(st.standard_error());
    }
    std::vector<Series> series;
    for (auto& [n, s] : by_tool) series.push_back(s);
    h << svg::line_plot(svg::label_with_unit(out) + " against " + svg::label_with_unit(axis) +
                            " (mean +- standard error)",
                        svg::label_with_unit(axis), svg::label_with_unit(out), series, false,
                        runs_caption(drawn));
  }
  return h.str();
}

// A comparison study: mean draft per opener at the first run's point; empty for other kinds.
std::string comparison_bars(const v1::GetResultsResponse& res,
                            const std::vector<std::string>& axes) {
  if (res.study().spec().kind() != v1::STUDY_KIND_COMPARISON) return "";
  std::vector<std::pair<std::string, std::pair<double, double>>> bars;
  std::vector<const v1::Run*> drawn;
  for (const auto& r : res.runs()) {
    if (r.state() != v1::RUN_STATE_SUCCEEDED) continue;
    if (!axes.empty() &&
        r.spec().point().SerializeAsString() != res.runs(0).spec().point().SerializeAsString())
      continue;
    drawn.push_back(&r);
    bars.push_back({furrow::spec::tool_name(r.spec().tool()),
                    {r.summary().draft_n().mean(), r.summary().draft_n().standard_error()}});
  }
  return svg::bar_chart("Mean draft by opener (+- standard error)", svg::label_with_unit("draft_n"),
                        bars, runs_caption(drawn));
}

// The draft histories of the first eight succeeded runs (fetched from the server).
std::string history_plot(const Conn& c, const v1::GetResultsResponse& res) {
  std::vector<Series> hist;
  std::vector<const v1::Run*> drawn;
  for (const auto& r : res.runs()) {
    if (r.state() != v1::RUN_STATE_SUCCEEDED || hist.size() >= 8) continue;
    drawn.push_back(&r);
    const auto samples = fetch_history(c, r.run_id());
    Series s;
    s.name = r.spec().label();
    const size_t stride = std::max<size_t>(1, samples.size() / 400);  // keep the file small
    for (size_t i = 0; i < samples.size(); i += stride) {
      s.x.push_back(samples[i].time_s());
      s.y.push_back(samples[i].draft_n());
    }
    hist.push_back(std::move(s));
  }
  return svg::line_plot("Draft force histories (first runs)", svg::label_with_unit("time_s"),
                        svg::label_with_unit("draft_n"), hist, true, runs_caption(drawn));
}

// The furrow cross-section each run left behind (the first eight that have one); empty if none.
std::string profile_plot(const v1::GetResultsResponse& res) {
  std::vector<Series> profiles;
  std::vector<const v1::Run*> drawn;
  for (const auto& r : res.runs()) {
    const auto& m = r.summary();
    if (m.furrow_profile_x_m_size() == 0 || profiles.size() >= 8) continue;
    drawn.push_back(&r);
    Series s;
    s.name = r.spec().label();
    s.x.assign(m.furrow_profile_x_m().begin(), m.furrow_profile_x_m().end());
    s.y.assign(m.furrow_profile_z_m().begin(), m.furrow_profile_z_m().end());
    s.y.resize(s.x.size());
    profiles.push_back(std::move(s));
  }
  if (profiles.empty()) return "";
  return svg::line_plot("Furrow profiles at mid-bin (soil surface after the pass)",
                        "x, lateral (m)", "z, surface height (m)", profiles, true,
                        runs_caption(drawn));
}

// One table row per run: state, forces, and what produced them.
std::string runs_table(const v1::GetResultsResponse& res) {
  std::ostringstream h;
  h << "<h2>Runs</h2><table><tr><th>run</th><th>label</th><th>state</th><th>draft_n</"
       "th><th>vertical_n</th>"
       "<th>lateral_n</th><th>fidelity</th><th>seed</th><th>model</th></tr>";
  for (const auto& r : res.runs()) {
    const auto& m = r.summary();
    h << "<tr><td>" << esc(r.run_id()) << "</td><td>" << esc(r.spec().label()) << "</td><td>"
      << state_name(r.state())
      << (r.reused_from().empty() ? "" : " (reused from " + esc(r.reused_from()) + ")")
      << "</td><td>" << num(m.draft_n().mean()) << " &plusmn; "
      << num(m.draft_n().standard_error()) << "</td><td>" << num(m.vertical_n().mean())
      << "</td><td>" << num(m.lateral_n().mean()) << "</td><td>" << esc(m.fidelity()) << "</td><td>"
      << m.seed() << "</td><td>" << esc(m.model_version()) << "</td></tr>";
  }
  h << "</table>";
  return h.str();
}

}  // namespace

std::string run_pictures_html(const v1::GetResultsResponse& res) {
  std::ostringstream h;
  bool any = false;
  for (const auto& r : res.runs()) {
    if (r.state() != v1::RUN_STATE_SUCCEEDED) continue;
    if (!has_top_view(r) && !has_cross_section(r)) continue;
    if (!any) h << "<h2>Disturbance pictures per run</h2>";
    any = true;
    h << "<h3>" << esc(r.spec().label()) << "</h3><p>" << esc(provenance(r)) << "</p>";
    if (has_top_view(r)) h << top_view_svg(r);
    if (has_cross_section(r)) h << cross_section_svg(r);
    for (auto which : {Section::kAfter, Section::kRunning})
      if (has_section(r, which)) h << particle_section_svg(r, which);
  }
  return h.str();
}

void write_report(const Conn& c, const std::string& study_id, const std::string& path) {
  const auto res = fetch_results(c, study_id);
  const auto axes = furrow::spec::swept_axes(res.study().spec());
  std::ostringstream h;
  h << report_heading(study_id, res);
  h << sweep_plots(res, axes);
  h << comparison_bars(res, axes);
  h << history_plot(c, res);
  h << profile_plot(res);
  h << validation_html(res.study().analysis_json());
  h << loop_html(res.study().analysis_json());
  h << run_pictures_html(res);
  h << runs_table(res);
  h << "<h2>Analysis</h2><pre>" << esc(res.study().analysis_json()) << "</pre></body></html>\n";
  std::ofstream out(path);
  if (!out) throw Failure{"cannot write " + path};
  out << h.str();
}

}  // namespace furrow::client
