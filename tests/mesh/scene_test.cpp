// Scene files: every ModelParams field by name, unknown keys named with the allowed ones, wall
// types, particle sources (list, CSV, LAMMPS data, lattice) and run/output settings.
#include "scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "furrow/dem/io/particles.h"
#include "furrow/dem/mesh_io.h"

namespace furrow::dem::scene {
namespace {

std::string error_of(const std::string& yaml, const std::string& dir = "") {
  try {
    parse_scene(yaml, dir);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal =
    "particles: {list: [{position: [0, 0, 1], radius: 0.01}]}\nrun: {steps: 10}\n";

TEST(Scene, EveryModelParameterByName) {
  const Scene s = parse_scene(R"(
model:
  ball_ball: {effective_modulus_pa: 1.5e8, stiffness_ratio: 1.5, friction: 0.55,
              normal_damping_ratio: 0.2, shear_damping_ratio: 0.1, dashpot_mode: 2, adhesion_pa: 3}
  ball_wall: {effective_modulus_pa: 2.5e8, stiffness_ratio: 2.5, friction: 0.25,
              normal_damping_ratio: 0.3, shear_damping_ratio: 0.35, dashpot_mode: 1, adhesion_pa: 7}
  bond: {effective_modulus_pa: 4e7, stiffness_ratio: 1.2, radius_multiplier: 0.8,
         tensile_strength_pa: 1e5, cohesion_pa: 2e5, friction_angle_deg: 30, moment_factor: 0.5}
  rolling: {coefficient: 0.1, damping_ratio: 0.4}
  local_damping: 0.7
  gravity: [0, -9.8, 0]
  timestep_safety: 0.6
  skin_fraction: 0.3
  rate_damping_per_m_s: 0.05
  fixed_timestep_s: 1e-6
  track_energy: false
particles: {list: [{position: [0, 0, 1], radius: 0.01}]}
run: {steps: 10}
)",
                              "");
  const ModelParams& p = s.params;
  EXPECT_EQ(p.ball_ball.effective_modulus_pa, 1.5e8);
  EXPECT_EQ(p.ball_ball.stiffness_ratio, 1.5);
  EXPECT_EQ(p.ball_ball.friction, 0.55);
  EXPECT_EQ(p.ball_ball.normal_damping_ratio, 0.2);
  EXPECT_EQ(p.ball_ball.shear_damping_ratio, 0.1);
  EXPECT_EQ(p.ball_ball.dashpot_mode, 2);
  EXPECT_EQ(p.ball_ball.adhesion_pa, 3);
  EXPECT_EQ(p.ball_wall.effective_modulus_pa, 2.5e8);
  EXPECT_EQ(p.ball_wall.stiffness_ratio, 2.5);
  EXPECT_EQ(p.ball_wall.friction, 0.25);
  EXPECT_EQ(p.ball_wall.normal_damping_ratio, 0.3);
  EXPECT_EQ(p.ball_wall.shear_damping_ratio, 0.35);
  EXPECT_EQ(p.ball_wall.dashpot_mode, 1);
  EXPECT_EQ(p.ball_wall.adhesion_pa, 7);
  EXPECT_EQ(p.bond.effective_modulus_pa, 4e7);
  EXPECT_EQ(p.bond.stiffness_ratio, 1.2);
  EXPECT_EQ(p.bond.radius_multiplier, 0.8);
  EXPECT_EQ(p.bond.tensile_strength_pa, 1e5);
  EXPECT_EQ(p.bond.cohesion_pa, 2e5);
  EXPECT_EQ(p.bond.friction_angle_deg, 30);
  EXPECT_EQ(p.bond.moment_factor, 0.5);
  EXPECT_EQ(p.rolling.coefficient, 0.1);
  EXPECT_EQ(p.rolling.damping_ratio, 0.4);
  EXPECT_EQ(p.local_damping, 0.7);
  EXPECT_EQ(p.gravity, (Vec3{0, -9.8, 0}));
  EXPECT_EQ(p.timestep_safety, 0.6);
  EXPECT_EQ(p.skin_fraction, 0.3);
  EXPECT_EQ(p.rate_damping_per_m_s, 0.05);
  EXPECT_EQ(p.fixed_timestep_s, 1e-6);
  EXPECT_FALSE(p.track_energy);
  // Walls take model.ball_wall unless they give their own material (which starts from it).
  const Scene w = parse_scene(R"(
model: {ball_wall: {friction: 0.25, effective_modulus_pa: 3e8}}
walls:
  - {type: plane}
  - {type: plane, name: rough, material: {friction: 0.9}}
run: {steps: 1}
)",
                              "");
  EXPECT_EQ(w.walls[0].material.friction, 0.25);
  EXPECT_EQ(w.walls[1].material.friction, 0.9);
  EXPECT_EQ(w.walls[1].material.effective_modulus_pa, 3e8);
  EXPECT_EQ(w.walls[0].name, "wall0");
}

TEST(Scene, UnknownKeysNameTheKeyAndTheAllowedOnes) {
  std::string e = error_of("model: {ball_wall: {frction: 0.3}}\n" + std::string(kMinimal));
  EXPECT_NE(e.find("unknown key 'frction' in model.ball_wall"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed: effective_modulus_pa, stiffness_ratio, friction"), std::string::npos)
      << e;
  e = error_of("partcles: {}\n" + std::string(kMinimal));
  EXPECT_NE(e.find("unknown key 'partcles' in scene"), std::string::npos) << e;
  e = error_of(std::string(kMinimal) + "walls: [{type: plane, normale: [0, 0, 1]}]\n");
  EXPECT_NE(e.find("unknown key 'normale' in walls[0]"), std::string::npos) << e;
  e = error_of(std::string(kMinimal) + "walls: [{type: plane, motion: {velocty: [1, 0, 0]}}]\n");
  EXPECT_NE(e.find("unknown key 'velocty' in walls[0].motion"), std::string::npos) << e;
}

TEST(Scene, BadValuesNameTheirField) {
  std::string e = error_of("model: {local_damping: abc}\n" + std::string(kMinimal));
  EXPECT_NE(e.find("model.local_damping: expected a finite number"), std::string::npos) << e;
  e = error_of("model: {gravity: [0, 0]}\n" + std::string(kMinimal));
  EXPECT_NE(e.find("model.gravity: expected a list of 3 numbers"), std::string::npos) << e;
  e = error_of(std::string(kMinimal) + "walls: [{type: cone}]\n");
  EXPECT_NE(e.find("unknown wall type 'cone' (allowed: plane, box, block, cylinder, disc, mesh)"),
            std::string::npos)
      << e;
  e = error_of(std::string(kMinimal) + "walls: [{type: mesh, file: x.stl}]\n");
  EXPECT_NE(e.find("needs 'unit'"), std::string::npos) << e;
  e = error_of(std::string(kMinimal) + "walls: [{type: mesh, file: /nonexistent.stl, unit: 1}]\n");
  EXPECT_NE(e.find("cannot open STL file /nonexistent.stl"), std::string::npos) << e;
  e = error_of(
      "particles: {list: [{position: [0, 0, 1], radius: 0.01}]}\nrun: {steps: 1, "
      "time_s: 1}\n");
  EXPECT_NE(e.find("exactly one of 'steps' or 'time_s'"), std::string::npos) << e;
  e = error_of("particles: {list: [{position: [0, 0, 1], radius: -1}]}\nrun: {steps: 1}\n");
  EXPECT_NE(e.find("particles.list[0].radius: must be > 0"), std::string::npos) << e;
  e = error_of(std::string(kMinimal) + "walls: [{type: plane, name: a}, {type: plane, name: a}]\n");
  EXPECT_NE(e.find("used twice"), std::string::npos) << e;
  e = error_of(std::string(kMinimal) + "walls: [{type: plane, name: 'a/b'}]\n");
  EXPECT_NE(e.find("only letters"), std::string::npos) << e;
  // An engine-side validation error keeps its message and gains the wall's path.
  e = error_of(std::string(kMinimal) + "walls: [{type: cylinder, radius: -1, height: 1}]\n");
  EXPECT_NE(e.find("walls[0] (cylinder)"), std::string::npos) << e;
}

TEST(Scene, WallsOfEveryTypeWithPoseAndMotion) {
  const auto dir = std::filesystem::temp_directory_path() / "furrow_scene_test";
  std::filesystem::create_directories(dir);
  write_stl((dir / "tool_mm.stl").string(), box_triangles({0, 0, 0}, {10, 20, 30}, false),
            StlFormat::kBinary);
  const Scene s = parse_scene(R"(
walls:
  - {type: plane, normal: [0, 0, 1]}
  - {type: box, lo: [0, 0, 0], hi: [1, 1, 1], open_top: true}
  - type: block
    half_extents: [0.05, 0.002, 0.04]
    pose: {origin: [0, 0.1, 0.2], axis_x: [0, 1, 0], axis_y: [-1, 0, 0]}
    motion: {velocity: [0, 2.22, 0]}
    reference_point: [0, 0, 0]
  - {type: cylinder, radius: 0.1, height: 0.2}
  - type: disc
    face_radius: 0.1525
    back_radius: 0.1475
    thickness: 0.0075
    motion: {spin_axis: [1, 0, 0], spin_rate: 14.6, free_spin: true, moment_of_inertia: 0.05,
             bearing_torque: 0.1}
  - {type: mesh, file: tool_mm.stl, unit: 0.001, smooth_angle_deg: 5}
run: {time_s: 0.01}
output: {directory: out, wall_history_every: 10, vtk_every: 100, vtk_format: ascii}
)",
                              dir.string());
  ASSERT_EQ(s.walls.size(), 6u);
  EXPECT_EQ(s.walls[2].pose.axis_x, (Vec3{0, 1, 0}));
  EXPECT_EQ(s.walls[2].motion.velocity, (Vec3{0, 2.22, 0}));
  EXPECT_TRUE(s.walls[2].fixed_reference);
  EXPECT_TRUE(s.walls[4].motion.free_spin);
  EXPECT_EQ(s.walls[4].motion.bearing_torque, 0.1);
  EXPECT_EQ(s.walls[5].geometry->kind(), "mesh");
  // The mesh was read in mm: 10 x 20 x 30 mm.
  EXPECT_NEAR(s.walls[5].geometry->body_bounds().hi.z, 0.03, 1e-12);
  EXPECT_EQ(s.time_s, 0.01);
  EXPECT_EQ(s.output_dir, (dir / "out").string());
  EXPECT_EQ(s.wall_history_every, 10u);
  EXPECT_EQ(s.vtk_every, 100u);
  EXPECT_FALSE(s.vtk_binary);
  // Free spin needs an inertia.
  const std::string e =
      error_of("walls: [{type: plane, motion: {free_spin: true}}]\nrun: {steps: 1}\n");
  EXPECT_NE(e.find("moment_of_inertia"), std::string::npos) << e;
}

TEST(Scene, ParticleSourcesAndLattice) {
  const auto dir = std::filesystem::temp_directory_path() / "furrow_scene_particles";
  std::filesystem::create_directories(dir);
  io::write_text_file((dir / "bed.csv").string(), "x,y,z,r\n0,0,0.5,0.01\n0.1,0,0.5,0.02\n");
  io::ParticleData d;
  d.position = {{1, 1, 1}};
  d.radius = {0.005};
  d.density = {1000};
  io::write_lammps_data((dir / "bed.data").string(), d, {{0, 0, 0}, {2, 2, 2}});
  const std::string yaml = R"(
particles:
  density_kg_m3: 2000
  list: [{position: [0, 0, 1], radius: 0.01, velocity: [1, 0, 0], spin: [0, 5, 0], density_kg_m3: 7800}]
  csv: bed.csv
  lammps_data: bed.data
  lattice: {lo: [0, 0, 0], hi: [0.1, 0.05, 0.02], radius: 0.0025, spacing: 0.0055,
            jitter: 0.5, radius_spread: 0.05, seed: 3}
run: {steps: 100, install_bonds: {at_step: 50, max_gap_m: 1e-4}}
)";
  const Scene s = parse_scene(yaml, dir.string());
  // 1 listed + 2 CSV + 1 LAMMPS + lattice floor(0.1/0.0055) x floor(0.05/0.0055) x
  // floor(0.02/0.0055) = 18 x 9 x 3.
  const std::size_t lattice = 18 * 9 * 3;
  ASSERT_EQ(s.particles.size(), 4 + lattice);
  EXPECT_EQ(s.particles[0].density, 7800);
  EXPECT_EQ(s.particles[0].velocity, (Vec3{1, 0, 0}));
  EXPECT_EQ(s.particles[0].spin, (Vec3{0, 5, 0}));
  EXPECT_EQ(s.particles[1].density, 2000);  // CSV: the section default
  EXPECT_EQ(s.particles[2].radius, 0.02);
  EXPECT_EQ(s.particles[3].density, 1000);  // LAMMPS data carries its own density
  EXPECT_EQ(s.particles[3].radius, 0.005);
  EXPECT_TRUE(s.install_bonds);
  EXPECT_EQ(s.bond_step, 50u);
  EXPECT_EQ(s.bond_max_gap_m, 1e-4);
  // Lattice: inside the box, radii within the spread, no two spheres overlapping.
  for (std::size_t i = 4; i < s.particles.size(); ++i) {
    const ParticleSpec& a = s.particles[i];
    EXPECT_GE(a.radius, 0.0025 * 0.95);
    EXPECT_LE(a.radius, 0.0025 * 1.05);
    EXPECT_GE(a.position.x - a.radius, 0.0);
    EXPECT_LE(a.position.x + a.radius, 0.1);
    EXPECT_GE(a.position.z - a.radius, 0.0);
    for (std::size_t j = 4; j < i; ++j) {
      const ParticleSpec& b = s.particles[j];
      EXPECT_GE(norm(a.position - b.position), a.radius + b.radius);
    }
  }
  // The same seed gives the same bed; another seed another.
  EXPECT_EQ(parse_scene(yaml, dir.string()).particles.back().position, s.particles.back().position);
  std::string other = yaml;
  other.replace(other.find("seed: 3"), 7, "seed: 4");
  EXPECT_NE(parse_scene(other, dir.string()).particles.back().position,
            s.particles.back().position);
  // Spacing too small for the largest sphere.
  const std::string e = error_of(
      "particles: {lattice: {lo: [0, 0, 0], hi: [1, 1, 1], radius: 0.1, spacing: 0.15}}\n"
      "run: {steps: 1}\n");
  EXPECT_NE(e.find("particles.lattice.spacing"), std::string::npos) << e;
}

}  // namespace
}  // namespace furrow::dem::scene
