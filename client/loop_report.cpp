#include "loop_report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "html_escape.h"

namespace furrow::client {

using nlohmann::json;

namespace {

json parse(const std::string& text) {
  if (text.empty()) return json::object();
  try {
    return json::parse(text);
  } catch (const json::exception&) {
    return json::object();
  }
}

std::string num(const json& v) {
  if (!v.is_number()) return v.is_null() ? "-" : v.dump();
  std::ostringstream s;
  s << std::setprecision(4) << v.get<double>();
  return s.str();
}

std::string str(const json& v) { return v.is_string() ? v.get<std::string>() : num(v); }

std::string text_table(const std::vector<std::string>& head,
                       const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> w(head.size());
  for (size_t i = 0; i < head.size(); ++i) w[i] = head[i].size();
  for (const auto& r : rows)
    for (size_t i = 0; i < r.size() && i < w.size(); ++i) w[i] = std::max(w[i], r[i].size());
  std::ostringstream o;
  auto line = [&](const std::vector<std::string>& r) {
    for (size_t i = 0; i < head.size(); ++i) {
      const std::string cell = i < r.size() ? r[i] : "";
      o << cell << std::string(w[i] - cell.size() + (i + 1 < head.size() ? 2 : 0), ' ');
    }
    o << "\n";
  };
  line(head);
  for (const auto& r : rows) line(r);
  return o.str();
}

std::string html_table(const std::vector<std::string>& head,
                       const std::vector<std::vector<std::string>>& rows) {
  std::ostringstream o;
  o << "<table><tr>";
  for (const auto& h : head) o << "<th>" << esc(h) << "</th>";
  o << "</tr>";
  for (const auto& r : rows) {
    o << "<tr>";
    for (const auto& c : r) o << "<td>" << esc(c) << "</td>";
    o << "</tr>";
  }
  o << "</table>";
  return o.str();
}

std::vector<std::vector<std::string>> validation_rows(const json& v) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : v.value("rows", json::array())) {
    rows.push_back({str(r["row"]), str(r["tool"]), str(r["output"]), num(r["measured"]),
                    num(r["uncertainty"]) + " (" + str(r["uncertainty_source"]) + ")",
                    num(r["simulated"]) + " +- " + num(r.value("simulated_se", json())),
                    num(r.value("residual", json())), num(r.value("normalised_residual", json())),
                    num(r.value("relative_error", json()))});
  }
  return rows;
}
const std::vector<std::string> kValidationHead = {
    "row",      "tool",           "output",   "measured", "uncertainty (source)", "simulated +- se",
    "residual", "residual/sigma", "rel_error"};

std::vector<std::vector<std::string>> validation_outputs(const json& v) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& o : v.value("outputs", json::array())) {
    rows.push_back(
        {str(o["output"]), str(o["n"]), num(o["rmse"]), num(o["mare"]), num(o["chi2_per_dof"])});
  }
  return rows;
}
const std::vector<std::string> kOutputsHead = {"output", "n", "RMSE", "MARE", "chi2/dof"};

std::string validation_note(const json& v) {
  std::ostringstream o;
  o << "dataset " << str(v.value("dataset", json(""))) << " (" << str(v["dataset_id"])
    << "), fidelity " << str(v["fidelity"]) << ", seed " << str(v["seed"]) << ", model "
    << v.value("model_versions", json::array()).dump() << "; residual = measured - simulated, "
    << "rows without an uncertainty use the stated default relative uncertainty "
    << num(v["default_relative_uncertainty"]);
  return o.str();
}

