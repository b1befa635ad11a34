#include "furrow/loop/scenario_simulator.h"

#include <cmath>
#include <stdexcept>

#include "furrow/scenarios/base.h"
#include "furrow/scenarios/hoe.h"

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
  scenarios::ScenarioBase base;  // fidelity, soil default and preset: base.h, as the service's
  const std::string& tool = r.point.tool;
  if (tool == "disc") {
    base.tool.kind = ToolKind::kDisc;
  } else if (tool.rfind("hoe/", 0) == 0) {
    base.tool.kind = ToolKind::kHoe;
    base.tool.hoe = scenarios::hoe_preset(tool.substr(4));
  } else if (tool == "blade") {
    base.tool.kind = ToolKind::kBlade;
  } else if (tool == "vane") {
    base.tool.kind = ToolKind::kVane;
  } else {
    throw std::invalid_argument("loop request " + std::to_string(r.id) + ": tool '" + tool +
                                "' unknown; valid: disc, hoe/<preset>, blade, vane");
  }
  base.fidelity = r.fidelity;
  base.soil_preset = r.point.soil;
  base.seed = r.seed;
  base.point.gang_angle_deg = r.point.gang_deg;
  base.point.tilt_angle_deg = r.point.tilt_deg;
  base.point.depth_m = r.point.depth_m;
  base.point.speed_m_s = r.point.speed_m_s;
  scenarios::ScenarioSpec s = scenarios::base_scenario(base);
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
