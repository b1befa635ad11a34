// Residuals, the chi-square test, residual structure and error metrics of one model state.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "furrow/loop/statistics.h"
#include "internal.h"

namespace furrow::loop::detail {
namespace {

// |z| or |t| above this is called notable in the structure summary (two-sided 1 %).
constexpr double kNotable = 2.58;

double row_mean(const DatasetRow& row, double PointSpec::*field) {
  double s = 0;
  for (const auto& p : row.points) s += p.*field;
  return s / static_cast<double>(row.points.size());
}

double variable(const Observation& o, const std::string& name) {
  if (name == "gang_deg") return o.gang_deg;
  if (name == "tilt_deg") return o.tilt_deg;
  if (name == "depth_m") return o.depth_m;
  return o.speed_m_s;
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

ResidualStructure structure_of(const std::vector<Observation>& obs) {
  ResidualStructure s;
  std::map<Output, std::vector<const Observation*>> by_output;
  for (const auto& o : obs) by_output[o.output].push_back(&o);
  std::set<std::string> tools;
  for (const auto& o : obs) tools.insert(o.tool);

  for (const auto& [output, list] : by_output) {
    OutputBias b;
    b.output = output;
    b.n = static_cast<int>(list.size());
    double sr = 0, sn = 0;
    for (const auto* o : list) {
      sr += o->residual;
      sn += o->normalised;
    }
    b.mean_residual = sr / b.n;
    b.mean_normalised = sn / b.n;
    b.z = sn / std::sqrt(static_cast<double>(b.n));
    s.bias.push_back(b);
    if (std::abs(b.z) > kNotable)
      s.notable.push_back(std::string(output_name(output)) + ": bias " + fmt(b.mean_residual) +
                          " (" + fmt(b.mean_normalised) + " sigma per point, z = " + fmt(b.z) +
                          ")");

    for (const std::string var : {"gang_deg", "tilt_deg", "depth_m", "speed_m_s"}) {
      std::vector<double> x, y;
      std::set<double> distinct;
      for (const auto* o : list) {
        x.push_back(variable(*o, var));
        y.push_back(o->normalised);
        distinct.insert(x.back());
      }
      if (distinct.size() < 3) continue;  // a slope from two values is just a difference
      const LineFit f = fit_line(x, y);
      if (!f.ok) continue;
      Trend t;
      t.output = output;
      t.variable = var;
      t.n = static_cast<int>(x.size());
      t.slope = f.slope;
      // Normalised residuals have unit variance if the model is right: that is the null the
      // t-value tests (the scatter-based error would call a perfect line infinitely significant).
      t.slope_se = f.slope_se_unit;
      t.t = f.slope / f.slope_se_unit;
      s.trends.push_back(t);
      if (std::abs(t.t) > kNotable)
        s.notable.push_back(std::string(output_name(output)) + ": residual trend against " + var +
                            " (" + fmt(t.slope) + " sigma per unit, t = " + fmt(t.t) + ")");
    }
    if (tools.size() > 1) {
      std::map<std::string, std::pair<int, double>> per_tool;
      for (const auto* o : list) {
        auto& [n, sum] = per_tool[o->tool];
        ++n;
        sum += o->normalised;
      }
      for (const auto& [tool, ns] : per_tool) {
        ToolBias tb;
        tb.tool = tool;
        tb.output = output;
        tb.n = ns.first;
        tb.mean_normalised = ns.second / ns.first;
        tb.z = ns.second / std::sqrt(static_cast<double>(ns.first));
        s.tools.push_back(tb);
        if (std::abs(tb.z) > kNotable)
          s.notable.push_back(std::string(output_name(output)) + ": tool " + tool + " off by " +
                              fmt(tb.mean_normalised) + " sigma per point (z = " + fmt(tb.z) + ")");
      }
    }
  }
  return s;
}

}  // namespace

ObservationSet build_observations(const Dataset& ds, double default_relative_uncertainty) {
  ObservationSet set;
  set.row_count = ds.rows.size();
  for (std::size_t r = 0; r < ds.rows.size(); ++r) {
    const auto& row = ds.rows[r];
    for (std::size_t k = 0; k < kOutputCount; ++k) {
      const auto& m = row.measured[k];
      if (!m) continue;
      const auto output = static_cast<Output>(k);
      double sigma = 0;
      bool defaulted = false;
      if (auto u = measurement_uncertainty(*m)) {
        sigma = *u;
      } else {
        sigma = default_relative_uncertainty * std::abs(m->value);
        defaulted = true;
      }
      if (!(sigma > 0))
        throw std::invalid_argument(
            "dataset " + ds.name + " row '" + row.id + "' (line " + std::to_string(row.line) +
            ") output " + std::string(output_name(output)) +
            ": measured value 0 with no uncertainty; give sd or se so the residual can be judged");
      set.keys.push_back({r, output});
      set.measured.push_back(m->value);
      set.sigma_measured.push_back(sigma);
      set.defaulted.push_back(defaulted);
      Observation o;
      o.row = r;
      o.row_id = row.id;
      o.tool = row.points.front().tool;
      o.output = output;
      o.gang_deg = row_mean(row, &PointSpec::gang_deg);
      o.tilt_deg = row_mean(row, &PointSpec::tilt_deg);
      o.depth_m = row_mean(row, &PointSpec::depth_m);
      o.speed_m_s = row_mean(row, &PointSpec::speed_m_s);
      o.measured = m->value;
      o.sigma_measured = sigma;
      o.sigma_defaulted = defaulted;
      set.templates.push_back(o);
    }
  }
  if (set.keys.empty()) throw std::invalid_argument("dataset " + ds.name + " has no measurements");
  return set;
}

NoiseEstimate estimate_noise(const ObservationSet& obs,
                             const std::vector<std::vector<double>>& per_seed) {
  const std::size_t n = obs.size();
  const std::size_t seeds = per_seed.size();
  if (seeds < 2) throw std::invalid_argument("model noise needs at least two seeds");
  NoiseEstimate e;
  e.mean.assign(n, 0);
  std::vector<double> var(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& v : per_seed) e.mean[i] += v[i];
    e.mean[i] /= static_cast<double>(seeds);
    for (const auto& v : per_seed) var[i] += (v[i] - e.mean[i]) * (v[i] - e.mean[i]);
    var[i] /= static_cast<double>(seeds - 1);
  }
  // Pooling, per output, in two groups (issue 20 item 2). A row whose mean is resolved (|mean| >
  // 3 sd of one run, a relative spread under 1/3) pools its relative variance var / mean^2 with
  // the other resolved rows (the mean over them: the efficient pool when the noise is relative);
  // a row near zero pools its ABSOLUTE variance with the other such rows of its output. Pooling
  // every row's var / mean^2 let a lateral force near zero at gang 0 make the pooled lateral
  // spread 0.98 and the sigma at gang 30 several times one run's scatter. Each row then combines
  // its own sample variance with its group's pool, by degrees of freedom, because 3 - 4 seeds
  // alone give a very rough variance.
  const double dof_one = static_cast<double>(seeds - 1);
  struct Pool {
    double dof_rel = 0, sum_rel = 0;  // resolved rows: sum dof, sum dof * var / mean^2
    double dof_abs = 0, sum_abs = 0;  // rows near zero: sum dof, sum dof * var
  };
  std::map<Output, Pool> pooled;
  std::vector<bool> resolved(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    Pool& pool = pooled[obs.keys[i].output];
    resolved[i] = e.mean[i] * e.mean[i] > 9 * var[i];
    if (resolved[i]) {
      pool.dof_rel += dof_one;
      pool.sum_rel += dof_one * var[i] / (e.mean[i] * e.mean[i]);
    } else {
      pool.dof_abs += dof_one;
      pool.sum_abs += dof_one * var[i];
    }
  }
  e.sd_single.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Pool& pool = pooled.at(obs.keys[i].output);
    double v = var[i];
    if (resolved[i]) {
      const double rel = pool.sum_rel / pool.dof_rel;
      v = (dof_one * var[i] + pool.dof_rel * rel * e.mean[i] * e.mean[i]) /
          (dof_one + pool.dof_rel);
    } else {
      v = (dof_one * var[i] + pool.sum_abs) / (dof_one + pool.dof_abs);
    }
    e.sd_single[i] = std::sqrt(v);
  }
  for (const auto& [output, p] : pooled) {
    ModelNoise m;
    m.output = output;
    m.dof = static_cast<int>(p.dof_rel + p.dof_abs);
    m.relative_sd = p.dof_rel > 0 ? std::sqrt(p.sum_rel / p.dof_rel) : 0;
    e.per_output.push_back(m);
  }
  return e;
}

