// Conversions between the contract's dataset and the loop's (furrow/spec/dataset.h).
#include "furrow/spec/dataset.h"

#include <algorithm>

#include "furrow/loop/outputs.h"
#include "furrow/spec/validate.h"

namespace furrow::spec {

namespace v1 = furrow::v1;

std::vector<v1::OperatingPoint> row_points(const v1::DatasetRow& row) {
  if (row.mean_over_size() > 0) return {row.mean_over().begin(), row.mean_over().end()};
  return {row.point()};
}

std::vector<RowPoint> dataset_runs(const v1::Dataset& dataset) {
  std::vector<RowPoint> runs;
  for (int i = 0; i < dataset.rows_size(); ++i) {
    const int n = std::max(1, dataset.rows(i).mean_over_size());
    for (int k = 0; k < n; ++k) runs.push_back({i, k});
  }
  return runs;
}

v1::Soil run_soil(const v1::StudySpec& study, const v1::Dataset& dataset,
                  const std::string& row_soil) {
  if (study.has_soil()) return study.soil();
  v1::Soil soil = dataset.soil();
  if (!row_soil.empty()) soil.set_preset(row_soil);
  return soil;
}

std::string loop_tool_name(const std::string& t) {
  if (t == "disc" || t == "blade" || t == "vane" || t.rfind("hoe/", 0) == 0) return t;
  if (t.rfind("hoe:", 0) == 0) return "hoe/" + t.substr(4);
  return "hoe/" + t;
}

std::string contract_tool_name(const std::string& t) {
  return t.rfind("hoe/", 0) == 0 ? t.substr(4) : t;
}

namespace {

v1::OperatingPoint contract_point(const loop::PointSpec& p) {
  v1::OperatingPoint o;
  o.set_gang_angle_deg(p.gang_deg);
  o.set_tilt_angle_deg(p.tilt_deg);
  o.set_depth_m(p.depth_m);
  o.set_speed_m_s(p.speed_m_s);
  return o;
}

}  // namespace

v1::Dataset to_proto(const loop::Dataset& d) {
  v1::Dataset out;
  out.set_name(d.name);
  for (const auto& c : d.comments) out.add_comments(c);
  for (const auto& r : d.rows) {
    auto* row = out.add_rows();
    row->set_row_id(r.id);
    // The reader gives every point of a row the row's tool and soil.
    row->set_tool(contract_tool_name(r.points.front().tool));
    row->set_soil(r.points.front().soil);
    if (r.points.size() == 1) {
      *row->mutable_point() = contract_point(r.points.front());
    } else {
      for (const auto& p : r.points) *row->add_mean_over() = contract_point(p);
    }
    for (std::size_t o = 0; o < loop::kOutputCount; ++o) {
      const auto& m = r.measured[o];
      if (!m) continue;
      auto* pm = row->add_measurements();
      pm->set_output(std::string(loop::output_name(static_cast<loop::Output>(o))));
      pm->set_value(m->value);
      if (m->sd) pm->set_sd(*m->sd);
      if (m->standard_error) pm->set_standard_error(*m->standard_error);
      if (m->count) pm->set_count(*m->count);
      pm->set_note(m->note);
    }
  }
  return out;
}

v1::Dataset read_dataset_file(const std::string& path) {
  return to_proto(loop::read_dataset_file(path));
}

loop::Dataset to_loop(const v1::Dataset& d) {
  loop::Dataset out;
  out.name = d.name().empty() ? d.dataset_id() : d.name();
  if (!d.description().empty()) out.comments.push_back(d.description());
  for (const auto& c : d.comments()) out.comments.push_back(c);
  for (int i = 0; i < d.rows_size(); ++i) {
    const auto& row = d.rows(i);
    loop::DatasetRow r;
    r.id = row.row_id().empty() ? "row" + std::to_string(i) : row.row_id();
    r.line = i + 1;
    for (const auto& o : row_points(row)) {
      loop::PointSpec p;
      p.tool = loop_tool_name(row.tool());
      p.soil = row.soil().empty() ? d.soil().preset() : row.soil();
      p.gang_deg = o.gang_angle_deg();
      p.tilt_deg = o.tilt_angle_deg();
      p.depth_m = o.depth_m();
      p.speed_m_s = o.speed_m_s();
      r.points.push_back(p);
    }
    for (int j = 0; j < row.measurements_size(); ++j) {
      const auto& m = row.measurements(j);
      loop::Output o{};
      try {
        o = loop::output_from_name(m.output());
      } catch (const std::invalid_argument& e) {
        const std::string field = "dataset.rows[" + std::to_string(i) + "].measurements[" +
                                  std::to_string(j) + "].output";
        throw InvalidSpec(field, field + ": " + e.what());
      }
      loop::Measurement lm;
      lm.value = m.value();
      if (m.sd() > 0) lm.sd = m.sd();
      if (m.standard_error() > 0) lm.standard_error = m.standard_error();
      if (m.count() > 0) lm.count = m.count();
      lm.note = m.note();
      r.measured[static_cast<std::size_t>(o)] = lm;
    }
    out.rows.push_back(std::move(r));
  }
  return out;
}

}  // namespace furrow::spec
