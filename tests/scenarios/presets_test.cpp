// Presets carry the study's microproperties (shared/data/microproperties.csv) exactly, and the
// documented readings of Table 2.
#include "furrow/scenarios/presets.h"
#include "furrow/scenarios/base.h"

#include <gtest/gtest.h>

#include <numbers>

namespace furrow::scenarios {
namespace {

TEST(Presets, SandyLoamIsTable1) {
  const Soil s = sandy_loam();
  EXPECT_EQ(s.model.ball_ball.effective_modulus_pa, 2.5e5);
  EXPECT_EQ(s.model.ball_ball.friction, 0.5);
  EXPECT_EQ(s.model.bond.effective_modulus_pa, 2.5e7);
  EXPECT_EQ(s.model.bond.tensile_strength_pa, 2e4);
  EXPECT_EQ(s.model.bond.cohesion_pa, 2e4);
  EXPECT_EQ(s.model.ball_ball.normal_damping_ratio, 1.0);
  EXPECT_EQ(s.model.local_damping, 0.5);
  EXPECT_EQ(s.particle_diameter_m, 0.005);
}

TEST(Presets, PfcSandyLoamIsTable1WithTheFittedBondRadius) {
  const Soil t = sandy_loam(), s = soil_preset("sandy_loam_pfc");
  EXPECT_EQ(s.name, "sandy_loam_pfc");
  EXPECT_EQ(t.model.bond.radius_multiplier, 1.0);  // PFC's default
  EXPECT_EQ(s.model.bond.radius_multiplier, 0.7);
  Soil back = s;  // everything else is Table 1's
  back.name = t.name;
  back.model.bond.radius_multiplier = t.model.bond.radius_multiplier;
  EXPECT_EQ(soil_notes(back), soil_notes(t));
  EXPECT_NE(soil_notes(s).find("pb_rmul 0.7"), std::string::npos);
}

TEST(Presets, ClayIsTable2WithCalibratedModulus) {
  const Soil s = clay();
  EXPECT_EQ(s.model.ball_ball.effective_modulus_pa, 5.692e7);
  // Bond stiffness 2.5e9 Pa/m at L = 5 mm.
  EXPECT_DOUBLE_EQ(s.model.bond.effective_modulus_pa, 1.25e7);
  // kn = 1e4 N/m ball-wall at R = 2.5 mm: kn = pi R E*.
  EXPECT_NEAR(std::numbers::pi * 0.0025 * s.model.ball_wall.effective_modulus_pa, 1e4, 1e-6);
  EXPECT_EQ(clay(0.005, 3e6).model.ball_ball.effective_modulus_pa, 3e6);
}

TEST(Presets, VaneCalibratedClayIsTheClayWithStrongerBonds) {
  const Soil c = clay(), v = soil_preset("clay_vane_calibrated");
  EXPECT_EQ(v.name, "clay_vane_calibrated");
  EXPECT_DOUBLE_EQ(v.model.bond.tensile_strength_pa, 9.2 * c.model.bond.tensile_strength_pa);
  EXPECT_DOUBLE_EQ(v.model.bond.cohesion_pa, 9.2 * c.model.bond.cohesion_pa);
  EXPECT_DOUBLE_EQ(v.model.bond.tensile_strength_pa, 1.84e5);
  // Everything else is the clay's.
  EXPECT_EQ(v.model.ball_ball.effective_modulus_pa, c.model.ball_ball.effective_modulus_pa);
  EXPECT_EQ(v.model.bond.effective_modulus_pa, c.model.bond.effective_modulus_pa);
  EXPECT_EQ(v.model.ball_wall.effective_modulus_pa, c.model.ball_wall.effective_modulus_pa);
  EXPECT_NE(soil_notes(v).find("x 9.2"), std::string::npos);
}

// The study's calibration made with the vane in the study's order (docs/reproduction.md): the
// clay's Table 2 values at the calibrated modulus, which every contact takes, the walls' too.
TEST(Presets, StudyCalibratedClayIsTheClayAtTheCalibratedModulusOnEveryContact) {
  const Soil c = clay(), s = soil_preset("clay_study_calibrated");
  EXPECT_EQ(s.name, "clay_study_calibrated");
  EXPECT_EQ(s.model.ball_ball.effective_modulus_pa, 1.6e7);
  EXPECT_EQ(s.model.ball_wall.effective_modulus_pa, 1.6e7);
  EXPECT_EQ(s.model.bond.effective_modulus_pa, c.model.bond.effective_modulus_pa);
  EXPECT_EQ(s.model.bond.tensile_strength_pa, c.model.bond.tensile_strength_pa);
  EXPECT_EQ(s.model.ball_ball.friction, c.model.ball_ball.friction);
  EXPECT_NE(soil_notes(s).find("study's order"), std::string::npos);
}

TEST(Presets, ByNameAndErrors) {
  EXPECT_EQ(soil_preset("clay").name, "clay");
  EXPECT_EQ(soil_preset("sandy_loam", 0.01).particle_diameter_m, 0.01);
  try {
    soil_preset("loam");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "sandy_loam, sandy_loam_pfc, clay, clay_vane_calibrated, clay_study_calibrated"),
              std::string::npos);
  }
  EXPECT_THROW(sandy_loam(0.5), std::invalid_argument);
  EXPECT_NE(soil_notes(clay()).find("kn = 1e4"), std::string::npos);
}

