#pragma once
// The registry of candidate effects the loop can add: a plain table (src/effects.cpp), one row
// per effect, each a model option with ONE parameter. Nothing reaches it through global state
// other than this read-only table.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "furrow/scenarios/scenario.h"

namespace furrow::loop {

struct EffectInfo {
  std::string_view name;         // registry name, e.g. "rolling_resistance"
  std::string_view field;        // the scenarios::Effects field the parameter sets
  std::string_view unit;         // unit of the parameter
  std::string_view description;  // mechanism and expected residual signature (PHYSICS.md s.11)
  double neutral = 0;            // value that reproduces the baseline model exactly
  double min = 0, max = 0;       // plausible range; fits are clamped to it
  double fd_step = 0;            // finite-difference step (the linearity check uses 2 x step)
  // A switch effect changes the model structure when on (free-rolling disc instead of imposed
  // spin), so its neutral state is "off" rather than a parameter value: its sensitivities are
  // taken around the "on" state at `reference`, and the BIC charges it one extra parameter.
  bool is_switch = false;
  double reference = 0;
  // Writes the parameter (and for a switch effect, the switch) into the effects.
  void (*apply)(scenarios::Effects& effects, double value) = nullptr;
};

std::span<const EffectInfo> effect_registry();
// Throws std::invalid_argument naming the valid effects.
const EffectInfo& find_effect(std::string_view name);
std::string effect_names_joined();

// The effects with one effect set to `value` (all others neutral).
scenarios::Effects effects_with(const EffectInfo& effect, double value);

}  // namespace furrow::loop
