// The validation section of a finished validation study's analysis (docs/service.md
// "Validation studies"): every dataset row's measured outputs against the run that simulated
// that row, and the error per output. Conventions (the same as the loop's report):
//   residual = measured - simulated; sigma = sqrt(u_measured^2 + se_simulated^2);
//   normalised = residual / sigma; relative_error = (simulated - measured) / |measured|;
//   per output: RMSE = sqrt(mean residual^2), MARE = mean |residual| / |measured| (rows with
//   measured != 0), chi2 = sum normalised^2 with dof = n (nothing is fitted).
// u_measured is the row's standard error, else sd / sqrt(count), else sd (one observation), else
// the stated default relative uncertainty times |measured| (loop.default_relative_uncertainty
// when given, else 0.1); `uncertainty_source` says which.
#include <cmath>
#include <map>
#include <set>

#include "analysis.h"
#include "furrow/spec/expand.h"

namespace furrow::server {

using nlohmann::json;
namespace v1 = furrow::v1;

namespace {

struct Simulated {
  bool ok = false;
  double mean = 0, se = 0;
};

Simulated simulated(const v1::RunSummary& s, const std::string& output) {
  auto stat = [](const v1::Stat& st, bool magnitude) {
    return Simulated{true, magnitude ? std::abs(st.mean()) : st.mean(), st.standard_error()};
  };
  if (output == "draft_n") return stat(s.draft_n(), false);
  if (output == "vertical_n") return stat(s.vertical_n(), true);  // the study reports magnitudes
  if (output == "lateral_n") return stat(s.lateral_n(), false);
  auto value = [](double v) { return Simulated{true, v, 0}; };
  if (output == "throw_total_m") return value(s.throw_total_m());
  if (output == "throw_left_m") return value(s.throw_left_m());
  if (output == "throw_right_m") return value(s.throw_right_m());
  if (output == "throw_height_m") return value(s.throw_height_m());
  if (output == "peak_torque_nm") return value(s.peak_torque_nm());
  return {};
}

}  // namespace

json validation_section(const v1::StudySpec& spec, const std::vector<v1::Run>& runs,
                        const v1::Dataset* dataset) {
  json out;
  out["dataset_id"] = spec.validation_dataset_id();
  out["fidelity"] = furrow::spec::fidelity_name(spec.fidelity());
  out["seed"] = spec.seed();
  const double default_rel = spec.loop().default_relative_uncertainty() > 0
                                 ? spec.loop().default_relative_uncertainty()
                                 : 0.1;
  out["default_relative_uncertainty"] = default_rel;
  if (dataset == nullptr) {
    out["status"] = "no_dataset";
    return out;
  }
  out["dataset"] = dataset->name();
  std::set<std::string> models;
  // expand() gives one run per dataset row, in row order (replicate seeds only for loops).
  std::map<int, const v1::Run*> by_row;
  for (const auto& r : runs) by_row[r.index()] = &r;
  json rows = json::array();
  struct Acc {
    int n = 0, n_rel = 0;
    double ss = 0, sum_rel = 0, chi2 = 0;
  };
  std::map<std::string, Acc> acc;
  for (int i = 0; i < dataset->rows_size(); ++i) {
    const auto& row = dataset->rows(i);
    const auto it = by_row.find(i);
    const v1::Run* run = it == by_row.end() ? nullptr : it->second;
    const bool ok = run != nullptr && run->state() == v1::RUN_STATE_SUCCEEDED;
    if (ok) models.insert(run->summary().model_version());
    for (const auto& m : row.measurements()) {
      json e = {{"row", i},
                {"tool", row.tool()},
                {"gang_angle_deg", row.point().gang_angle_deg()},
                {"tilt_angle_deg", row.point().tilt_angle_deg()},
                {"depth_m", row.point().depth_m()},
                {"speed_m_s", row.point().speed_m_s()},
                {"output", m.output()},
                {"measured", m.value()},
                {"run_id", run ? run->run_id() : ""}};
      double u = 0;
      std::string source;
      if (m.standard_error() > 0) {
        u = m.standard_error();
        source = "standard_error";
      } else if (m.sd() > 0 && m.count() > 0) {
        u = m.sd() / std::sqrt(static_cast<double>(m.count()));
        source = "sd/sqrt(count)";
      } else if (m.sd() > 0) {
        u = m.sd();
        source = "sd";
      } else {
        u = default_rel * std::abs(m.value());
        source = "default_relative";
      }
      e["uncertainty"] = u;
      e["uncertainty_source"] = source;
      const Simulated sim = ok ? simulated(run->summary(), m.output()) : Simulated{};
      if (!sim.ok) {
        e["simulated"] = nullptr;
        e["note"] = ok ? "the runs do not produce this output" : "the row's run did not succeed";
        rows.push_back(e);
        continue;
      }
      const double residual = m.value() - sim.mean;
      const double sigma = std::sqrt(u * u + sim.se * sim.se);
      e["simulated"] = sim.mean;
      e["simulated_se"] = sim.se;
      e["residual"] = residual;
      e["sigma"] = sigma;
      e["normalised_residual"] = sigma > 0 ? json(residual / sigma) : json(nullptr);
      e["relative_error"] =
          m.value() != 0 ? json((sim.mean - m.value()) / std::abs(m.value())) : json(nullptr);
      rows.push_back(e);
      Acc& a = acc[m.output()];
      ++a.n;
      a.ss += residual * residual;
      if (m.value() != 0) {
        ++a.n_rel;
        a.sum_rel += std::abs(residual) / std::abs(m.value());
      }
      if (sigma > 0) a.chi2 += (residual / sigma) * (residual / sigma);
    }
  }
  json outputs = json::array();
  for (const auto& [name, a] : acc) {
    outputs.push_back({{"output", name},
                       {"n", a.n},
                       {"rmse", std::sqrt(a.ss / a.n)},
                       {"mare", a.n_rel > 0 ? json(a.sum_rel / a.n_rel) : json(nullptr)},
                       {"chi2", a.chi2},
                       {"dof", a.n},
                       {"chi2_per_dof", a.chi2 / a.n}});
  }
  out["status"] = "done";
  out["model_versions"] = models;
  out["rows"] = rows;
  out["outputs"] = outputs;
  return out;
}

}  // namespace furrow::server