TEST(Fidelity, NamedFidelities) {
  Bed b;
  apply_fidelity("paper", ToolKind::kDisc, b);
  EXPECT_EQ(b.soil.particle_diameter_m, 0.005);
  EXPECT_EQ(b.bin_width_m, 0.4);
  EXPECT_EQ(b.bin_length_m, 0.6);
  EXPECT_EQ(b.bin_height_m, 0.3);
  apply_fidelity("coarse", ToolKind::kHoe, b);
  EXPECT_EQ(b.soil.particle_diameter_m, 0.01);
  EXPECT_EQ(b.bin_height_m, 0.2);
  apply_fidelity("medium", ToolKind::kVane, b);
  EXPECT_TRUE(b.cylinder);
  EXPECT_EQ(b.bin_width_m, 0.15);
  apply_fidelity("test", ToolKind::kDisc, b);
  EXPECT_FALSE(b.cylinder);
  EXPECT_LT(b.bin_length_m, 0.6);
  EXPECT_THROW(apply_fidelity("fine", ToolKind::kDisc, b), std::invalid_argument);
}

// base.h: the start of every front end's scenario (the service's builder, the loop, the probe).
TEST(Base, EachToolGetsItsStudysSoilWhenNoneIsNamed) {
  EXPECT_EQ(default_soil_preset(ToolKind::kDisc), "sandy_loam");  // the soil bin, Table 1
  EXPECT_EQ(default_soil_preset(ToolKind::kBlade), "sandy_loam");
  EXPECT_EQ(default_soil_preset(ToolKind::kMesh), "sandy_loam");
  EXPECT_EQ(default_soil_preset(ToolKind::kHoe), "clay");  // the field, Table 2
  EXPECT_EQ(default_soil_preset(ToolKind::kVane), "clay");
  ScenarioBase b;
  b.tool.kind = ToolKind::kHoe;
  EXPECT_EQ(base_scenario(b).bed.soil.name, "clay");
  b.soil_preset = "sandy_loam";
  EXPECT_EQ(base_scenario(b).bed.soil.name, "sandy_loam");
}

TEST(Base, TheFidelitysBedWithThePresetAtItsParticleSize) {
  ScenarioBase b;
  b.tool.kind = ToolKind::kDisc;
  b.fidelity = "paper";
  b.seed = 7;
  b.point.gang_angle_deg = 20;
  const ScenarioSpec s = base_scenario(b);
  Bed want;
  apply_fidelity("paper", ToolKind::kDisc, want);
  EXPECT_EQ(s.fidelity, "paper");
  EXPECT_EQ(s.bed.bin_length_m, want.bin_length_m);
  EXPECT_EQ(s.bed.bin_height_m, want.bin_height_m);
  EXPECT_EQ(s.bed.soil.particle_diameter_m, 0.005);
  EXPECT_EQ(s.bed.soil.model.ball_ball.effective_modulus_pa,
            sandy_loam(0.005).model.ball_ball.effective_modulus_pa);
  EXPECT_EQ(s.bed.seed, 7u);
  EXPECT_EQ(s.point.gang_angle_deg, 20);
  b.particle_diameter_m = 0.008;  // replaces the fidelity's, the bin stays the fidelity's
  EXPECT_EQ(base_scenario(b).bed.soil.particle_diameter_m, 0.008);
  EXPECT_EQ(base_scenario(b).bed.bin_length_m, want.bin_length_m);
  b.fidelity = "fine";
  EXPECT_THROW(base_scenario(b), std::invalid_argument);
  b.fidelity = "test";
  b.soil_preset = "loam";
  EXPECT_THROW(base_scenario(b), std::invalid_argument);
}

}  // namespace
}  // namespace furrow::scenarios
