#pragma once
// The one builder from the public contract's RunSpec to the scenarios' plain C++ ScenarioSpec:
// presets expanded, then the explicit overrides applied, so a run's physics is fully determined
// by its RunSpec. The worker runs what it builds; the run spec's validation places the tool it
// builds in its bin at submit (validate.cpp), so the two cannot disagree about defaults.
#include "furrow/scenarios/scenario.h"
#include "furrow/v1/spec.pb.h"

namespace furrow::spec {

// Throws std::invalid_argument naming the field for anything the scenarios cannot run.
furrow::scenarios::ScenarioSpec to_scenario(const furrow::v1::RunSpec& run);

// The kind of the tool the oneof holds; throws std::invalid_argument when none is set.
furrow::scenarios::ToolKind scenario_tool_kind(const furrow::v1::Tool& tool);

}  // namespace furrow::spec
