// The validation section of a finished validation study's analysis (docs/service.md
// "Validation studies"): every dataset row's measured outputs against the runs that simulated
// that row (one, or one per point of a row measured as a mean), and the error per output. Conventions (the same as the loop's report):
//   residual = measured - simulated; sigma = sqrt(u_measured^2 + se_simulated^2);
//   normalised = residual / sigma; relative_error = (simulated - measured) / |measured|;
//   per output: RMSE = sqrt(mean residual^2), MARE = mean |residual| / |measured| (rows with
//   measured != 0), chi2 = sum normalised^2 with dof = n (nothing is fitted).
// u_measured is the row's standard error, else sd / sqrt(count), else sd (one observation), else
// the stated default relative uncertainty times |measured| (loop.default_relative_uncertainty
// when given, else 0.1); `uncertainty_source` says which.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "analysis.h"
#include "furrow/spec/dataset.h"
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

// The standard uncertainty of a measurement (the file header's order of sources) and its source.
struct Uncertainty {
  double u = 0;
  std::string source;
};

Uncertainty measurement_uncertainty(const v1::Measurement& m, double default_rel) {
  if (m.standard_error() > 0) return {m.standard_error(), "standard_error"};
  if (m.sd() > 0 && m.count() > 0) {
    return {m.sd() / std::sqrt(static_cast<double>(m.count())), "sd/sqrt(count)"};
  }
  if (m.sd() > 0) return {m.sd(), "sd"};
  return {default_rel * std::abs(m.value()), "default_relative"};
}

// A row's simulated value (`ok`: all its runs succeeded). A mean row's: the mean of its points'
// runs, se = sqrt(sum se^2) / n.
Simulated row_simulated(const std::vector<const v1::Run*>& row_runs, const std::string& output,
                        bool ok) {
  Simulated sim{ok, 0, 0};
  for (const v1::Run* run : row_runs) {
    if (!sim.ok) break;
    const Simulated one = simulated(run->summary(), output);
    sim.ok = one.ok;
    sim.mean += one.mean / static_cast<double>(row_runs.size());
    sim.se += one.se * one.se;
  }
  sim.se = std::sqrt(sim.se) / static_cast<double>(std::max<std::size_t>(1, row_runs.size()));
  return sim;
}

// One output's errors over the rows, summed as the entries come.
struct OutputErrors {
  int n = 0, n_rel = 0;
  double ss = 0, sum_rel = 0, chi2 = 0;

  void add(double measured, double residual, double sigma) {
    ++n;
    ss += residual * residual;
    if (measured != 0) {
      ++n_rel;
      sum_rel += std::abs(residual) / std::abs(measured);
    }
    if (sigma > 0) chi2 += (residual / sigma) * (residual / sigma);
  }
};

// The runs that simulated each row of the dataset, by row index.
std::map<int, std::vector<const v1::Run*>> runs_by_row(const v1::Dataset& dataset,
                                                       const std::vector<v1::Run>& runs) {
  // expand() gives one run per point of every row, in the order of spec::dataset_runs (a mean
  // row's points one after another; replicate seeds only for loops).
  const auto run_rows = furrow::spec::dataset_runs(dataset);
  std::map<int, std::vector<const v1::Run*>> runs_of_row;
  for (const auto& r : runs) {
    if (r.index() >= 0 && r.index() < static_cast<int>(run_rows.size()))
      runs_of_row[run_rows[static_cast<std::size_t>(r.index())].row].push_back(&r);
  }
  return runs_of_row;
}

// A measurement's entry before the comparison: what was measured where, and the runs of it.
json measurement_entry(int i, const v1::DatasetRow& row, const v1::Measurement& m,
                       const std::vector<v1::OperatingPoint>& points,
                       const std::vector<const v1::Run*>& row_runs, const json& run_ids) {
  json e = {{"row", i}, {"row_id", row.row_id()}, {"tool", row.tool()},
            {"output", m.output()}, {"measured", m.value()}};
  if (row.mean_over_size() == 0) {
    e["gang_angle_deg"] = row.point().gang_angle_deg();
    e["tilt_angle_deg"] = row.point().tilt_angle_deg();
    e["depth_m"] = row.point().depth_m();
    e["speed_m_s"] = row.point().speed_m_s();
    e["run_id"] = row_runs.empty() ? "" : row_runs.front()->run_id();
  } else {  // the measurement is the mean over these points: so is the simulated value
    json over = json::array();
    for (const auto& p : points)
      over.push_back({{"gang_angle_deg", p.gang_angle_deg()},
                      {"tilt_angle_deg", p.tilt_angle_deg()},
                      {"depth_m", p.depth_m()},
                      {"speed_m_s", p.speed_m_s()}});
    e["mean_over"] = over;
    e["run_ids"] = run_ids;
  }
  return e;
}

// The entries of one row's measurements, appended to `rows`; their errors go to `errors`, and
// the model versions of the row's runs (when all succeeded) to `models`.
void validate_row(int i, const v1::DatasetRow& row, const std::vector<const v1::Run*>& row_runs,
                  double default_rel, json& rows, std::map<std::string, OutputErrors>& errors,
                  std::set<std::string>& models) {
  const auto points = furrow::spec::row_points(row);
  bool ok = row_runs.size() == points.size();
  json run_ids = json::array();
  for (const v1::Run* run : row_runs) {
    ok = ok && run->state() == v1::RUN_STATE_SUCCEEDED;
    run_ids.push_back(run->run_id());
  }
  if (ok)
    for (const v1::Run* run : row_runs) models.insert(run->summary().model_version());
  for (const auto& m : row.measurements()) {
    json e = measurement_entry(i, row, m, points, row_runs, run_ids);
    const Uncertainty unc = measurement_uncertainty(m, default_rel);
    const double u = unc.u;
    e["uncertainty"] = u;
    e["uncertainty_source"] = unc.source;
    const Simulated sim = row_simulated(row_runs, m.output(), ok);
    if (!sim.ok) {
      e["simulated"] = nullptr;
      e["note"] = ok ? "the runs do not produce this output" : "the row's runs did not all succeed";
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
    errors[m.output()].add(m.value(), residual, sigma);
  }
}

json output_errors(const std::map<std::string, OutputErrors>& errors) {
  json outputs = json::array();
  for (const auto& [name, a] : errors) {
    outputs.push_back({{"output", name},
                       {"n", a.n},
                       {"rmse", std::sqrt(a.ss / a.n)},
                       {"mare", a.n_rel > 0 ? json(a.sum_rel / a.n_rel) : json(nullptr)},
                       {"chi2", a.chi2},
                       {"dof", a.n},
                       {"chi2_per_dof", a.chi2 / a.n}});
  }
  return outputs;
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
  auto runs_of_row = runs_by_row(*dataset, runs);
  json rows = json::array();
  std::map<std::string, OutputErrors> errors;
  for (int i = 0; i < dataset->rows_size(); ++i) {
    validate_row(i, dataset->rows(i), runs_of_row[i], default_rel, rows, errors, models);
  }
  out["status"] = "done";
  out["model_versions"] = models;
  out["rows"] = rows;
  out["outputs"] = output_errors(errors);
  return out;
}

}  // namespace furrow::server
