// base_scenario (furrow/scenarios/base.h): the start every front end builds a scenario from.
#include "furrow/scenarios/base.h"

#include "furrow/scenarios/presets.h"

namespace furrow::scenarios {

std::string default_soil_preset(ToolKind kind) {
  switch (kind) {
    case ToolKind::kHoe:
    case ToolKind::kVane:
      return "clay";
    case ToolKind::kDisc:
    case ToolKind::kBlade:
    case ToolKind::kMesh:
      break;
  }
  return "sandy_loam";
}

ScenarioSpec base_scenario(const ScenarioBase& base) {
  ScenarioSpec spec;
  spec.tool = base.tool;
  spec.fidelity = base.fidelity;
  apply_fidelity(spec.fidelity, spec.tool.kind, spec.bed);
  const double diameter =
      base.particle_diameter_m > 0 ? base.particle_diameter_m : spec.bed.soil.particle_diameter_m;
  const std::string preset =
      base.soil_preset.empty() ? default_soil_preset(spec.tool.kind) : base.soil_preset;
  spec.bed.soil = soil_preset(preset, diameter);
  spec.bed.seed = base.seed;
  spec.point = base.point;
  return spec;
}

}  // namespace furrow::scenarios