Assessment assess(const ObservationSet& obs, std::span<const double> model,
                  std::span<const double> sigma_model, std::span<const double> cv_model,
                  int fitted_parameters, double alpha) {
  Assessment a;
  const std::size_t n = obs.size();
  double chi2 = 0, cv_chi2 = 0;
  std::map<Output, std::vector<std::size_t>> by_output;
  for (std::size_t i = 0; i < n; ++i) {
    Observation o = obs.templates[i];
    o.model = model[i];
    o.sigma_model = sigma_model[i];
    o.sigma = std::sqrt(o.sigma_measured * o.sigma_measured + o.sigma_model * o.sigma_model);
    o.residual = o.measured - o.model;
    o.normalised = o.residual / o.sigma;
    chi2 += o.normalised * o.normalised;
    const double cv = (o.measured - cv_model[i]) / o.sigma;
    cv_chi2 += cv * cv;
    by_output[o.output].push_back(i);
    a.observations.push_back(o);
  }
  a.test.chi2 = chi2;
  a.test.dof = std::max(1, static_cast<int>(n) - fitted_parameters);
  a.test.p_value = chi_square_sf(chi2, a.test.dof);
  a.test.alpha = alpha;
  a.test.significant = a.test.p_value < alpha;
  a.rms_normalised = std::sqrt(chi2 / static_cast<double>(n));
  a.cv_chi2 = cv_chi2;
  a.structure = structure_of(a.observations);
  for (const auto& [output, idx] : by_output) {
    OutputError e;
    e.output = output;
    e.n = static_cast<int>(idx.size());
    int nrel = 0;
    for (auto i : idx) {
      const double r = obs.measured[i] - model[i], rc = obs.measured[i] - cv_model[i];
      e.rmse += r * r;
      e.rmse_cv += rc * rc;
      if (obs.measured[i] != 0) {
        e.mare += std::abs(r / obs.measured[i]);
        e.mare_cv += std::abs(rc / obs.measured[i]);
        ++nrel;
      }
    }
    e.rmse = std::sqrt(e.rmse / e.n);
    e.rmse_cv = std::sqrt(e.rmse_cv / e.n);
    if (nrel > 0) {
      e.mare /= nrel;
      e.mare_cv /= nrel;
    }
    a.errors.push_back(e);
  }
  return a;
}

std::vector<double> loo_predictions(const ObservationSet& obs, std::span<const double> y0,
                                    std::span<const double> jacobian, std::span<const double> sigma,
                                    double lo, double hi, double& cv_chi2) {
  const std::size_t n = obs.size();
  std::vector<double> pred(n);
  for (std::size_t row = 0; row < obs.row_count; ++row) {
    std::vector<double> a, b;
    bool present = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (obs.keys[i].row == row) {
        present = true;
        continue;
      }
      a.push_back(jacobian[i] / sigma[i]);
      b.push_back((obs.measured[i] - y0[i]) / sigma[i]);
    }
    if (!present) continue;
    const LinearFit1 f = fit_one_parameter(a, b, lo, hi);
    for (std::size_t i = 0; i < n; ++i) {
      if (obs.keys[i].row != row) continue;
      pred[i] = y0[i] + jacobian[i] * f.delta;
      const double r = (obs.measured[i] - pred[i]) / sigma[i];
      cv_chi2 += r * r;
    }
  }
  return pred;
}

}  // namespace furrow::loop::detail
