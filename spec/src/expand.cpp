#include "furrow/spec/expand.h"

#include <sstream>

#include "furrow/scenarios/tool_kinds.h"
#include "furrow/spec/dataset.h"
#include "furrow/spec/run_to_scenario.h"
#include "furrow/spec/spec_version.h"

namespace furrow::spec {
namespace {

using furrow::v1::OperatingPoint;
using furrow::v1::RunSpec;
using furrow::v1::StudySpec;

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

RunSpec base_run(const StudySpec& s) {
  RunSpec r;
  r.set_spec_version(kSpecVersion);
  *r.mutable_soil() = s.soil();
  r.set_fidelity(s.fidelity());
  r.set_seed(s.seed());
  *r.mutable_model() = s.model();
  *r.mutable_measure() = s.measure();
  return r;
}

// The cartesian product of the grid's axes around its base, first axis slowest.
std::vector<std::pair<OperatingPoint, std::string>> grid_points(const StudySpec& s) {
  const auto& g = s.grid();
  auto axis = [](const google::protobuf::RepeatedField<double>& v, double base) {
    std::vector<std::pair<double, bool>> out;
    if (v.empty()) {
      out.push_back({base, false});
    } else {
      for (double x : v) out.push_back({x, true});
    }
    return out;
  };
  std::vector<std::pair<OperatingPoint, std::string>> points;
  for (auto [gang, gv] : axis(g.gang_angle_deg(), g.base().gang_angle_deg())) {
    for (auto [tilt, tv] : axis(g.tilt_angle_deg(), g.base().tilt_angle_deg())) {
      for (auto [depth, dv] : axis(g.depth_m(), g.base().depth_m())) {
        for (auto [speed, sv] : axis(g.speed_m_s(), g.base().speed_m_s())) {
          OperatingPoint p;
          p.set_gang_angle_deg(gang);
          p.set_tilt_angle_deg(tilt);
          p.set_depth_m(depth);
          p.set_speed_m_s(speed);
          std::string label;
          auto add = [&](bool on, const std::string& text) {
            if (!on) return;
            if (!label.empty()) label += " ";
            label += text;
          };
          add(gv, "gang=" + fmt(gang) + "deg");
          add(tv, "tilt=" + fmt(tilt) + "deg");
          add(dv, "depth=" + fmt(depth) + "m");
          add(sv, "speed=" + fmt(speed) + "m/s");
          points.push_back({p, label});
        }
      }
    }
  }
  return points;
}

}  // namespace

furrow::v1::Tool tool_for_row(const StudySpec& s, const std::string& name) {
  for (const auto& t : s.tools()) {
    if (tool_kind(t) == name) return t;
    if (t.has_hoe() && t.hoe().preset() == name) return t;
  }
  furrow::v1::Tool t;
  if (name == "disc") {
    t.mutable_disc();
  } else if (name == "vane") {
    t.mutable_vane();
  } else {
    t.mutable_hoe()->set_preset(name);
  }
  return t;
}

std::string tool_kind(const furrow::v1::Tool& t) {
  if (t.kind_case() == furrow::v1::Tool::KIND_NOT_SET) return "";
  return furrow::scenarios::tool_kind_name(scenario_tool_kind(t));
}

std::string tool_name(const furrow::v1::Tool& t) {
  if (t.has_hoe() && !t.hoe().preset().empty()) return "hoe:" + t.hoe().preset();
  if (t.has_mesh() && !t.mesh().name().empty()) return "mesh:" + t.mesh().name();
  return tool_kind(t);
}

std::string fidelity_name(furrow::v1::Fidelity f) {
  switch (f) {
    case furrow::v1::FIDELITY_MINI:
      return "mini";
    case furrow::v1::FIDELITY_TEST:
      return "test";
    case furrow::v1::FIDELITY_MEDIUM:
      return "medium";
    case furrow::v1::FIDELITY_PAPER:
      return "paper";
    default:
      return "coarse";  // FIDELITY_UNSPECIFIED is treated as coarse (spec.proto)
  }
}

std::vector<std::string> swept_axes(const StudySpec& s) {
  std::vector<std::string> axes;
  const auto& g = s.grid();
  if (!g.gang_angle_deg().empty()) axes.push_back("gang_angle_deg");
  if (!g.tilt_angle_deg().empty()) axes.push_back("tilt_angle_deg");
  if (!g.depth_m().empty()) axes.push_back("depth_m");
  if (!g.speed_m_s().empty()) axes.push_back("speed_m_s");
  return axes;
}

std::vector<RunSpec> expand(const StudySpec& s, const furrow::v1::Dataset* dataset) {
  std::vector<RunSpec> runs;
  switch (s.kind()) {
    case furrow::v1::STUDY_KIND_SWEEP:
    case furrow::v1::STUDY_KIND_COMPARISON: {
      const bool comparison = s.kind() == furrow::v1::STUDY_KIND_COMPARISON;
      for (const auto& tool : s.tools()) {
        for (const auto& [point, label] : grid_points(s)) {
          RunSpec r = base_run(s);
          *r.mutable_tool() = tool;
          *r.mutable_point() = point;
          std::string l = comparison ? "tool=" + tool_name(tool) : "";
          if (!label.empty()) l += (l.empty() ? "" : " ") + label;
          r.set_label(l.empty() ? "base" : l);
          runs.push_back(std::move(r));
        }
      }
      break;
    }
    case furrow::v1::STUDY_KIND_CALIBRATION:
      for (double modulus : s.calibration().effective_modulus_pa()) {
        RunSpec r = base_run(s);
        if (!s.tools().empty()) *r.mutable_tool() = s.tools(0);
        *r.mutable_point() = s.grid().base();
        r.mutable_soil()->set_effective_modulus_pa(modulus);
        r.set_label("E*=" + fmt(modulus) + "Pa");
        runs.push_back(std::move(r));
      }
      break;
    case furrow::v1::STUDY_KIND_VALIDATION:
    case furrow::v1::STUDY_KIND_LOOP: {
      if (dataset == nullptr) break;
      const bool loop = s.kind() == furrow::v1::STUDY_KIND_LOOP;
      const int replicates =
          loop && s.loop().replicate_seeds() > 0 ? s.loop().replicate_seeds() : 1;
      // One run per point of every row (a mean row has several: furrow/spec/dataset.h).
      for (const auto& [i, k] : dataset_runs(*dataset)) {
        const auto& row = dataset->rows(i);
        const bool mean = row.mean_over_size() > 0;
        for (int rep = 0; rep < replicates; ++rep) {
          RunSpec r = base_run(s);
          *r.mutable_soil() = run_soil(s, *dataset, row.soil());
          *r.mutable_tool() = tool_for_row(s, row.tool());
          *r.mutable_point() = mean ? row.mean_over(k) : row.point();
          r.set_seed(s.seed() + static_cast<std::uint64_t>(rep));
          std::string l = "row=" + std::to_string(i) + " tool=" + row.tool();
          if (mean) l += " point=" + std::to_string(k);
          if (replicates > 1) l += " seed=" + std::to_string(r.seed());
          r.set_label(l);
          runs.push_back(std::move(r));
        }
      }
      break;
    }
    default:
      break;
  }
  return runs;
}

}  // namespace furrow::spec
