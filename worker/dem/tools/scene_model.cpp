// The `model` section: every ModelParams field by its C++ name (params.h gives units).
#include "scene_parts.h"
#include "yaml_fields.h"

namespace furrow::dem::scene {

LinearContactParams parse_linear(const YAML::Node& node, const std::string& path,
                                 LinearContactParams p) {
  check_keys(node, path,
             {"effective_modulus_pa", "stiffness_ratio", "friction", "normal_damping_ratio",
              "shear_damping_ratio", "dashpot_mode", "adhesion_pa"});
  read(node, path, "effective_modulus_pa", p.effective_modulus_pa);
  read(node, path, "stiffness_ratio", p.stiffness_ratio);
  read(node, path, "friction", p.friction);
  read(node, path, "normal_damping_ratio", p.normal_damping_ratio);
  read(node, path, "shear_damping_ratio", p.shear_damping_ratio);
  read(node, path, "dashpot_mode", p.dashpot_mode);
  read(node, path, "adhesion_pa", p.adhesion_pa);
  return p;
}

namespace {

ParallelBondParams parse_bond(const YAML::Node& node, const std::string& path) {
  ParallelBondParams p;
  check_keys(node, path,
             {"effective_modulus_pa", "stiffness_ratio", "radius_multiplier", "tensile_strength_pa",
              "cohesion_pa", "friction_angle_deg", "moment_factor"});
  read(node, path, "effective_modulus_pa", p.effective_modulus_pa);
  read(node, path, "stiffness_ratio", p.stiffness_ratio);
  read(node, path, "radius_multiplier", p.radius_multiplier);
  read(node, path, "tensile_strength_pa", p.tensile_strength_pa);
  read(node, path, "cohesion_pa", p.cohesion_pa);
  read(node, path, "friction_angle_deg", p.friction_angle_deg);
  read(node, path, "moment_factor", p.moment_factor);
  return p;
}

RollingResistanceParams parse_rolling(const YAML::Node& node, const std::string& path) {
  RollingResistanceParams p;
  check_keys(node, path, {"coefficient", "damping_ratio"});
  read(node, path, "coefficient", p.coefficient);
  read(node, path, "damping_ratio", p.damping_ratio);
  return p;
}

}  // namespace

ModelParams parse_model(const YAML::Node& node, const std::string& path) {
  ModelParams p;
  if (!node) return p;
  check_keys(
      node, path,
      {"ball_ball", "bond", "rolling", "ball_wall", "local_damping", "gravity", "timestep_safety",
       "skin_fraction", "rate_damping_per_m_s", "fixed_timestep_s", "track_energy"});
  if (node["ball_ball"]) p.ball_ball = parse_linear(node["ball_ball"], path + ".ball_ball", {});
  if (node["ball_wall"]) p.ball_wall = parse_linear(node["ball_wall"], path + ".ball_wall", {});
  if (node["bond"]) p.bond = parse_bond(node["bond"], path + ".bond");
  if (node["rolling"]) p.rolling = parse_rolling(node["rolling"], path + ".rolling");
  read(node, path, "local_damping", p.local_damping);
  read(node, path, "gravity", p.gravity);
  read(node, path, "timestep_safety", p.timestep_safety);
  read(node, path, "skin_fraction", p.skin_fraction);
  read(node, path, "rate_damping_per_m_s", p.rate_damping_per_m_s);
  read(node, path, "fixed_timestep_s", p.fixed_timestep_s);
  read(node, path, "track_energy", p.track_energy);
  return p;
}

}  // namespace furrow::dem::scene
