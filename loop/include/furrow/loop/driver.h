#pragma once
// Runs a loop locally: every batch through a function, in order. The scenarios-backed function
// (SimRequest -> ScenarioSpec -> furrow::scenarios::run -> Outputs) lives with the caller so this
// library stays free of the engine.
#include <functional>

#include "furrow/loop/planner.h"

namespace furrow::loop {

using Simulator = std::function<Outputs(const SimRequest&)>;

// Drives the planner to the end and returns its report. `on_batch` (optional) is told the stage
// and batch size before each batch runs.
LoopReport run_loop(
    LoopPlanner& planner, const Simulator& simulate,
    const std::function<void(const std::string& stage, std::size_t size)>& on_batch = {});

}  // namespace furrow::loop
