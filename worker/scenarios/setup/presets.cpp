// Soil presets. Study values are quoted from shared/data/microproperties.csv; every other
// value is a choice where the study is silent, and soil_notes() says which and why.
#include "furrow/scenarios/presets.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace furrow::scenarios {
namespace {

// Choices shared by both soils (PHYSICS.md section 12 lists them as open points).
// Quartz grain density: with the ~0.4 porosity of a poured bed this gives ~1600 kg/m3, near
// the sandy loam's measured dry bulk density of 1560 kg/m3.
constexpr double kParticleDensity = 2650;
// kappa* and kappa-bar*: study silent; Table 2 prints equal bond kn and ks, i.e. 1.
constexpr double kStiffnessRatio = 1.0;
constexpr double kBondRadiusMultiplier = 1.0;  // lambda-bar: PFC default
constexpr double kMomentFactor = 1.0;          // beta-bar (pb_mcf): PFC default
constexpr double kBondFrictionAngle = 0.0;     // phi-bar: the study gives one "strength"
constexpr double kLocalDamping = 0.5;          // Tables 1 and 2
// furrow's own calibration of the clay's bond strength (Table 2 gives none): the vane at the
// preset's modulus reaches the field torque 2.14 N m with the bonds 9.2 times Table 1's 2e4 Pa
// (log-log interpolation between the sweep's factors 5 and 10; docs/reproduction/notes.md).
constexpr double kClayVaneBondFactor = 9.2;
// The study's own calibration done furrow's way (the vane in the study's order: the packing made
// and the vane inserted at Table 2's kn = 1e4 N/m, then the modulus assigned to every contact):
// the field torque 2.14 N m at E* = 1.6e7 Pa, the mean of three calibrations (test seeds 1 and 2,
// medium seed 1: 1.76e7, 1.28e7, 1.75e7 Pa; spread 17 %; docs/reproduction.md, "The study's
// order"). The study's own line gives 5.692e7 Pa: furrow's reading is 3.1 - 4.3x the study's
// per pascal.
constexpr double kClayStudyCalibratedModulus = 1.6e7;
// The bond radius multiplier (pb_rmul, which the study does not state) that brings the disc to the
// study's PFC tables: the loops at the test fidelity fitted 0.3 - 0.55 to them, and at the paper
// fidelity 0.7 gives the shared point's draft within 8 % of PFC's, its vertical force at the
// level of the study's gang and depth sweeps and the tilt study's falling trends
// (docs/reproduction.md, "Every force of the study's PFC disc tables").
constexpr double kPfcFitBondRadiusMultiplier = 0.7;
constexpr double kViscousDamping = 1.0;        // Tables 1 and 2: dp_nratio
constexpr int kDashpotMode = 0;                // PFC default (study silent)

dem::LinearContactParams linear(double modulus, double friction) {
  dem::LinearContactParams p;
  p.effective_modulus_pa = modulus;
  p.stiffness_ratio = kStiffnessRatio;
  p.friction = friction;
  p.normal_damping_ratio = kViscousDamping;
  p.shear_damping_ratio = 0.0;  // dp_sratio: PFC default 0; the study names one ratio
  p.dashpot_mode = kDashpotMode;
  return p;
}

dem::ParallelBondParams bond(double modulus, double strength) {
  dem::ParallelBondParams b;
  b.effective_modulus_pa = modulus;
  b.stiffness_ratio = kStiffnessRatio;
  b.radius_multiplier = kBondRadiusMultiplier;
  b.tensile_strength_pa = strength;
  b.cohesion_pa = strength;
  b.friction_angle_deg = kBondFrictionAngle;
  b.moment_factor = kMomentFactor;
  return b;
}

void check_diameter(double d) {
  if (!(d >= 1e-3 && d <= 0.05)) {
    throw std::invalid_argument("particle_diameter_m must be in [0.001, 0.05] m, got " +
                                std::to_string(d));
  }
}

}  // namespace

