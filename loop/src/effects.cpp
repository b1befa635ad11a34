#include "furrow/loop/effects.h"

#include <array>
#include <stdexcept>

#include "furrow/scenarios/ranges.h"

namespace furrow::loop {
namespace {

// Ranges and steps: the plausible range is what the literature or the mechanism allows
// (PHYSICS.md s.3 and s.11); the step is large enough that 2 x step changes the outputs well above
// the replicate noise at the test fidelity and stays inside the range, so step 1 and step 2 both
// exist for the linearity check. The planner enlarges a step that proves too small.
constexpr std::array<EffectInfo, 7> kEffects{{
    {"rolling_resistance", "rolling_resistance", "1",
     "rolling resistance mu_r (particle-shape surrogate): draft and vertical force rise, growing "
     "with depth; throw shortens",
     0.0, 0.0, 0.3, 0.05, false, 0.0,
     [](scenarios::Effects& e, double v) { e.rolling_resistance = v; }},
    {"tool_friction", "tool_friction_factor", "1",
     "factor on the particle-tool friction: error proportional to the normal load on the tool; "
     "vertical and lateral force most, worse at high gang angle and tilt",
     1.0, 0.2, 2.0, 0.25, false, 0.0,
     [](scenarios::Effects& e, double v) { e.tool_friction_factor = v; }},
    {"tool_adhesion", "tool_adhesion_pa", "Pa",
     "soil-tool adhesion (stress times contact area): a depth-linear offset in draft", 0.0, 0.0,
     10000.0, 1500.0, false, 0.0, [](scenarios::Effects& e, double v) { e.tool_adhesion_pa = v; }},
    {"free_rolling_disc", "bearing_torque_nm", "N m",
     "ground-driven disc on a bearing with friction torque instead of the imposed spin v/R: "
     "disc-only, draft and vertical bias growing with gang angle; neutral = imposed spin (off)",
     0.0, 0.0, 1.0, 0.2, true, 0.0,
     [](scenarios::Effects& e, double v) {
       e.free_rolling_disc = true;
       e.bearing_torque_nm = v;
     }},
    {"strength_depth_gradient", "strength_depth_gradient_per_m", "1/m",
     "bond strength x (1 + g x depth below surface): wrong draft-vs-depth slope while one depth "
     "can be matched",
     0.0, -5.0, 20.0, 4.0, false, 0.0,
     [](scenarios::Effects& e, double v) { e.strength_depth_gradient_per_m = v; }},
    {"rate_damping", "rate_damping_per_m_s", "s/m",
     "rate-dependent contact damping (viscous soil rate effect): wrong slope of draft and throw "
     "against speed",
     0.0, 0.0, 1.0, 0.2, false, 0.0,
     [](scenarios::Effects& e, double v) { e.rate_damping_per_m_s = v; }},
    // The study gives the bonds' modulus and strength but not their radius; PFC's default
    // multiplier is 1 (the preset's). The screen (docs/reproduction.md) moved the disc's forces
    // by -30 to -45 % between 1 and 0.5, so the step 0.15 is well above the test fidelity's chaos.
    // Below 0.3 a bond is thinner than a third of a grain and the bonded soil barely holds.
    {"bond_radius", "bond_radius_factor", "1",
     "factor on the parallel bond's radius (lambda-bar), an input the study does not state: the "
     "bonds' force strength and axial stiffness scale as its square, their moment strength as "
     "its cube; the disc's forces fall with it, most at the shallow edge-on cut (gang 0)",
     1.0, scenarios::ranges::kBondRadiusFactor.lo, scenarios::ranges::kBondRadiusFactor.hi, 0.15,
     false, 0.0,
     [](scenarios::Effects& e, double v) { e.bond_radius_factor = v; },
     CandidateKind::kUnstatedInput},
}};

}  // namespace

std::span<const EffectInfo> effect_registry() { return kEffects; }

std::string_view kind_name(CandidateKind kind) {
  return kind == CandidateKind::kUnstatedInput ? "unstated input" : "effect";
}

std::vector<std::string> default_candidates() {
  std::vector<std::string> names;
  for (const auto& e : kEffects)
    if (e.kind == CandidateKind::kEffect) names.emplace_back(e.name);
  return names;
}

std::string effect_names_joined() {
  std::string names;
  for (const auto& e : kEffects) {
    if (!names.empty()) names += ", ";
    names += e.name;
  }
  return names;
}

const EffectInfo& find_effect(std::string_view name) {
  for (const auto& e : kEffects) {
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

}  // namespace furrow::loop
