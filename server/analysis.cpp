#include "analysis.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

#include "furrow/spec/expand.h"

namespace furrow::server {

using nlohmann::json;

PolyFit fit_polynomial(const std::vector<double>& x, const std::vector<double>& y, int degree) {
  PolyFit f;
  const int m = degree + 1;
  const int n = static_cast<int>(x.size());
  if (n < m + 1) return f;  // need at least one residual degree of freedom
  // Normal equations A c = b, solved by Gaussian elimination with partial pivoting; x is
  // centred and scaled first so the quadratic's matrix stays well conditioned.
  double mx = 0;
  for (double v : x) mx += v;
  mx /= n;
  double sx = 0;
  for (double v : x) sx = std::max(sx, std::abs(v - mx));
  if (sx == 0) return f;
  std::array<std::array<double, 4>, 3> a{};
  for (int i = 0; i < n; ++i) {
    const double t = (x[static_cast<size_t>(i)] - mx) / sx;
    double p[3] = {1, t, t * t};
    for (int r = 0; r < m; ++r) {
      for (int c = 0; c < m; ++c) a[r][c] += p[r] * p[c];
      a[r][3] += p[r] * y[static_cast<size_t>(i)];
    }
  }
  for (int c = 0; c < m; ++c) {
    int piv = c;
    for (int r = c + 1; r < m; ++r) {
      if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
    }
    std::swap(a[c], a[piv]);
    if (std::abs(a[c][c]) < 1e-300) return f;
    for (int r = 0; r < m; ++r) {
      if (r == c) continue;
      const double k = a[r][c] / a[c][c];
      for (int k2 = c; k2 < 4; ++k2) a[r][k2] -= k * a[c][k2];
    }
  }
  double u[3] = {0, 0, 0};  // coefficients in the scaled variable t
  for (int c = 0; c < m; ++c) u[c] = a[c][3] / a[c][c];
  // Back to x: t = (x - mx) / sx.
  const double s1 = u[1] / sx, s2 = u[2] / (sx * sx);
  f.coefficients = {u[0] - s1 * mx + s2 * mx * mx, s1 - 2 * s2 * mx};
  if (degree == 2) f.coefficients.push_back(s2);
  double ybar = 0;
  for (double v : y) ybar += v;
  ybar /= n;
  double ss_res = 0, ss_tot = 0;
  for (int i = 0; i < n; ++i) {
    const double xi = x[static_cast<size_t>(i)];
    double pred = f.coefficients[0] + f.coefficients[1] * xi;
    if (degree == 2) pred += f.coefficients[2] * xi * xi;
    ss_res += std::pow(y[static_cast<size_t>(i)] - pred, 2);
    ss_tot += std::pow(y[static_cast<size_t>(i)] - ybar, 2);
  }
  f.r2 = ss_tot > 0 ? 1 - ss_res / ss_tot : 1;
  f.residual_sd = std::sqrt(ss_res / (n - m));
  f.n = n;
  return f;
}

std::vector<std::pair<std::string, double>> summary_outputs(const furrow::v1::RunSummary& s) {
  std::vector<std::pair<std::string, double>> out = {{"draft_n", s.draft_n().mean()},
                                                     {"vertical_n", s.vertical_n().mean()},
                                                     {"lateral_n", s.lateral_n().mean()},
                                                     {"throw_total_m", s.throw_total_m()},
                                                     {"throw_height_m", s.throw_height_m()}};
  if (s.has_torque_nm()) out.push_back({"torque_nm", s.torque_nm().mean()});
  if (s.peak_torque_nm() != 0) out.push_back({"peak_torque_nm", s.peak_torque_nm()});
  return out;
}

namespace {

double axis_value(const furrow::v1::OperatingPoint& p, const std::string& axis) {
  if (axis == "gang_angle_deg") return p.gang_angle_deg();
  if (axis == "tilt_angle_deg") return p.tilt_angle_deg();
  if (axis == "depth_m") return p.depth_m();
  return p.speed_m_s();
}

json fit_json(const PolyFit& f) {
  if (f.coefficients.empty()) return nullptr;
  return {
      {"coefficients", f.coefficients}, {"r2", f.r2}, {"residual_sd", f.residual_sd}, {"n", f.n}};
}

// Per swept axis and output: fits against that axis within each slice where the other axes are
// fixed (one slice for a one-axis sweep).
json trends(const furrow::v1::StudySpec& spec, const std::vector<furrow::v1::Run>& runs) {
  json out = json::array();
  const auto axes = furrow::spec::swept_axes(spec);
  for (const auto& axis : axes) {
    std::map<std::vector<double>, std::vector<const furrow::v1::Run*>> slices;
    for (const auto& r : runs) {
      if (r.state() != furrow::v1::RUN_STATE_SUCCEEDED) continue;
      std::vector<double> key;
      for (const auto& other : axes) {
        if (other != axis) key.push_back(axis_value(r.spec().point(), other));
      }
      slices[key].push_back(&r);
    }
    for (const auto& [key, members] : slices) {
      json at = json::object();
      size_t k = 0;
      for (const auto& other : axes) {
        if (other != axis) at[other] = key[k++];
      }
      std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> series;
      for (const auto* r : members) {
        for (const auto& [name, value] : summary_outputs(r->summary())) {
          series[name].first.push_back(axis_value(r->spec().point(), axis));
          series[name].second.push_back(value);
        }
      }
      for (const auto& [name, xy] : series) {
        // An output the runs did not measure is all zeros (proto3 leaves it unset): no trend.
        if (std::all_of(xy.second.begin(), xy.second.end(), [](double v) { return v == 0; })) {
          continue;
        }
        out.push_back({{"axis", axis},
                       {"output", name},
                       {"at", at},
                       {"x", xy.first},
                       {"y", xy.second},
                       {"linear", fit_json(fit_polynomial(xy.first, xy.second, 1))},
                       {"quadratic", fit_json(fit_polynomial(xy.first, xy.second, 2))}});
      }
    }
  }
  return out;
}

// Tools ranked by mean draft (lowest first) at each operating point, with the other outputs.
json rankings(const std::vector<furrow::v1::Run>& runs) {
  std::map<std::string, std::vector<const furrow::v1::Run*>> by_point;
  for (const auto& r : runs) {
    if (r.state() != furrow::v1::RUN_STATE_SUCCEEDED) continue;
    const auto& p = r.spec().point();
    by_point[p.SerializeAsString()].push_back(&r);
  }
  json out = json::array();
  for (auto& [key, members] : by_point) {
    std::sort(members.begin(), members.end(), [](const auto* a, const auto* b) {
      return a->summary().draft_n().mean() < b->summary().draft_n().mean();
    });
    json ranked = json::array();
    int rank = 1;
    for (const auto* r : members) {
      json outputs = json::object();
      for (const auto& [name, value] : summary_outputs(r->summary())) outputs[name] = value;
      ranked.push_back({{"rank", rank++},
                        {"tool", furrow::spec::tool_name(r->spec().tool())},
                        {"run_id", r->run_id()},
                        {"draft_n_se", r->summary().draft_n().standard_error()},
                        {"outputs", outputs}});
    }
    const auto& p = members.front()->spec().point();
    out.push_back({{"point",
                    {{"gang_angle_deg", p.gang_angle_deg()},
                     {"tilt_angle_deg", p.tilt_angle_deg()},
                     {"depth_m", p.depth_m()},
                     {"speed_m_s", p.speed_m_s()}}},
                   {"by", "draft_n"},
                   {"ranking", ranked}});
  }
  return out;
}

// One calibration line: torque against the particle modulus, and the modulus at which it meets
// the target torque (interpolated, or extrapolated and flagged).
json calibration_line(const std::vector<double>& e, const std::vector<double>& t, double target) {
  json out = {{"x", e}, {"y", t}};
  const PolyFit line = fit_polynomial(e, t, 1);
  out["line"] = fit_json(line);
  if (!line.coefficients.empty() && line.coefficients[1] != 0) {
    const double m = (target - line.coefficients[0]) / line.coefficients[1];
    out["modulus_at_target_pa"] = m;
    out["extrapolated"] = e.empty() || m < *std::min_element(e.begin(), e.end()) ||
                          m > *std::max_element(e.begin(), e.end());
  }
  return out;
}

// Vane calibration: the line of the peak r x F torque, and, when every run stores it, the line of
// the study's own reading (the metric study_reading_peak_nm: per blade |resultant| x half its
// width; the reading the study calibrated on, docs/scenarios.md "Vane").
json calibration(const furrow::v1::StudySpec& spec, const std::vector<furrow::v1::Run>& runs) {
  std::vector<double> e, t, reading;
  for (const auto& r : runs) {
    if (r.state() != furrow::v1::RUN_STATE_SUCCEEDED) continue;
    e.push_back(r.spec().soil().effective_modulus_pa());
    t.push_back(r.summary().peak_torque_nm());
    for (const auto& m : r.summary().metrics())
      if (m.name() == "study_reading_peak_nm") reading.push_back(m.value());
  }
  const double target = spec.calibration().target_torque_nm();
  json out = calibration_line(e, t, target);
  out["target_torque_nm"] = target;
  if (!e.empty() && reading.size() == e.size())
    out["study_reading"] = calibration_line(e, reading, target);
  return out;
}

}  // namespace

std::string analyse(const furrow::v1::StudySpec& spec, const std::vector<furrow::v1::Run>& runs,
                    const furrow::v1::Dataset* dataset) {
  json a;
  a["kind"] = furrow::v1::StudyKind_Name(spec.kind());
  a["fidelity"] = furrow::spec::fidelity_name(spec.fidelity());
  a["seed"] = spec.seed();
  std::set<std::string> models;
  int ok = 0, failed = 0, reused = 0;
  for (const auto& r : runs) {
    if (r.state() == furrow::v1::RUN_STATE_SUCCEEDED) {
      ++ok;
      models.insert(r.summary().model_version());
    }
    if (r.state() == furrow::v1::RUN_STATE_FAILED) ++failed;
    if (!r.reused_from().empty()) ++reused;  // completed from the store, not simulated
  }
  a["model_versions"] = models;
  a["runs_succeeded"] = ok;
  a["runs_failed"] = failed;
  a["runs_reused"] = reused;
  switch (spec.kind()) {
    case furrow::v1::STUDY_KIND_SWEEP:
      a["trends"] = trends(spec, runs);
      break;
    case furrow::v1::STUDY_KIND_COMPARISON:
      a["rankings"] = rankings(runs);
      a["trends"] = trends(spec, runs);
      break;
    case furrow::v1::STUDY_KIND_CALIBRATION:
      a["calibration"] = calibration(spec, runs);
      break;
    case furrow::v1::STUDY_KIND_VALIDATION:
      a["validation"] = validation_section(spec, runs, dataset);
      break;
    case furrow::v1::STUDY_KIND_LOOP:
      // Replaced by the loop orchestration's section (report or failure) when the loop ends.
      a["loop"] = {{"status", "pending"}, {"dataset_id", spec.loop().dataset_id()}};
      break;
    default:
      break;
  }
  return a.dump();
}

}  // namespace furrow::server