Soil sandy_loam(double particle_diameter_m) {
  check_diameter(particle_diameter_m);
  Soil s;
  s.name = "sandy_loam";
  s.particle_diameter_m = particle_diameter_m;
  s.particle_density_kg_m3 = kParticleDensity;
  s.model.ball_ball = linear(2.5e5, 0.5);  // Table 1: E = 2.5e5 Pa, mu = 0.5
  s.model.bond = bond(2.5e7, 2e4);         // Table 1: E-bar = 2.5e7 Pa, strength 2e4 Pa
  s.model.ball_wall = linear(2.5e5, 0.5);  // choice: walls take the particle E* and mu
  s.model.local_damping = kLocalDamping;
  return s;
}

Soil sandy_loam_pfc(double particle_diameter_m) {
  Soil s = sandy_loam(particle_diameter_m);
  s.name = "sandy_loam_pfc";
  s.model.bond.radius_multiplier = kPfcFitBondRadiusMultiplier;
  return s;
}

Soil clay(double particle_diameter_m, double effective_modulus_pa) {
  check_diameter(particle_diameter_m);
  if (!(effective_modulus_pa > 0 && effective_modulus_pa <= 1e10)) {
    throw std::invalid_argument("effective_modulus_pa must be in (0, 1e10] Pa, got " +
                                std::to_string(effective_modulus_pa));
  }
  Soil s;
  s.name = "clay";
  s.particle_diameter_m = particle_diameter_m;
  s.particle_density_kg_m3 = kParticleDensity;
  s.model.ball_ball = linear(effective_modulus_pa, 0.5);  // Table 2 mu, calibrated E*
  // Table 2 prints bond kn = ks = 2.5e9 "Pa": read as Pa/m at 5 mm spheres (L = 2R = 5 mm),
  // E-bar* = kn-bar L = 1.25e7 Pa, kept as a modulus so other particle sizes get the same soil.
  // Strength: Table 2 gives none. Choice: Table 1's 2e4 Pa; the field vane torque 2.14 N m
  // over the 33 x 50 mm vane (T = pi D^2 (H/2 + D/12) tau) means tau = 22.5 kPa, same order.
  s.model.bond = bond(2.5e9 * 0.005, 2e4);
  // Table 2's "normal stiffness 1e4" next to E* = 5.692e7 (kn = 2.2e5 N/m ball-ball): read as
  // the linear particle-WALL contact (the study says walls use the linear model). At 5 mm
  // (ball-wall kn = pi R E*) that is E*_wall = 1e4 / (pi 0.0025) = 1.27e6 Pa.
  s.model.ball_wall = linear(1e4 / (std::numbers::pi * 0.0025), 0.5);
  s.model.local_damping = kLocalDamping;
  return s;
}

Soil clay_vane_calibrated(double particle_diameter_m) {
  Soil s = clay(particle_diameter_m);
  s.name = "clay_vane_calibrated";
  s.model.bond.tensile_strength_pa *= kClayVaneBondFactor;
  s.model.bond.cohesion_pa *= kClayVaneBondFactor;
  return s;
}

Soil clay_study_calibrated(double particle_diameter_m) {
  Soil s = clay(particle_diameter_m, kClayStudyCalibratedModulus);
  s.name = "clay_study_calibrated";
  // The calibration assigns the modulus to every contact, the walls' too.
  s.model.ball_wall.effective_modulus_pa = kClayStudyCalibratedModulus;
  return s;
}

std::vector<std::string> soil_preset_names() {
  return {"sandy_loam", "sandy_loam_pfc", "clay", "clay_vane_calibrated", "clay_study_calibrated"};
}

std::string soil_preset_names_text() {
  std::string text;
  for (const std::string& n : soil_preset_names()) text += (text.empty() ? "" : ", ") + n;
  return text;
}

