#pragma once
// The scenarios' results back into the public contract (RunSummary). The way in, RunSpec to
// ScenarioSpec, is furrow::spec::to_scenario (spec/include/furrow/spec/run_to_scenario.h).
#include <string>

#include "furrow/scenarios/scenario.h"
#include "furrow/v1/results.pb.h"
#include "furrow/v1/spec.pb.h"

namespace furrow::worker {

v1::RunSummary to_summary(const scenarios::ScenarioResult& result,
                          const scenarios::ScenarioSpec& spec, std::uint64_t seed);

}  // namespace furrow::worker
