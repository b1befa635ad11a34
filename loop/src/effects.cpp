#include "furrow/loop/effects.h"

#include <sstream>
#include <stdexcept>

namespace furrow::loop {

std::span<const EffectInfo> effect_registry() { return scenarios::effect_table(); }

std::string_view kind_name(CandidateKind kind) {
  return kind == CandidateKind::kUnstatedInput ? "unstated input" : "effect";
}

std::vector<std::string> default_candidates() {
  std::vector<std::string> names;
  for (const auto& e : effect_registry())
    if (e.kind == CandidateKind::kEffect) names.emplace_back(e.name);
  return names;
}

std::string effect_names_joined() {
  std::string names;
  for (const auto& e : effect_registry()) {
    if (!names.empty()) names += ", ";
    names += e.name;
  }
  return names;
}

const EffectInfo& find_effect(std::string_view name) {
  for (const auto& e : effect_registry()) {
    if (e.name == name) return e;
  }
  throw std::invalid_argument("unknown effect '" + std::string(name) +
                              "'; valid effects: " + effect_names_joined());
}

scenarios::Effects effects_with(const EffectInfo& effect, double value) {
  scenarios::Effects effects;
  effect.apply(effects, value);
  return effects;
}

std::string registry_markdown() {
  auto number = [](double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  };
  std::ostringstream md;
  md << "| name | Effects field | unit | neutral | range (loop) | accepted in a run spec | step | "
        "signature |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& e : effect_registry()) {
    md << "| `" << e.name << "`" << (e.kind == CandidateKind::kUnstatedInput ? " (unstated input)" : "")
       << " | `" << e.field << "`" << (e.is_switch ? " (+ a switch: negative = off)" : "") << " | "
       << e.unit << " | " << (e.is_switch ? std::string("off (imposed spin)") : number(e.neutral))
       << " | " << number(e.min) << " .. " << number(e.max) << " | " << number(e.accepted.lo)
       << " .. " << number(e.accepted.hi) << " | " << number(e.fd_step) << " | " << e.description
       << " |\n";
  }
  return md.str();
}

}  // namespace furrow::loop
