#pragma once
// The one place where the public contract (proto RunSpec / RunSummary) meets the scenarios'
// plain C++ specs. Presets are expanded here, then explicit overrides applied, so a run's
// physics is fully determined by its RunSpec.
#include <string>

#include "furrow/scenarios/scenario.h"
#include "furrow/v1/results.pb.h"
#include "furrow/v1/spec.pb.h"

namespace furrow::worker {

// Throws std::invalid_argument naming the field for anything the scenarios cannot run.
scenarios::ScenarioSpec to_scenario(const v1::RunSpec& run);

v1::RunSummary to_summary(const scenarios::ScenarioResult& result,
                          const scenarios::ScenarioSpec& spec, std::uint64_t seed);

}  // namespace furrow::worker
