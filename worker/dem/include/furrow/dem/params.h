#pragma once
// Model parameters, SI units, named as in PFC so the study's microproperties mean the same
// thing here (docs/models.md gives every equation; PHYSICS.md sections 1-3).
#include <string>

#include "furrow/dem/vec3.h"

namespace furrow::dem {

// PFC "linear" model with the deformability method: kn = A E*/L, ks = kn / kappa*.
// Ball-ball: A = pi min(R1,R2)^2, L = R1 + R2. Ball-wall: A = pi R^2, L = R.
struct LinearContactParams {
  double effective_modulus_pa = 1e6;  // E*
  double stiffness_ratio = 1.0;       // kappa* = kn / ks
  double friction = 0.5;              // Coulomb mu
  double normal_damping_ratio = 0.0;  // beta_n, critical-damping ratio of the normal dashpot
  double shear_damping_ratio = 0.0;   // beta_s
  int dashpot_mode =
      0;  // PFC dp_mode 0..3 (1: no tensile normal total, 2: no shear dashpot while slipping)
  double adhesion_pa = 0.0;  // walls only: adhesive stress times contact area A (neutral 0)
};

// PFC "linearpbond" bond group (Potyondy & Cundall 2004). Bond modulus 0 disables bonding.
struct ParallelBondParams {
  double effective_modulus_pa = 0.0;  // E-bar*; kn-bar = E-bar*/L (Pa/m)
  double stiffness_ratio = 1.0;       // kappa-bar* = kn-bar / ks-bar
  double radius_multiplier = 1.0;     // lambda-bar: R-bar = lambda-bar min(R1, R2)
  double tensile_strength_pa = 0.0;   // sigma-bar_c
  double cohesion_pa = 0.0;           // c-bar
  double friction_angle_deg = 0.0;    // phi-bar
  double moment_factor = 1.0;         // beta-bar (pb_mcf)
  // Whether a bonded pair pulled apart (gap > 0) keeps its linear part's dashpots. PFC 5's
  // linearpbond contact is active while bonded at any gap, and its documentation does not say
  // whether the dashpot force is then computed; false (the default): no linear or dashpot force
  // while apart (docs/models.md, "What the conformance tests do not settle").
  bool dashpots_while_apart = false;
};

// Rolling resistance, Ai et al. (2011) type C (elastic-plastic spring-dashpot). Neutral: 0.
struct RollingResistanceParams {
  double coefficient = 0.0;    // mu_r (dimensionless); 0 switches the model off
  double damping_ratio = 0.3;  // eta_r
};

// Sleeping soil (docs/models.md, "Sleeping soil"): a ball that has stayed quiet (speed and spin
// times radius below speed_m_s) for quiet_time_s with its unbalanced force, averaged over that
// time, below force_fraction of its weight, with no moving contact partner and no moving
// wall within its skin, is no longer integrated, and its contacts and bonds with other sleeping
// balls are no longer recomputed (they cannot change: neither side moves). Contacts with awake
// balls act on both sides as usual, the sleeping side held fixed. A sleeping ball wakes when a
// contact partner moves or a moving wall comes within its skin. Off by default.
struct SleepParams {
  bool enabled = false;
  // 0 = derived at each neighbour build from the softest ball-ball contact (kn = pi r E*/2 of the
  // smallest ball, m of the heaviest): speed |g| sqrt(m / kn), the speed of a ball vibrating
  // with the amplitude of its own gravity overlap m |g| / kn; quiet time two periods of that
  // contact, 4 pi sqrt(m / kn) (10 mm grains at E* = 2.5e5 Pa: 8.3 mm/s, 10.6 ms).
  double speed_m_s = 0;
  double quiet_time_s = 0;
  // A sleeping ball holds its unbalanced force frozen: the loads it passes on (to a wall, to the
  // awake soil) are then off, on average over its last quiet time, by at most this fraction of
  // the sleeping balls' weight.
  double force_fraction = 0.01;
  // A sleeping ball also wakes when its unbalanced force (every contact, bond and wall on it, and
  // gravity) has moved by more than wake_force_fraction of its weight from what it was where the
  // ball fell asleep: an awake neighbour pressing on it, or pulling a bond, too slowly to count as
  // moving. 0 = derived at each neighbour build: sqrt(k / kn), k the stiffest spring between two
  // balls (the bond's kn-bar A-bar, or kn), kn the softest contact: the force amplitude, in
  // weights, that a neighbour vibrating at the sleep speed exerts through that spring (10 for the
  // study's sandy loam: E-bar* / E* = 100; 1 unbonded).
  bool wake_on_force = true;
  double wake_force_fraction = 0;
};

struct ModelParams {
  LinearContactParams ball_ball;
  ParallelBondParams bond;
  RollingResistanceParams rolling;
  LinearContactParams ball_wall;  // walls use the linear model (no bonds to walls)
  double local_damping = 0.0;     // PFC alpha, per degree of freedom
  Vec3 gravity{0, 0, -9.81};
  double timestep_safety = 0.5;  // fraction of the critical step (docs/models.md)
  double skin_fraction = 0.25;   // Verlet skin as a fraction of the smallest radius
  // Extra normal damping ratio added per m/s of the contact's normal approach speed: the
  // loop's "rate-dependent damping" effect (neutral 0).
  double rate_damping_per_m_s = 0.0;
  // Added by the engine (neutral defaults): a fixed timestep in s (0 = automatic, from the
  // stiffest springs), and whether per-step dissipation is accumulated for energy().
  double fixed_timestep_s = 0.0;
  bool track_energy = true;
  SleepParams sleep;
};

// One line per parameter, for the run log and RunSummary.notes.
std::string describe(const ModelParams& p);

}  // namespace furrow::dem