// One scatter plot of normalised residual against a variable: before (and after) the loop
// added its effect, with the zero line; drawn like client/main.cpp's plots.
std::string residual_svg(const std::string& title, const std::string& variable, const json& before,
                         const json& after, const std::string& output) {
  struct Pt {
    double x, y;
  };
  auto collect = [&](const json& a) {
    std::vector<Pt> p;
    if (!a.is_object()) return p;
    for (const auto& o : a.value("observations", json::array())) {
      if (o["output"] != output) continue;
      p.push_back({o[variable].get<double>(), o["normalised"].get<double>()});
    }
    return p;
  };
  const auto b = collect(before), f = collect(after);
  if (b.empty()) return "";
  double x0 = INFINITY, x1 = -INFINITY, y0 = -1, y1 = 1;
  for (const auto* s : {&b, &f})
    for (const auto& p : *s) {
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
    }
  if (x1 == x0) return "";  // the data does not vary this variable
  const double pad = 0.08 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  constexpr double W = 420, H = 260, L = 55, R = 90, T = 28, B = 40;
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto py = [&](double y) { return H - B - (y - y0) / (y1 - y0) * (H - T - B); };
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='10'>";
  o << "<text x='" << W / 2 << "' y='16' text-anchor='middle' font-size='12'>" << esc(title)
    << "</text>";
  o << "<rect x='" << L << "' y='" << T << "' width='" << W - L - R << "' height='" << H - T - B
    << "' fill='none' stroke='#888'/>";
  for (int k = 0; k <= 4; ++k) {
    const double xv = x0 + (x1 - x0) * k / 4, yv = y0 + (y1 - y0) * k / 4;
    o << "<text x='" << px(xv) << "' y='" << H - B + 13 << "' text-anchor='middle'>" << num(xv)
      << "</text>";
    o << "<text x='" << L - 4 << "' y='" << py(yv) + 3 << "' text-anchor='end'>" << num(yv)
      << "</text>";
  }
  o << "<line x1='" << L << "' x2='" << W - R << "' y1='" << py(0) << "' y2='" << py(0)
    << "' stroke='#444' stroke-dasharray='4 3'/>";
  o << "<text x='" << (W - R + L) / 2 << "' y='" << H - 8 << "' text-anchor='middle'>"
    << esc(variable) << "</text>";
  o << "<text x='12' y='" << (H - B + T) / 2 << "' transform='rotate(-90 12 " << (H - B + T) / 2
    << ")' text-anchor='middle'>residual / sigma</text>";
  const char* colours[] = {"#d62728", "#1f77b4"};
  const char* names[] = {"before", "after"};
  int k = 0;
  for (const auto* s : {&b, &f}) {
    for (const auto& p : *s) {
      o << "<circle cx='" << px(p.x) << "' cy='" << py(p.y) << "' r='3.5' fill='" << colours[k]
        << "' fill-opacity='0.75'/>";
    }
    if (!s->empty()) {
      o << "<circle cx='" << W - R + 12 << "' cy='" << T + 10 + 16 * k << "' r='4' fill='"
        << colours[k] << "'/><text x='" << W - R + 20 << "' y='" << T + 14 + 16 * k << "'>"
        << names[k] << "</text>";
    }
    ++k;
  }
  o << "</svg>";
  return o.str();
}

}  // namespace

std::string loop_report_text(const std::string& analysis_json, bool as_json) {
  const json a = parse(analysis_json);
  if (!a.contains("loop")) throw std::runtime_error("the study is not a loop study");
  const json& l = a["loop"];
  const std::string status = l.value("status", "");
  if (status == "failed") {
    throw std::runtime_error("the loop study failed: " + l.value("reason", std::string("?")));
  }
  if (status != "done") {
    throw std::runtime_error("the loop study has no report yet (it is still running)");
  }
  if (as_json) return l["report"].dump(2) + "\n";
  return l.value("markdown", std::string());
}

std::string validation_text(const std::string& analysis_json) {
  const json a = parse(analysis_json);
  if (!a.contains("validation") || a["validation"].value("status", "") != "done") return "";
  const json& v = a["validation"];
  return "\nValidation: " + validation_note(v) + "\n" +
         text_table(kValidationHead, validation_rows(v)) + "\nError per output:\n" +
         text_table(kOutputsHead, validation_outputs(v));
}

std::string validation_html(const std::string& analysis_json) {
  const json a = parse(analysis_json);
  if (!a.contains("validation") || a["validation"].value("status", "") != "done") return "";
  const json& v = a["validation"];
  return "<h2>Validation against the dataset</h2><p>" + esc(validation_note(v)) + ".</p>" +
         html_table(kOutputsHead, validation_outputs(v)) + "<h3>Per row and output</h3>" +
         html_table(kValidationHead, validation_rows(v));
}

