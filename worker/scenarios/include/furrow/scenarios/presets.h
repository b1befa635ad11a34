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
// Table 1 with the bond radius multiplier the study does not state fitted to its PFC disc tables
// (0.7 where PFC's default is 1; presets.cpp says why): the sandy loam that gives the study's
// model's numbers at the study's grain size.
Soil sandy_loam_pfc(double particle_diameter_m = 0.005);
// Table 2 (hoe soil, clay) with the calibrated particle effective modulus (default: the
// study's reported 5.692e7 Pa; vane calibration sweeps pass their own value).
Soil clay(double particle_diameter_m = 0.005, double effective_modulus_pa = 5.692e7);
// The clay with its bonds' tensile strength and cohesion 9.2 times stronger (1.84e5 Pa): furrow's
// vane calibration of the strength Table 2 does not give (docs/reproduction/notes.md). The
// study calibrated the modulus with its bond strength fixed; in furrow the vane torque is set by
// the bonds, so furrow calibrates them at the study's modulus.
Soil clay_vane_calibrated(double particle_diameter_m = 0.005);
// The clay calibrated by the study's method with the vane in the study's order
// (VaneTool::insertion_modulus_pa): E* = 1.6e7 Pa on every contact, Table 1's bonds.
Soil clay_study_calibrated(double particle_diameter_m = 0.005);
// By name (soil_preset_names()). Throws std::invalid_argument listing the valid names.
Soil soil_preset(const std::string& name, double particle_diameter_m = 0.005);
std::vector<std::string> soil_preset_names();
// The same as one text for messages: "sandy_loam, clay, ...".
std::string soil_preset_names_text();

// The modelling choices behind a preset, one line each ("choice: value (why)").
std::string soil_notes(const Soil& soil);

}  // namespace furrow::scenarios
