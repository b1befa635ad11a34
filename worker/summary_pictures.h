#pragma once
// The disturbance pictures' data (top-view raster, before/after profiles, tool path, particle
// sections) from a
// ScenarioResult into the RunSummary (proto fields 200+, docs/measurements.md "Pictures").
#include "furrow/scenarios/scenario.h"
#include "furrow/v1/results.pb.h"

namespace furrow::worker {

void add_pictures(const scenarios::ScenarioResult& result, v1::RunSummary& summary);

}  // namespace furrow::worker
