#include "furrow/loop/driver.h"

namespace furrow::loop {

LoopReport run_loop(LoopPlanner& planner, const Simulator& simulate,
                    const std::function<void(const std::string&, std::size_t)>& on_batch) {
  while (!planner.done()) {
    const std::string stage = planner.stage();
    const auto batch = planner.next_batch();
    if (on_batch) on_batch(stage, batch.size());
    std::vector<SimResult> results;
    results.reserve(batch.size());
    for (const auto& request : batch) results.push_back({request.id, simulate(request)});
    planner.submit_results(results);
  }
  return planner.report();
}

}  // namespace furrow::loop
