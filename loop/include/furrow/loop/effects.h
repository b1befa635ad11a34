#pragma once
// The registry of candidate effects the loop can add: the rows of the one effect table
// (furrow/scenarios/effects.h), each a model option with ONE parameter. Nothing reaches it
// through global state other than that read-only table.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "furrow/scenarios/effects.h"

namespace furrow::loop {

using scenarios::CandidateKind;
using scenarios::EffectInfo;
std::string_view kind_name(CandidateKind kind);  // "effect", "unstated input"

std::span<const EffectInfo> effect_registry();
// Throws std::invalid_argument naming the valid effects.
const EffectInfo& find_effect(std::string_view name);
std::string effect_names_joined();
// The candidates a loop tries when none are named: every entry of kind kEffect.
std::vector<std::string> default_candidates();

// The effects with one effect set to `value` (all others neutral).
scenarios::Effects effects_with(const EffectInfo& effect, double value);

// The registry as the Markdown table of docs/loop.md ("The effect registry"), one row a line.
std::string registry_markdown();

}  // namespace furrow::loop
