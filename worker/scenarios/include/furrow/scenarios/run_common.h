#pragma once
// Pieces shared by the scenario runners (internal to worker/scenarios).
#include <sstream>

#include "furrow/scenarios/bed.h"
#include "furrow/scenarios/scenario.h"

namespace furrow::scenarios {

// Fidelity, seed and the soil's model choices into the result's notes.
void begin_result(const ScenarioSpec& spec, ScenarioResult& res, std::ostringstream& notes);
// Bed from the cache or prepared now; fills bed_seconds, bed_hash, bed_from_cache; progress 0..0.1.
BedState prepare_bed_for(const ScenarioSpec& spec, ProgressSink& sink, const RunOptions& options,
                         ScenarioResult& res);
// The engine parameters of the tool run (soil model + effects + spec switches).
dem::ModelParams run_params(const ScenarioSpec& spec);
// Contact material of the tool wall (soil's ball-wall model with the tool effects).
dem::LinearContactParams tool_material(const ScenarioSpec& spec);

ScenarioResult run_travel(const ScenarioSpec& spec, ProgressSink& sink, const RunOptions& options);
ScenarioResult run_vane(const ScenarioSpec& spec, ProgressSink& sink, const RunOptions& options);

}  // namespace furrow::scenarios
