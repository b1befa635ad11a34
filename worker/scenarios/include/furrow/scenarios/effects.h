#pragma once
// The model's candidate effects and unstated inputs, in ONE table: each row carries the proto
// enum's number and name (furrow.v1.Effect), the `Effects` member it sets, its unit, neutral
// value, the range a run spec may ask for, the loop's fit range and step, and its signature.
// Validation (spec/src/validate.cpp), the server's and the worker's proto conversions
// (server/loop_convert.cpp, worker/run_spec_convert.cpp), the loop's registry (loop/effects.h)
// and the registry table of docs/loop.md (checked by tests/loop/loop_dataset_test.cpp) all read
// it; a new effect is a new row here plus its physics in the scenarios. Header only and free of
// the engine and of protobuf, so the contract's validation uses it without either.
#include <array>
#include <optional>
#include <span>
#include <string_view>

#include "furrow/scenarios/ranges.h"

namespace furrow::scenarios {

// The loop's candidate effects (DESIGN.md); neutral values reproduce the baseline exactly.
struct Effects {
  double rolling_resistance = 0;    // mu_r
  double tool_friction_factor = 1;  // multiplies the particle-wall friction
  double tool_adhesion_pa = 0;
  bool free_rolling_disc = false;
  double bearing_torque_nm = 0;
  double strength_depth_gradient_per_m = 0;  // bond strength x (1 + g * depth below surface)
  double rate_damping_per_m_s = 0;
  // Not an effect but an input the study does not state (PFC's default pb_rmul is 1): multiplies
  // the soil's parallel-bond radius multiplier (lambda-bar) when the bonds are installed, on the
  // same packing, so the loop's finite differences keep their common bed.
  double bond_radius_factor = 1;
};

// What a row stands for. An effect is physics a sphere model lacks (PHYSICS.md s.11), fitted
// against measurements; an unstated input is a value the reference model used but did not state
// (the study's PFC model: docs/reproduction.md), fitted against that model's own results.
enum class CandidateKind { kEffect, kUnstatedInput };

struct EffectInfo {
  std::string_view name;         // registry name, e.g. "rolling_resistance"
  std::string_view field;        // the Effects member the parameter sets
  std::string_view unit;         // unit of the parameter ("1": dimensionless)
  std::string_view description;  // mechanism and expected residual signature (PHYSICS.md s.11)
  double neutral = 0;            // value that reproduces the baseline model exactly
  double min = 0, max = 0;       // the loop's plausible range; fits are clamped to it
  double fd_step = 0;            // finite-difference step (the linearity check uses 2 x step)
  // A switch effect changes the model structure when on (free-rolling disc instead of imposed
  // spin), so its neutral state is "off" rather than a parameter value: its sensitivities are
  // taken around the "on" state at `reference`, and the BIC charges it one extra parameter. In a
  // run spec a negative value means "off".
  bool is_switch = false;
  double reference = 0;
  CandidateKind kind = CandidateKind::kEffect;
  int proto_number = 0;            // furrow.v1.Effect
  std::string_view proto_name;     // its enum name (a test checks both against the .proto)
  ranges::Range accepted{0, 0};    // what a run spec may set (contains [min, max])
  double Effects::*member = nullptr;
  bool Effects::*switch_member = nullptr;  // switch effects: the flag "on" sets

