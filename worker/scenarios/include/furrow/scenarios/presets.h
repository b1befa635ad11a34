#pragma once
// The study's soils as named presets (shared/data/microproperties.csv), mapped onto the
// engine's PFC-named parameters. Every value the study does not give is a named choice,
// listed by soil_notes() and copied into ScenarioResult::notes.
#include <string>
#include <vector>

#include "furrow/scenarios/scenario.h"

namespace furrow::scenarios {

// Table 1 (disc soil, sandy loam, Sadek and Chen 2015) at the given particle diameter.
Soil sandy_loam(double particle_diameter_m = 0.005);
// Table 2 (hoe soil, clay) with the calibrated particle effective modulus (default: the
// study's reported 5.692e7 Pa; vane calibration sweeps pass their own value).
Soil clay(double particle_diameter_m = 0.005, double effective_modulus_pa = 5.692e7);
// By name: "sandy_loam", "clay". Throws std::invalid_argument listing the valid names.
Soil soil_preset(const std::string& name, double particle_diameter_m = 0.005);
std::vector<std::string> soil_preset_names();

// The modelling choices behind a preset, one line each ("choice: value (why)").
std::string soil_notes(const Soil& soil);

}  // namespace furrow::scenarios
