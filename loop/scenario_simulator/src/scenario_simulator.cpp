#include "furrow/loop/scenario_simulator.h"

#include <cmath>
#include <stdexcept>

#include "furrow/scenarios/hoe.h"
#include "furrow/scenarios/presets.h"

namespace furrow::loop {
namespace {

struct NullSink : scenarios::ProgressSink {
  void progress(double) override {}
  void samples(std::span<const scenarios::HistorySample>) override {}
  bool cancelled() override { return false; }
};

}  // namespace

scenarios::ScenarioSpec scenario_spec_for(const SimRequest& r) {
  using scenarios::ToolKind;
  scenarios::ScenarioSpec s;
  const std::string& tool = r.point.tool;
  if (tool == "disc") {
    s.tool.kind = ToolKind::kDisc;
  } else if (tool.rfind("hoe/", 0) == 0) {
    s.tool.kind = ToolKind::kHoe;
    s.tool.hoe = scenarios::hoe_preset(tool.substr(4));
  } else if (tool == "blade") {
    s.tool.kind = ToolKind::kBlade;
  } else if (tool == "vane") {
    s.tool.kind = ToolKind::kVane;
  } else {
    throw std::invalid_argument("loop request " + std::to_string(r.id) + ": tool '" + tool +
                                "' unknown; valid: disc, hoe/<preset>, blade, vane");
  }
  const std::string soil = r.point.soil.empty()
                               ? (s.tool.kind == ToolKind::kDisc ? "sandy_loam" : "clay")
                               : r.point.soil;
  s.fidelity = r.fidelity;
  scenarios::apply_fidelity(s.fidelity, s.tool.kind, s.bed);
  s.bed.soil = scenarios::soil_preset(soil, s.bed.soil.particle_diameter_m);
  s.bed.seed = r.seed;
  s.point.gang_angle_deg = r.point.gang_deg;
  s.point.tilt_angle_deg = r.point.tilt_deg;
  s.point.depth_m = r.point.depth_m;
  s.point.speed_m_s = r.point.speed_m_s;
  s.effects = r.effects;
  return s;
}

Outputs outputs_from(const scenarios::ScenarioResult& res) {
  Outputs o;
  o[Output::kDraft] = res.draft_n.mean;
  o[Output::kVertical] = std::abs(res.vertical_n.mean);
  o[Output::kLateral] = res.lateral_n.mean;
  o[Output::kThrowTotal] = res.throw_total_m;
  o[Output::kThrowLeft] = res.throw_left_m;
  o[Output::kThrowRight] = res.throw_right_m;
  o[Output::kThrowHeight] = res.throw_height_m;
  o[Output::kPeakTorque] = res.peak_torque_nm;
  return o;
}

Simulator make_scenario_simulator(ScenarioSimulatorOptions options) {
  return [options = std::move(options)](const SimRequest& r) {
    scenarios::ScenarioSpec spec = scenario_spec_for(r);
    if (options.customise) options.customise(r, spec);
    NullSink sink;
    return outputs_from(scenarios::run(spec, sink, options.run));
  };
}

}  // namespace furrow::loop
