// RunSpec -> ScenarioSpec (furrow/spec/run_to_scenario.h).
#include "furrow/spec/run_to_scenario.h"

#include <stdexcept>
#include <string>

#include "furrow/scenarios/hoe.h"
#include "furrow/scenarios/base.h"
#include "furrow/scenarios/presets.h"
#include "furrow/scenarios/tool_kinds.h"
#include "furrow/scenarios/tools.h"
#include "furrow/spec/expand.h"

namespace furrow::spec {
namespace {

// Applies the fields a Soil message sets explicitly (proto3 `optional`) over a preset.
void apply_soil_overrides(const furrow::v1::Soil& s, furrow::scenarios::Soil& soil) {
  dem::ModelParams& m = soil.model;
  if (s.has_particle_density_kg_m3()) soil.particle_density_kg_m3 = s.particle_density_kg_m3();
  if (s.has_effective_modulus_pa()) m.ball_ball.effective_modulus_pa = s.effective_modulus_pa();
  if (s.has_stiffness_ratio()) m.ball_ball.stiffness_ratio = s.stiffness_ratio();
  if (s.has_friction()) m.ball_ball.friction = s.friction();
  if (s.has_bond_effective_modulus_pa())
    m.bond.effective_modulus_pa = s.bond_effective_modulus_pa();
  if (s.has_bond_stiffness_ratio()) m.bond.stiffness_ratio = s.bond_stiffness_ratio();
  if (s.has_bond_radius_multiplier()) m.bond.radius_multiplier = s.bond_radius_multiplier();
  if (s.has_bond_tensile_strength_pa()) m.bond.tensile_strength_pa = s.bond_tensile_strength_pa();
  if (s.has_bond_cohesion_pa()) m.bond.cohesion_pa = s.bond_cohesion_pa();
  if (s.has_bond_friction_angle_deg()) m.bond.friction_angle_deg = s.bond_friction_angle_deg();
  if (s.has_bond_moment_factor()) m.bond.moment_factor = s.bond_moment_factor();
  if (s.has_normal_damping_ratio()) {
    m.ball_ball.normal_damping_ratio = s.normal_damping_ratio();
    m.ball_wall.normal_damping_ratio = s.normal_damping_ratio();
  }
  if (s.has_shear_damping_ratio()) {
    m.ball_ball.shear_damping_ratio = s.shear_damping_ratio();
    m.ball_wall.shear_damping_ratio = s.shear_damping_ratio();
  }
  if (s.has_local_damping()) m.local_damping = s.local_damping();
  if (s.has_wall_effective_modulus_pa())
    m.ball_wall.effective_modulus_pa = s.wall_effective_modulus_pa();
  if (s.has_wall_friction()) m.ball_wall.friction = s.wall_friction();
}


// proto3 scalars: 0 means "not given, keep the default" for these strictly positive sizes.
void set_if_positive(double value, double& target) {
  if (value > 0) target = value;
}

void convert_tool(const furrow::v1::Tool& in, furrow::scenarios::Tool& out) {
  out.kind = scenario_tool_kind(in);
  switch (out.kind) {
    case furrow::scenarios::ToolKind::kDisc: {
      const furrow::v1::Disc& d = in.disc();
      set_if_positive(d.diameter_m() / 2, out.disc.face_radius_m);
      set_if_positive(d.back_diameter_m() / 2, out.disc.back_radius_m);
      set_if_positive(d.thickness_m(), out.disc.thickness_m);
      out.disc.imposed_spin_rad_s = d.imposed_spin_rad_s();
      out.disc.free_rolling = d.free_rolling();
      out.disc.bearing_torque_nm = d.bearing_friction_torque_nm();
      set_if_positive(d.moment_of_inertia_kg_m2(), out.disc.inertia_kg_m2);
      if (d.lateral_offset_m() != 0) out.disc.lateral_offset_m = d.lateral_offset_m();
      if (!d.tilt_pivot().empty())
        out.disc.tilt_pivot = furrow::scenarios::parse_tilt_pivot(d.tilt_pivot());
      break;
    }
    case furrow::scenarios::ToolKind::kHoe: {
      const furrow::v1::Hoe& h = in.hoe();
      // A named preset brings every dimension of that opener (hoe.cpp, from geometry.md); the
      // fields below then override it. Until 2026-12-16 only the name was copied, so all four
      // presets ran the HoeTool defaults (a symmetric 25.4 mm point with two 38 mm wings).
      if (h.preset().empty()) {
        out.hoe.preset = "custom";
      } else {
        out.hoe = furrow::scenarios::hoe_preset(h.preset());
      }
      set_if_positive(h.point_width_m(), out.hoe.point_width_m);
      set_if_positive(h.rake_deg(), out.hoe.rake_deg);
      set_if_positive(h.point_height_m(), out.hoe.point_height_m);
      if (h.preset().empty()) {
        out.hoe.wing_left_m = h.wing_width_left_m();
        out.hoe.wing_right_m = h.wing_width_right_m();
      }
      if (h.wing_sweep_deg() != 0) out.hoe.wing_sweep_deg = h.wing_sweep_deg();
      if (h.wing_tilt_deg() != 0) out.hoe.wing_tilt_deg = h.wing_tilt_deg();
      break;
    }
    case furrow::scenarios::ToolKind::kBlade:
      set_if_positive(in.blade().width_m(), out.blade.width_m);
      set_if_positive(in.blade().rake_deg(), out.blade.rake_deg);
      set_if_positive(in.blade().thickness_m(), out.blade.thickness_m);
      break;
    case furrow::scenarios::ToolKind::kVane: {
      const furrow::v1::Vane& v = in.vane();
      if (v.blade_count() > 0) out.vane.blades = v.blade_count();
      set_if_positive(v.blade_width_m(), out.vane.blade_width_m);
      set_if_positive(v.blade_height_m(), out.vane.blade_height_m);
      set_if_positive(v.blade_thickness_m(), out.vane.blade_thickness_m);
      set_if_positive(v.insertion_speed_m_s(), out.vane.insertion_speed_m_s);
      set_if_positive(v.rotation_rpm(), out.vane.rotation_rpm);
      set_if_positive(v.rotation_deg(), out.vane.rotation_deg);
      set_if_positive(v.insertion_modulus_pa(), out.vane.insertion_modulus_pa);
      break;
    }
    case furrow::scenarios::ToolKind::kMesh:
      out.mesh.stl = in.mesh().stl();
      out.mesh.unit_m = in.mesh().unit_m();
      out.mesh.name = in.mesh().name();
      break;
  }
}

// The effect table (furrow/scenarios/effects.h): a switch effect's negative value is "off".
void apply_effect(const furrow::v1::EffectSetting& e, furrow::scenarios::Effects& fx) {
  const auto* row = furrow::scenarios::effect_by_proto_number(e.effect());
  if (!row)
    throw std::invalid_argument("model.effects.effect: unknown effect " +
                                std::to_string(e.effect()));
  row->apply(fx, e.value());
}

}  // namespace

furrow::scenarios::ToolKind scenario_tool_kind(const furrow::v1::Tool& tool) {
  switch (tool.kind_case()) {
    case furrow::v1::Tool::kDisc:
      return furrow::scenarios::ToolKind::kDisc;
    case furrow::v1::Tool::kHoe:
      return furrow::scenarios::ToolKind::kHoe;
    case furrow::v1::Tool::kBlade:
      return furrow::scenarios::ToolKind::kBlade;
    case furrow::v1::Tool::kVane:
      return furrow::scenarios::ToolKind::kVane;
    case furrow::v1::Tool::kMesh:
      return furrow::scenarios::ToolKind::kMesh;
    case furrow::v1::Tool::KIND_NOT_SET:
      break;
  }
  throw std::invalid_argument("tool: no tool kind set (allowed: " +
                              furrow::scenarios::tool_kind_names_text() + ")");
}

furrow::scenarios::ScenarioSpec to_scenario(const furrow::v1::RunSpec& run) {
  // Fidelity picks the particle size and bin; an explicit particle diameter then overrides it;
  // no preset: the tool's default soil (base.h, the one home of both for every front end).
  furrow::scenarios::ScenarioBase base;
  convert_tool(run.tool(), base.tool);
  base.fidelity = fidelity_name(run.fidelity());
  const furrow::v1::Soil& soil = run.soil();
  base.soil_preset = soil.preset();
  if (soil.has_particle_diameter_m()) base.particle_diameter_m = soil.particle_diameter_m();
  base.seed = run.seed();
  base.point.gang_angle_deg = run.point().gang_angle_deg();
  base.point.tilt_angle_deg = run.point().tilt_angle_deg();
  set_if_positive(run.point().depth_m(), base.point.depth_m);
  set_if_positive(run.point().speed_m_s(), base.point.speed_m_s);
  furrow::scenarios::ScenarioSpec spec = furrow::scenarios::base_scenario(base);

  apply_soil_overrides(soil, spec.bed.soil);
  if (soil.has_bed_depth_m()) spec.bed.bed_depth_m = soil.bed_depth_m();
  if (soil.has_bin_length_m()) spec.bed.bin_length_m = soil.bin_length_m();
  if (soil.has_bin_width_m()) spec.bed.bin_width_m = soil.bin_width_m();
  if (soil.has_bin_height_m()) spec.bed.bin_height_m = soil.bin_height_m();
  // The vane's can (a cylinder whose diameter is the bin's width): until 2026-12-24 the field was
  // validated and then dropped here, and every vane ran in the fidelity's 75 mm can.
  if (spec.tool.kind == furrow::scenarios::ToolKind::kVane && run.tool().vane().can_radius_m() > 0)
    spec.bed.bin_width_m = spec.bed.bin_length_m = 2 * run.tool().vane().can_radius_m();
  if (soil.has_pour_friction()) {  // poured with this friction, then the soil's model assigned
    dem::ModelParams pour = spec.bed.soil.model;
    pour.ball_ball.friction = pour.ball_wall.friction = soil.pour_friction();
    spec.bed.pour_model = pour;
  }
  // The study's order for the vane: the packing settled at the insertion modulus (one packing
  // for every modulus of a calibration: the settling modulus, not the run's, enters the bed hash).
  if (spec.tool.kind == furrow::scenarios::ToolKind::kVane && spec.tool.vane.insertion_modulus_pa > 0)
    spec.bed.settle_modulus_pa = spec.tool.vane.insertion_modulus_pa;

  for (const auto& e : run.model().effects()) apply_effect(e, spec.effects);
  if (run.model().timestep_safety_factor() > 0)
    spec.timestep_safety = run.model().timestep_safety_factor();
  spec.undamped_tool_run = run.model().undamped_tool_run();
  spec.sleeping_soil = run.model().sleeping_soil();

  if (run.measure().history_every_n_steps() > 0)
    spec.history_every = run.measure().history_every_n_steps();
  set_if_positive(run.measure().disturbed_threshold_m(), spec.disturbed_threshold_m);
  spec.snapshot = run.measure().snapshots();
  return spec;
}

}  // namespace furrow::spec
