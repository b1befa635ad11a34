#pragma once
// The loop's simulations run by furrow's scenarios (a separate library, furrow_loop_scenarios,
// so furrow_loop itself stays free of the engine): SimRequest -> ScenarioSpec ->
// furrow::scenarios::run -> Outputs. The worker uses the same two mappings when the server sends
// the loop's runs through its queue.
#include <functional>

#include "furrow/loop/driver.h"
#include "furrow/scenarios/scenario.h"

namespace furrow::loop {

// The scenario for one request: tool ("disc", "hoe/<preset>", "blade", "vane"), soil preset
// (empty: sandy_loam for the disc, clay otherwise), the request's fidelity applied to the bed,
// bed seed, operating point and effects. Throws std::invalid_argument for an unknown tool,
// hoe preset, soil or fidelity (the message lists the valid names).
scenarios::ScenarioSpec scenario_spec_for(const SimRequest& request);

// The dataset's outputs from a scenario result: mean forces over the measuring window
// (vertical as a magnitude, as the study reports it), throw, throw height, vane peak torque.
Outputs outputs_from(const scenarios::ScenarioResult& result);

struct ScenarioSimulatorOptions {
  scenarios::RunOptions run;  // bed cache, threads
  // Optional: adjust each spec before it runs (e.g. a smaller bin for a quick test).
  std::function<void(const SimRequest&, scenarios::ScenarioSpec&)> customise;
};

Simulator make_scenario_simulator(ScenarioSimulatorOptions options = {});

}  // namespace furrow::loop
