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

// What a candidate stands for. An effect is physics a sphere model lacks (PHYSICS.md s.11), fitted
// against measurements; an unstated input is a value the reference model used but did not state
// (the study's PFC model: docs/reproduction.md), fitted against that model's own results. Reports
// say which; the loop's default candidates are the effects only.
enum class CandidateKind { kEffect, kUnstatedInput };
std::string_view kind_name(CandidateKind kind);  // "effect", "unstated input"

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
  CandidateKind kind = CandidateKind::kEffect;
};

std::span<const EffectInfo> effect_registry();
// Throws std::invalid_argument naming the valid effects.
const EffectInfo& find_effect(std::string_view name);
std::string effect_names_joined();
// The candidates a loop tries when none are named: every entry of kind kEffect.
std::vector<std::string> default_candidates();

// The effects with one effect set to `value` (all others neutral).
scenarios::Effects effects_with(const EffectInfo& effect, double value);

}  // namespace furrow::loop
