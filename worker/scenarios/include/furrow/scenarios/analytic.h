#pragma once
// Analytic passive-wedge blade forces (PHYSICS.md section 10): Hettiaratchi-Reece / McKyes
// planar wedge, with the Godwin-Spoor width correction for narrow tines. SI units, angles in
// degrees where the name says so. Independent of the DEM: the check on draft vs depth and rake.

#include <vector>

namespace furrow::scenarios {

struct WedgeSoil {
  double unit_weight_n_m3 = 15e3;       // gamma
  double cohesion_pa = 0;               // c
  double adhesion_pa = 0;               // c_a (soil-tool)
  double surcharge_pa = 0;              // q
  double friction_angle_deg = 35;       // phi (internal)
  double tool_friction_angle_deg = 20;  // delta (soil-tool)
  // g in gamma = rho g: the inertia term uses the mass density gamma / g, so a test at raised
  // gravity (centrifuge scaling, tests/scenarios/blade_test.cpp) keeps the right inertia.
  double gravity_m_s2 = 9.81;
};

struct WedgeTool {
  double rake_deg = 90;      // alpha, from horizontal, forward
  double depth_m = 0.05;     // d
  double width_m = 0.1;      // w
  double speed_m_s = 0;      // v, for the McKyes inertia term
  bool narrow_tine = false;  // Godwin-Spoor: effective widths for the side crescents
};

struct WedgeFactors {
  double beta_deg = 0;  // failure plane angle from horizontal (the one minimising P)
  double n_gamma = 0, n_c = 0, n_ca = 0, n_q = 0, n_acc = 0;
};

struct WedgeForces {
  WedgeFactors factors;
  double p_n = 0;         // force on the blade face, N
  double draft_n = 0;     // horizontal H = P sin(alpha + delta) + c_a d w cot(alpha)
  double vertical_n = 0;  // V = P cos(alpha + delta) - c_a d w (positive: soil pushes down)
  double surcharge_pa = 0;  // the q used (wedge_forces_with_heap sets it from the heap)
};

// Factors at a given beta.
WedgeFactors wedge_factors(double rake_deg, double beta_deg, double phi_deg, double delta_deg);
// Forces with beta chosen to minimise the full P (search 1..89 deg, 0.01 deg resolution
// refined by golden section).
WedgeForces wedge_forces(const WedgeSoil& soil, const WedgeTool& tool);

// The wedge under the soil heaped ahead of the tool: q = gamma x the mean surface rise over the
// failure wedge's surface length d (cot alpha + cot beta) from the tool's front, read from a
// measured profile `rise_m` in bins of `bin_m` (surface_rise_ahead, measure.h); soil.surcharge_pa
// is replaced. beta and q are iterated to a fixed point (beta to 1e-7 deg).
WedgeForces wedge_forces_with_heap(WedgeSoil soil, const WedgeTool& tool,
                                   const std::vector<double>& rise_m, double bin_m);

}  // namespace furrow::scenarios
