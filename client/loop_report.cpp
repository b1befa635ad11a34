#include "loop_report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>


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

}  // namespace furrow::client