Soil soil_preset(const std::string& name, double particle_diameter_m) {
  if (name == "sandy_loam") return sandy_loam(particle_diameter_m);
  if (name == "sandy_loam_pfc") return sandy_loam_pfc(particle_diameter_m);
  if (name == "clay") return clay(particle_diameter_m);
  if (name == "clay_vane_calibrated") return clay_vane_calibrated(particle_diameter_m);
  if (name == "clay_study_calibrated") return clay_study_calibrated(particle_diameter_m);
  throw std::invalid_argument("soil preset '" + name +
                              "' unknown; valid names: " + soil_preset_names_text());
}

std::string soil_notes(const Soil& s) {
  std::ostringstream o;
  o.precision(6);
  const auto& m = s.model;
  o << "soil: " << s.name << "\n";
  o << "particle diameter: " << s.particle_diameter_m << " m (study: 5 mm)\n";
  o << "particle density: " << s.particle_density_kg_m3
    << " kg/m3 (choice, study silent: quartz grain density)\n";
  o << "size spread: " << s.size_spread << " (study: monodisperse)\n";
  o << "ball-ball E*: " << m.ball_ball.effective_modulus_pa << " Pa, kratio "
    << m.ball_ball.stiffness_ratio << " (kratio: choice, study silent), mu " << m.ball_ball.friction
    << "\n";
  o << "dashpots: dp_nratio " << m.ball_ball.normal_damping_ratio << ", dp_sratio "
    << m.ball_ball.shear_damping_ratio << ", dp_mode " << m.ball_ball.dashpot_mode
    << " (sratio and mode: PFC defaults, study silent)\n";
  o << "local damping alpha: " << m.local_damping << "\n";
  o << "bond E-bar*: " << m.bond.effective_modulus_pa << " Pa, kratio-bar "
    << m.bond.stiffness_ratio << ", pb_rmul " << m.bond.radius_multiplier << ", pb_mcf "
    << m.bond.moment_factor << ", pb_ten " << m.bond.tensile_strength_pa << " Pa, pb_coh "
    << m.bond.cohesion_pa << " Pa, pb_fa " << m.bond.friction_angle_deg
    << " deg (rmul, mcf, fa: PFC defaults, study silent)\n";
  o << "ball-wall E*: " << m.ball_wall.effective_modulus_pa << " Pa, mu " << m.ball_wall.friction
    << " (choice, study silent)\n";
  if (s.name == "clay" || s.name == "clay_vane_calibrated") {
    o << "clay: Table 2 kn = 1e4 read as the linear ball-wall stiffness at 5 mm (E*_wall = "
         "1.27e6 Pa); bond stiffness 2.5e9 read as Pa/m (E-bar* = 1.25e7 Pa); bond strength "
         "2e4 Pa borrowed from Table 1 (Table 2 gives none)\n";
  }
  if (s.name == "clay_vane_calibrated") {
    o << "clay_vane_calibrated: the clay with pb_ten and pb_coh x " << kClayVaneBondFactor
      << ", the factor at which furrow's vane gives the field torque 2.14 N m (test fidelity, "
         "seed 1, +-15 %; docs/reproduction/notes.md, bond-strength sweep)\n";
  }
  if (s.name == "clay_study_calibrated") {
    o << "clay_study_calibrated: the clay at E* = " << kClayStudyCalibratedModulus
      << " Pa on every contact (walls too), Table 1's bond strength 2e4 Pa: the field torque "
         "2.14 N m with the vane in the study's order (inserted at Table 2's kn = 1e4 N/m, then the "
         "modulus assigned; mean of three calibrations, spread 17 %; docs/reproduction.md)\n";
  }
  if (s.name == "sandy_loam" || s.name == "sandy_loam_pfc") {
    o << s.name << ": Table 1 'bond normal and shear strength 2e4 Pa' read as pb_ten = pb_coh, "
         "pb_fa 0\n";
  }
  if (s.name == "sandy_loam_pfc") {
    o << "sandy_loam_pfc: Table 1 with pb_rmul " << kPfcFitBondRadiusMultiplier
      << " (study silent), fitted to the study's PFC disc tables at the paper fidelity "
         "(docs/reproduction.md); sandy_loam keeps PFC's default 1\n";
  }
  return o.str();
}

}  // namespace furrow::scenarios
