#pragma once
// What every front end sets alike before its own overrides, in one place: the service's RunSpec
// builder (spec/src/run_to_scenario.cpp), the loop's simulator (loop/scenario_simulator) and the
// probe (worker/scenarios/probe) all start from base_scenario, so a fidelity's bed, a preset's
// soil at that particle size and the soil a tool gets when none is named cannot drift between
// them. Plain C++ (no proto): the loop's libraries build without the contract.
#include <cstdint>
#include <string>

#include "furrow/scenarios/scenario.h"

namespace furrow::scenarios {

// The soil a run gets when it names none: its tool's study soil. The disc (and the blade's wedge
// check and a mesh tool) in the disc's soil bin (Table 1, "sandy_loam"); the hoes and the vane in
// the field clay the study calibrated with the vane (Table 2, "clay").
std::string default_soil_preset(ToolKind kind);

struct ScenarioBase {
  Tool tool;                       // kind and geometry (a hoe preset already expanded)
  std::string fidelity = "test";   // apply_fidelity's names
  std::string soil_preset;         // empty: default_soil_preset(tool.kind)
  double particle_diameter_m = 0;  // > 0 replaces the fidelity's particle size
  std::uint64_t seed = 1;          // the bed's
  OperatingPoint point;
};

// The scenario these give: the fidelity's bed for the tool, the preset soil at the bed's particle
// size, the seed and the point; every other field at ScenarioSpec's defaults. Throws
// std::invalid_argument naming the fidelity or preset it does not know.
ScenarioSpec base_scenario(const ScenarioBase& base);

}  // namespace furrow::scenarios
