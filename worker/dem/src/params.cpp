// describe(): one line per model parameter, for the run log and RunSummary notes.
#include "furrow/dem/params.h"

#include <sstream>

namespace furrow::dem {
namespace {

void linear(std::ostringstream& o, const char* k, const LinearContactParams& c) {
  o << k << ".model = linear (deformability method; kn = pi r^2 E*/L, ks = kn/kratio)\n"
    << k << ".effective_modulus_pa = " << c.effective_modulus_pa << "\n"
    << k << ".stiffness_ratio = " << c.stiffness_ratio << "\n"
    << k << ".friction = " << c.friction << "\n"
    << k << ".normal_damping_ratio = " << c.normal_damping_ratio << "\n"
    << k << ".shear_damping_ratio = " << c.shear_damping_ratio << "\n"
    << k << ".dashpot_mode = " << c.dashpot_mode << "\n"
    << k << ".adhesion_pa = " << c.adhesion_pa << "\n";
}

}  // namespace

std::string describe(const ModelParams& p) {
  std::ostringstream o;
  o.precision(9);
  linear(o, "ball_ball", p.ball_ball);
  linear(o, "ball_wall", p.ball_wall);
  o << "bond.model = linearpbond (Potyondy-Cundall; Mohr-Coulomb shear strength)\n"
    << "bond.effective_modulus_pa = " << p.bond.effective_modulus_pa << "\n"
    << "bond.stiffness_ratio = " << p.bond.stiffness_ratio << "\n"
    << "bond.radius_multiplier = " << p.bond.radius_multiplier << "\n"
    << "bond.tensile_strength_pa = " << p.bond.tensile_strength_pa << "\n"
    << "bond.cohesion_pa = " << p.bond.cohesion_pa << "\n"
    << "bond.friction_angle_deg = " << p.bond.friction_angle_deg << "\n"
    << "bond.moment_factor = " << p.bond.moment_factor << "\n"
    << "bond.dashpots_while_apart = " << (p.bond.dashpots_while_apart ? 1 : 0) << "\n"
    << "rolling.model = epsd type C (Ai et al. 2011; k_r = 2.25 kn mu_r^2 R_r^2)\n"
    << "rolling.coefficient = " << p.rolling.coefficient << "\n"
    << "rolling.damping_ratio = " << p.rolling.damping_ratio << "\n"
    << "local_damping = " << p.local_damping << "\n"
    << "gravity_m_s2 = (" << p.gravity.x << ", " << p.gravity.y << ", " << p.gravity.z << ")\n"
    << "timestep_safety = " << p.timestep_safety << "\n"
    << "fixed_timestep_s = " << p.fixed_timestep_s << " (0 = automatic)\n"
    << "skin_fraction = " << p.skin_fraction << "\n"
    << "rate_damping_per_m_s = " << p.rate_damping_per_m_s << "\n"
    << "sleep.enabled = " << (p.sleep.enabled ? "true" : "false") << "\n"
    << "sleep.speed_m_s = " << p.sleep.speed_m_s << " (0 = |g| sqrt(m / kn))\n"
    << "sleep.quiet_time_s = " << p.sleep.quiet_time_s << " (0 = two ball-ball contact periods)\n"
    << "sleep.force_fraction = " << p.sleep.force_fraction << " (of the ball's weight)\n"
    << "sleep.wake_on_force = " << (p.sleep.wake_on_force ? "true" : "false") << "\n"
    << "sleep.wake_force_fraction = " << p.sleep.wake_force_fraction
    << " (of the ball's weight; 0 = sqrt(stiffest spring / softest contact))\n"
    << "shear_frame_update = minimal rotation n_old->n_new, then twist 1/2 (w1+w2).n dt\n"
    << "wall_contact_point = p + (g/2) n\n";
  return o.str();
}

}  // namespace furrow::dem