  // Writes the parameter (for a switch effect: on with that parameter, or off when negative).
  constexpr void apply(Effects& e, double value) const {
    if (switch_member) {
      e.*switch_member = value >= 0;
      e.*member = value >= 0 ? value : 0;
    } else {
      e.*member = value;
    }
  }
  // The parameter this row holds in `e`, or nothing where it is neutral (off).
  constexpr std::optional<double> value_in(const Effects& e) const {
    if (switch_member) return e.*switch_member ? std::optional<double>(e.*member) : std::nullopt;
    return e.*member != neutral ? std::optional<double>(e.*member) : std::nullopt;
  }
};

// Ranges and steps: the loop's range is what the literature or the mechanism allows (PHYSICS.md
// s.3 and s.11); the step is large enough that 2 x step changes the outputs well above the
// replicate noise at the test fidelity and stays inside the range, so step 1 and step 2 both
// exist for the linearity check (the planner enlarges a step that proves too small). The accepted
// range of a run spec is wider where a user may want to go beyond what the loop searches.
inline constexpr std::array<EffectInfo, 7> kEffectTable{{
    {"rolling_resistance", "rolling_resistance", "1",
     "rolling resistance mu_r (particle-shape surrogate): draft and vertical force rise, growing "
     "with depth; throw shortens",
     0.0, 0.0, 0.3, 0.05, false, 0.0, CandidateKind::kEffect, 1, "EFFECT_ROLLING_RESISTANCE",
     {0, 0.5}, &Effects::rolling_resistance},
    {"tool_friction", "tool_friction_factor", "1",
     "factor on the particle-tool friction: error proportional to the normal load on the tool; "
     "vertical and lateral force most, worse at high gang angle and tilt",
     1.0, 0.2, 2.0, 0.25, false, 0.0, CandidateKind::kEffect, 2, "EFFECT_SOIL_TOOL_FRICTION",
     {0.2, 3}, &Effects::tool_friction_factor},
    {"tool_adhesion", "tool_adhesion_pa", "Pa",
     "soil-tool adhesion (stress times contact area): a depth-linear offset in draft", 0.0, 0.0,
     10000.0, 1500.0, false, 0.0, CandidateKind::kEffect, 3, "EFFECT_SOIL_TOOL_ADHESION",
     {0, 2e4}, &Effects::tool_adhesion_pa},
    {"free_rolling_disc", "bearing_torque_nm", "N m",
     "ground-driven disc on a bearing with friction torque instead of the imposed spin v/R: "
     "disc-only, draft and vertical bias growing with gang angle; neutral = imposed spin (off)",
     0.0, 0.0, 1.0, 0.2, true, 0.0, CandidateKind::kEffect, 4, "EFFECT_FREE_ROLLING_DISC",
     {0, 50}, &Effects::bearing_torque_nm, &Effects::free_rolling_disc},
    {"strength_depth_gradient", "strength_depth_gradient_per_m", "1/m",
     "bond strength x (1 + g x depth below surface): wrong draft-vs-depth slope while one depth "
     "can be matched",
     0.0, -5.0, 20.0, 4.0, false, 0.0, CandidateKind::kEffect, 5, "EFFECT_STRENGTH_DEPTH_GRADIENT",
     {-5, 50}, &Effects::strength_depth_gradient_per_m},
    {"rate_damping", "rate_damping_per_m_s", "s/m",
     "rate-dependent contact damping (viscous soil rate effect): wrong slope of draft and throw "
     "against speed",
     0.0, 0.0, 1.0, 0.2, false, 0.0, CandidateKind::kEffect, 6, "EFFECT_RATE_DAMPING", {0, 1},
     &Effects::rate_damping_per_m_s},
    // The study gives the bonds' modulus and strength but not their radius; PFC's default
    // multiplier is 1 (the preset's). The screen (docs/reproduction.md) moved the disc's forces
    // by -30 to -45 % between 1 and 0.5, so the step 0.15 is well above the test fidelity's chaos.
    {"bond_radius", "bond_radius_factor", "1",
     "factor on the parallel bond's radius (lambda-bar), an input the study does not state: the "
     "bonds' force strength and axial stiffness scale as its square, their moment strength as "
     "its cube; the disc's forces fall with it, most at the shallow edge-on cut (gang 0)",
     1.0, ranges::kBondRadiusFactor.lo, ranges::kBondRadiusFactor.hi, 0.15, false, 0.0,
     CandidateKind::kUnstatedInput, 7, "EFFECT_BOND_RADIUS_FACTOR", ranges::kBondRadiusFactor,
     &Effects::bond_radius_factor},
}};

inline std::span<const EffectInfo> effect_table() { return kEffectTable; }

// The row of a proto enum number, or nullptr (unset or unknown).
inline const EffectInfo* effect_by_proto_number(int number) {
  for (const auto& e : kEffectTable)
    if (e.proto_number == number) return &e;
  return nullptr;
}

}  // namespace furrow::scenarios