std::string loop_html(const std::string& analysis_json) {
  const json a = parse(analysis_json);
  if (!a.contains("loop")) return "";
  const json& l = a["loop"];
  std::ostringstream h;
  h << "<h2>Closing the loop</h2>";
  if (l.value("status", "") != "done") {
    h << "<p>Loop status: " << esc(l.value("status", std::string("?"))) << " "
      << esc(l.value("reason", std::string())) << "</p>";
    return h.str();
  }
  const json& r = l["report"];
  h << "<p>" << esc(r.value("summary", std::string())) << "</p>";
  if (l.contains("simulations_run"))  // docs/service.md, "Run reuse"
    h << "<p>Simulations run: " << l.value("simulations_run", 0)
      << ", reused from the store: " << l.value("reused_from_store", 0) << ".</p>";
  h << "<p>Verdict: <b>" << esc(str(r["verdict"]))
    << "</b>. Decision: " << esc(r.value("decision", std::string())) << "</p>";
  // The first stage's effect, then each further stage's (loop.max_effects > 1).
  std::vector<const json*> stages = {&r};
  for (const auto& s : r.value("further_stages", json::array())) stages.push_back(&s);
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const json& st = *stages[k];
    if (k > 0)
      h << "<p>Stage " << k + 1 << " (on top of the fitted effects): "
        << esc(st.value("decision", std::string())) << "</p>";
    if (!st.contains("fitted")) continue;
    const json& f = st["fitted"];
    h << "<p>Added effect <b>" << esc(str(st["added_effect"])) << "</b>: parameter "
      << num(f["parameter"]) << " &plusmn; " << num(f["sigma"]) << " (95 %: " << num(f["low95"])
      << " .. " << num(f["high95"]) << ")</p>";
  }
  // Error before and after, per output.
  std::vector<std::vector<std::string>> rows;
  const json after = r["after"];
  for (const auto& e : r["before"].value("errors", json::array())) {
    std::vector<std::string> row = {str(e["output"]),  str(e["n"]),    num(e["rmse"]),
                                    num(e["rmse_cv"]), num(e["mare"]), num(e["mare_cv"])};
    json ea;
    if (after.is_object()) {
      for (const auto& x : after.value("errors", json::array()))
        if (x["output"] == e["output"]) ea = x;
    }
    for (const char* k : {"rmse", "rmse_cv", "mare", "mare_cv"})
      row.push_back(ea.is_object() ? num(ea[k]) : "-");
    rows.push_back(row);
  }
  h << "<h3>Error before and after</h3>"
    << html_table(
           {"output", "n", "RMSE before", "RMSE before (CV)", "MARE before", "MARE before (CV)",
            "RMSE after", "RMSE after (CV)", "MARE after", "MARE after (CV)"},
           rows);
  rows.clear();
  for (const auto& s : r.value("ranking", json::array())) {
    rows.push_back({str(s["rank"]), str(s["effect"]), str(s["status"]),
                    num(s["parameter"]) + " +- " + num(s["parameter_sigma"]), num(s["delta_chi2"]),
                    num(s["lrt_p_value"]), num(s["delta_bic"]), num(s["cv_chi2"]), num(s["snr"]),
                    num(s["nonlinearity"])});
  }
  h << "<h3>Ranking of the candidate effects</h3>"
    << html_table({"rank", "effect", "status", "parameter +- sigma", "delta chi2", "LRT p",
                   "delta BIC", "CV chi2", "SNR", "nonlinearity"},
                  rows);
  h << "<h3>Residual against each operating variable</h3><div>";
  std::vector<std::string> outputs;
  for (const auto& e : r["before"].value("errors", json::array()))
    outputs.push_back(e["output"].get<std::string>());
  for (const auto& out : outputs) {
    for (const char* var : {"gang_deg", "tilt_deg", "depth_m", "speed_m_s"}) {
      h << residual_svg(out + " against " + var, var, r["before"], after, out);
    }
  }
  h << "</div>";
  return h.str();
}

}  // namespace furrow::client
