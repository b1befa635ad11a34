// The worker's RunSpec -> ScenarioSpec conversion for hoe openers: a named preset must bring
// that opener's geometry (hoe.cpp hoe_preset, from the study's geometry.md), not only its name.
// Until 2026-12-16 only the name was copied, and the service ran all four presets as the same
// default opener (docs/reproduction/notes.md). Exact comparisons: the conversion copies numbers.
#include "furrow/spec/run_to_scenario.h"
#include "run_spec_convert.h"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <set>
#include <span>
#include <string>

#include "furrow/scenarios/hoe.h"
#include "furrow/scenarios/tool_kinds.h"
#include "furrow/v1/results.pb.h"
#include "furrow/v1/spec.pb.h"

namespace {

furrow::v1::RunSpec hoe_run(const std::string& preset) {
  furrow::v1::RunSpec run;
  run.mutable_tool()->mutable_hoe()->set_preset(preset);
  run.mutable_soil()->set_preset("clay");
  run.mutable_point()->set_depth_m(0.038);
  run.mutable_point()->set_speed_m_s(2.22);
  run.set_fidelity(furrow::v1::FIDELITY_MINI);
  run.set_seed(1);
  return run;
}

TEST(RunSpecConvert, HoePresetBringsItsGeometry) {
  for (const std::string& name : furrow::scenarios::hoe_preset_names()) {
    SCOPED_TRACE(name);
    const furrow::scenarios::HoeTool want = furrow::scenarios::hoe_preset(name);
    const furrow::scenarios::HoeTool got = furrow::spec::to_scenario(hoe_run(name)).tool.hoe;
    EXPECT_EQ(got.preset, name);
    EXPECT_EQ(got.point_width_m, want.point_width_m);
    EXPECT_EQ(got.rake_deg, want.rake_deg);
    EXPECT_EQ(got.point_height_m, want.point_height_m);
    EXPECT_EQ(got.wing_left_m, want.wing_left_m);
    EXPECT_EQ(got.wing_right_m, want.wing_right_m);
    EXPECT_EQ(got.wing_tilt_deg, want.wing_tilt_deg);
    EXPECT_EQ(got.chute_right, want.chute_right);
    EXPECT_EQ(got.cups, want.cups);
  }
}

// No soil named: the tool's study soil (base.h's default_soil_preset, which the loop's simulator
// and the probe start from too). Until 2026-12-24 the service gave every tool the sandy loam
// while the loop gave the hoes and the vane the clay.
TEST(RunSpecConvert, NoSoilNamedGivesTheToolsStudySoil) {
  furrow::v1::RunSpec hoe = hoe_run("single_shoot_spread");
  hoe.mutable_soil()->clear_preset();
  EXPECT_EQ(furrow::spec::to_scenario(hoe).bed.soil.name, "clay");
  furrow::v1::RunSpec disc;
  disc.mutable_tool()->mutable_disc();
  disc.set_fidelity(furrow::v1::FIDELITY_TEST);
  EXPECT_EQ(furrow::spec::to_scenario(disc).bed.soil.name, "sandy_loam");
}

// The tool kinds' one list (furrow/scenarios/tool_kinds.h) is the contract's Tool oneof: the same
// names in the same order, and each field converts to the kind of that name.
TEST(RunSpecConvert, ToolKindNamesAreTheContractsToolFields) {
  const auto* oneof = furrow::v1::Tool::descriptor()->FindOneofByName("kind");
  ASSERT_NE(oneof, nullptr);
  const std::vector<std::string> names = furrow::scenarios::tool_kind_names();
  ASSERT_EQ(static_cast<int>(names.size()), oneof->field_count());
  for (int i = 0; i < oneof->field_count(); ++i) {
    const auto* field = oneof->field(i);
    EXPECT_EQ(field->name(), names[static_cast<size_t>(i)]);
    furrow::v1::Tool tool;
    tool.GetReflection()->MutableMessage(&tool, field);  // sets that member of the oneof
    EXPECT_EQ(furrow::scenarios::tool_kind_name(furrow::spec::scenario_tool_kind(tool)), field->name());
  }
  EXPECT_THROW(furrow::spec::scenario_tool_kind(furrow::v1::Tool{}), std::invalid_argument);
}

TEST(RunSpecConvert, HoePresetsDiffer) {
  // The side band opener has one wing (on +x), the spread opener two.
  const auto side = furrow::spec::to_scenario(hoe_run("double_shoot_side_band")).tool.hoe;
  const auto spread = furrow::spec::to_scenario(hoe_run("single_shoot_spread")).tool.hoe;
  EXPECT_EQ(side.wing_left_m, 0.0);
  EXPECT_GT(side.wing_right_m, 0.0);
  EXPECT_GT(spread.wing_left_m, 0.0);
}

TEST(RunSpecConvert, FieldsOverrideAPreset) {
  furrow::v1::RunSpec run = hoe_run("double_shoot_side_band");
  run.mutable_tool()->mutable_hoe()->set_point_width_m(0.03);
  const auto h = furrow::spec::to_scenario(run).tool.hoe;
  EXPECT_EQ(h.point_width_m, 0.03);
  EXPECT_EQ(h.wing_left_m, 0.0);  // the preset's other dimensions stay
}

TEST(RunSpecConvert, BinSizeOverridesTheFidelitysBin) {
  furrow::v1::RunSpec run = hoe_run("single_shoot_spread");
  const auto before = furrow::spec::to_scenario(run).bed;
  run.mutable_soil()->set_bin_length_m(0.45);
  run.mutable_soil()->set_bin_height_m(0.25);
  const auto after = furrow::spec::to_scenario(run).bed;
  EXPECT_EQ(after.bin_length_m, 0.45);
  EXPECT_EQ(after.bin_height_m, 0.25);
  EXPECT_EQ(after.bin_width_m, before.bin_width_m);  // not given: the fidelity's
  EXPECT_EQ(after.bed_depth_m, before.bed_depth_m);
}

// The model options reach the scenario (a study asks for sleeping soil per study; off unless
// asked, docs/models.md "Sleeping soil").
TEST(RunSpecConvert, ModelOptionsReachTheScenario) {
  furrow::v1::RunSpec run = hoe_run("single_shoot_spread");
  EXPECT_FALSE(furrow::spec::to_scenario(run).sleeping_soil);
  EXPECT_FALSE(furrow::spec::to_scenario(run).undamped_tool_run);
  run.mutable_model()->set_sleeping_soil(true);
  run.mutable_model()->set_undamped_tool_run(true);
  run.mutable_model()->set_timestep_safety_factor(0.4);
  const auto s = furrow::spec::to_scenario(run);
  EXPECT_TRUE(s.sleeping_soil);
  EXPECT_TRUE(s.undamped_tool_run);
  EXPECT_EQ(s.timestep_safety, 0.4);
}

TEST(RunSpecConvert, UnknownHoePresetIsRefusedByName) {
  try {
    furrow::spec::to_scenario(hoe_run("no_such_opener"));
    FAIL() << "an unknown preset was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_opener"), std::string::npos);
  }
}

// The scenario's named metrics reach the stored summary (the throw rule's sensitivity and the
// heap ahead of the tool were dropped by the service until 2026-12-18), in order and exactly.
TEST(RunSpecConvert, SummaryCarriesTheScenariosMetrics) {
  furrow::scenarios::ScenarioResult r;
  r.metrics = {{"throw_total_m_k2_r2.5d", 0.125}, {"surcharge_rise_m_0", 0.0295}};
  const furrow::v1::RunSpec run = hoe_run("single_shoot_spread");
  const auto s = furrow::worker::to_summary(r, furrow::spec::to_scenario(run), 1);
  ASSERT_EQ(s.metrics_size(), 2);
  EXPECT_EQ(s.metrics(0).name(), "throw_total_m_k2_r2.5d");
  EXPECT_EQ(s.metrics(0).value(), 0.125);
  EXPECT_EQ(s.metrics(1).name(), "surcharge_rise_m_0");
  EXPECT_EQ(s.metrics(1).value(), 0.0295);
}

}  // namespace

// Every field of the stored summary is filled from a real travelling run (a blade in the bonded
// sandy loam at the mini fidelity, ~2 s), walked by the proto's own descriptors, nested messages
// included: a field added to results.proto but not to to_summary / add_pictures fails here by
// name (the scenario's metrics were dropped at this seam until 2026-12-18). The exceptions are
// the fields such a run leaves unset, each with its reason.
void expect_every_field_set(const google::protobuf::Message& m, const std::string& path,
                            const std::set<std::string>& unset_by_design) {
  const google::protobuf::Descriptor* d = m.GetDescriptor();
  const google::protobuf::Reflection* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const google::protobuf::FieldDescriptor* f = d->field(i);
    const std::string name = path + f->name();
    if (unset_by_design.count(name)) continue;
    if (f->is_repeated()) {
      EXPECT_GT(r->FieldSize(m, f), 0) << name << " is empty";
    } else if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) {
      EXPECT_TRUE(r->HasField(m, f)) << name << " is not set";
      if (r->HasField(m, f))
        expect_every_field_set(r->GetMessage(m, f), name + ".", unset_by_design);
    } else {
      EXPECT_TRUE(r->HasField(m, f)) << name << " is left at its default";
    }
  }
}

TEST(RunSpecConvert, SummaryFillsEveryFieldOfATravellingRun) {
  furrow::v1::RunSpec run;
  run.mutable_tool()->mutable_blade()->set_width_m(0.06);
  run.mutable_soil()->set_preset("sandy_loam");
  run.mutable_point()->set_depth_m(0.03);
  run.mutable_point()->set_speed_m_s(1);
  run.set_fidelity(furrow::v1::FIDELITY_MINI);
  run.set_seed(1);
  struct Quiet : furrow::scenarios::ProgressSink {
    void progress(double) override {}
    void samples(std::span<const furrow::scenarios::HistorySample>) override {}
    bool cancelled() override { return false; }
  } sink;
  furrow::scenarios::RunOptions o;
  o.threads = 1;  // no bed cache: the bed's seconds are the preparation's
  const furrow::scenarios::ScenarioSpec spec = furrow::spec::to_scenario(run);
  const auto summary =
      furrow::worker::to_summary(furrow::scenarios::run(spec, sink, o), spec, run.seed());
  expect_every_field_set(summary, "", {
      "peak_torque_nm", "residual_torque_nm",  // the vane's
      "has_snapshot",                          // set by the worker once the snapshot is uploaded
      "tool_path_x_m",                         // the blade runs on the centre line, x = 0,
      "running_section.plane_m",               //   and its running section lies there
      "running_section.plane_axis",            // 0: the x axis (the section along the path)
      "top_view.y0_m",                         // the top view starts at the start wall, y = 0
      "after_section.tool_segments_m",         // the tool has left that section by then
      "window_first_step",                     // may be 0 when the window opens at the start
  });
}

// The other side of the seam: every field of the run spec's Soil and Disc reaches the scenario.
// The rows below name where each field lands; a field added to spec.proto without a row fails
// here by name, so a new field cannot be accepted at submit and then dropped on the way in.
using SpecGetter = std::function<double(const furrow::scenarios::ScenarioSpec&)>;

void expect_every_field_arrives(google::protobuf::Message& msg, const furrow::v1::RunSpec& run,
                                const std::map<std::string, std::pair<double, SpecGetter>>& rows,
                                const std::set<std::string>& covered_elsewhere) {
  const google::protobuf::Descriptor* d = msg.GetDescriptor();
  const google::protobuf::Reflection* r = msg.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const google::protobuf::FieldDescriptor* f = d->field(i);
    if (covered_elsewhere.count(f->name())) continue;
    const auto row = rows.find(f->name());
    if (row == rows.end()) {
      ADD_FAILURE() << d->name() << "." << f->name() << " has no row: wire it in "
                    << "spec/src/run_to_scenario.cpp and add where it lands here";
      continue;
    }
    const double value = row->second.first;
    switch (f->cpp_type()) {
      case google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE:
        r->SetDouble(&msg, f, value);
        break;
      case google::protobuf::FieldDescriptor::CPPTYPE_BOOL:
        r->SetBool(&msg, f, value != 0);
        break;
      case google::protobuf::FieldDescriptor::CPPTYPE_INT32:
        r->SetInt32(&msg, f, static_cast<int>(value));
        break;
      default:
        ADD_FAILURE() << d->name() << "." << f->name() << ": a type this test does not set";
        continue;
    }
    EXPECT_EQ(row->second.second(furrow::spec::to_scenario(run)), value) << d->name() << "."
                                                                         << f->name();
    r->ClearField(&msg, f);
  }
}

TEST(RunSpecConvert, EverySoilAndDiscFieldReachesTheScenario) {
  using furrow::scenarios::ScenarioSpec;
  furrow::v1::RunSpec run;
  run.mutable_soil()->set_preset("sandy_loam");
  run.mutable_tool()->mutable_disc();
  run.set_fidelity(furrow::v1::FIDELITY_TEST);
  auto m = [](const ScenarioSpec& s) -> const furrow::dem::ModelParams& { return s.bed.soil.model; };
  const std::map<std::string, std::pair<double, SpecGetter>> soil = {
      {"particle_diameter_m", {0.012, [](const ScenarioSpec& s) { return s.bed.soil.particle_diameter_m; }}},
      {"particle_density_kg_m3", {1560, [](const ScenarioSpec& s) { return s.bed.soil.particle_density_kg_m3; }}},
      {"effective_modulus_pa", {3e6, [m](const ScenarioSpec& s) { return m(s).ball_ball.effective_modulus_pa; }}},
      {"stiffness_ratio", {2.5, [m](const ScenarioSpec& s) { return m(s).ball_ball.stiffness_ratio; }}},
      {"friction", {0.35, [m](const ScenarioSpec& s) { return m(s).ball_ball.friction; }}},
      {"bond_effective_modulus_pa", {4e7, [m](const ScenarioSpec& s) { return m(s).bond.effective_modulus_pa; }}},
      {"bond_stiffness_ratio", {3, [m](const ScenarioSpec& s) { return m(s).bond.stiffness_ratio; }}},
      {"bond_radius_multiplier", {0.7, [m](const ScenarioSpec& s) { return m(s).bond.radius_multiplier; }}},
      {"bond_tensile_strength_pa", {3e4, [m](const ScenarioSpec& s) { return m(s).bond.tensile_strength_pa; }}},
      {"bond_cohesion_pa", {4e4, [m](const ScenarioSpec& s) { return m(s).bond.cohesion_pa; }}},
      {"bond_friction_angle_deg", {20, [m](const ScenarioSpec& s) { return m(s).bond.friction_angle_deg; }}},
      {"bond_moment_factor", {0.5, [m](const ScenarioSpec& s) { return m(s).bond.moment_factor; }}},
      {"normal_damping_ratio", {0.3, [m](const ScenarioSpec& s) { return m(s).ball_wall.normal_damping_ratio; }}},
      {"shear_damping_ratio", {0.2, [m](const ScenarioSpec& s) { return m(s).ball_wall.shear_damping_ratio; }}},
      {"local_damping", {0.3, [m](const ScenarioSpec& s) { return m(s).local_damping; }}},
      {"wall_effective_modulus_pa", {5e5, [m](const ScenarioSpec& s) { return m(s).ball_wall.effective_modulus_pa; }}},
      {"wall_friction", {0.1, [m](const ScenarioSpec& s) { return m(s).ball_wall.friction; }}},
      {"bed_depth_m", {0.08, [](const ScenarioSpec& s) { return s.bed.bed_depth_m; }}},
      {"bin_length_m", {0.5, [](const ScenarioSpec& s) { return s.bed.bin_length_m; }}},
      {"bin_width_m", {0.3, [](const ScenarioSpec& s) { return s.bed.bin_width_m; }}},
      {"bin_height_m", {0.25, [](const ScenarioSpec& s) { return s.bed.bin_height_m; }}},
      {"pour_friction", {0.05, [](const ScenarioSpec& s) {
         return s.bed.pour_model ? s.bed.pour_model->ball_ball.friction : -1; }}},
  };
  expect_every_field_arrives(*run.mutable_soil(), run, soil, {"preset"});  // presets: tests above
  const std::map<std::string, std::pair<double, SpecGetter>> disc = {
      {"diameter_m", {0.4, [](const ScenarioSpec& s) { return 2 * s.tool.disc.face_radius_m; }}},
      {"back_diameter_m", {0.29, [](const ScenarioSpec& s) { return 2 * s.tool.disc.back_radius_m; }}},
      {"thickness_m", {0.01, [](const ScenarioSpec& s) { return s.tool.disc.thickness_m; }}},
      {"imposed_spin_rad_s", {12, [](const ScenarioSpec& s) { return s.tool.disc.imposed_spin_rad_s; }}},
      {"free_rolling", {1, [](const ScenarioSpec& s) { return s.tool.disc.free_rolling ? 1.0 : 0.0; }}},
      {"bearing_friction_torque_nm", {0.3, [](const ScenarioSpec& s) { return s.tool.disc.bearing_torque_nm; }}},
      {"moment_of_inertia_kg_m2", {0.2, [](const ScenarioSpec& s) { return s.tool.disc.inertia_kg_m2; }}},
      {"lateral_offset_m", {0.07, [](const ScenarioSpec& s) { return s.tool.disc.lateral_offset_m; }}},
  };
  expect_every_field_arrives(*run.mutable_tool()->mutable_disc(), run, disc, {"tilt_pivot"});
  // The one string field: both names, and empty = the default.
  auto pivot = [&run](const std::string& name) {
    run.mutable_tool()->mutable_disc()->set_tilt_pivot(name);
    return furrow::spec::to_scenario(run).tool.disc.tilt_pivot;
  };
  EXPECT_EQ(pivot("lowest_point"), furrow::scenarios::TiltPivot::kLowestPoint);
  EXPECT_EQ(pivot("centre"), furrow::scenarios::TiltPivot::kCentre);
  EXPECT_EQ(pivot(""), furrow::scenarios::DiscTool{}.tilt_pivot);
}

TEST(RunSpecConvert, EveryOtherToolModelAndMeasureFieldReachesTheScenario) {
  using furrow::scenarios::ScenarioSpec;
  furrow::v1::RunSpec run;
  run.mutable_soil()->set_preset("clay");
  run.set_fidelity(furrow::v1::FIDELITY_TEST);
  run.mutable_tool()->mutable_hoe();  // custom: every field of the opener from the spec
  const std::map<std::string, std::pair<double, SpecGetter>> hoe = {
      {"point_width_m", {0.03, [](const ScenarioSpec& s) { return s.tool.hoe.point_width_m; }}},
      {"rake_deg", {70, [](const ScenarioSpec& s) { return s.tool.hoe.rake_deg; }}},
      {"point_height_m", {0.2, [](const ScenarioSpec& s) { return s.tool.hoe.point_height_m; }}},
      {"wing_width_left_m", {0.02, [](const ScenarioSpec& s) { return s.tool.hoe.wing_left_m; }}},
      {"wing_width_right_m", {0.03, [](const ScenarioSpec& s) { return s.tool.hoe.wing_right_m; }}},
      {"wing_sweep_deg", {30, [](const ScenarioSpec& s) { return s.tool.hoe.wing_sweep_deg; }}},
      {"wing_tilt_deg", {5, [](const ScenarioSpec& s) { return s.tool.hoe.wing_tilt_deg; }}},
  };
  expect_every_field_arrives(*run.mutable_tool()->mutable_hoe(), run, hoe, {"preset"});
  run.mutable_tool()->mutable_blade();
  const std::map<std::string, std::pair<double, SpecGetter>> blade = {
      {"width_m", {0.08, [](const ScenarioSpec& s) { return s.tool.blade.width_m; }}},
      {"rake_deg", {45, [](const ScenarioSpec& s) { return s.tool.blade.rake_deg; }}},
      {"thickness_m", {0.008, [](const ScenarioSpec& s) { return s.tool.blade.thickness_m; }}},
  };
  expect_every_field_arrives(*run.mutable_tool()->mutable_blade(), run, blade, {});
  run.mutable_tool()->mutable_vane();
  const std::map<std::string, std::pair<double, SpecGetter>> vane = {
      {"blade_count", {6, [](const ScenarioSpec& s) { return double(s.tool.vane.blades); }}},
      {"blade_width_m", {0.02, [](const ScenarioSpec& s) { return s.tool.vane.blade_width_m; }}},
      {"blade_height_m", {0.06, [](const ScenarioSpec& s) { return s.tool.vane.blade_height_m; }}},
      {"blade_thickness_m", {0.003, [](const ScenarioSpec& s) { return s.tool.vane.blade_thickness_m; }}},
      {"insertion_speed_m_s", {0.1, [](const ScenarioSpec& s) { return s.tool.vane.insertion_speed_m_s; }}},
      {"rotation_rpm", {2, [](const ScenarioSpec& s) { return s.tool.vane.rotation_rpm; }}},
      {"rotation_deg", {20, [](const ScenarioSpec& s) { return s.tool.vane.rotation_deg; }}},
      {"can_radius_m", {0.1, [](const ScenarioSpec& s) { return s.bed.bin_width_m / 2; }}},
      {"insertion_modulus_pa", {2.55e6, [](const ScenarioSpec& s) { return s.tool.vane.insertion_modulus_pa; }}},
  };
  expect_every_field_arrives(*run.mutable_tool()->mutable_vane(), run, vane, {});
  const std::map<std::string, std::pair<double, SpecGetter>> model = {
      {"timestep_safety_factor", {0.8, [](const ScenarioSpec& s) { return s.timestep_safety; }}},
      {"undamped_tool_run", {1, [](const ScenarioSpec& s) { return s.undamped_tool_run ? 1.0 : 0.0; }}},
      {"sleeping_soil", {1, [](const ScenarioSpec& s) { return s.sleeping_soil ? 1.0 : 0.0; }}},
  };
  // The effects have their own table and test (Spec.EveryEffectOfTheContractHasOneRowOfTheEffectTable).
  expect_every_field_arrives(*run.mutable_model(), run, model, {"effects"});
  const std::map<std::string, std::pair<double, SpecGetter>> measure = {
      {"history_every_n_steps", {7, [](const ScenarioSpec& s) { return double(s.history_every); }}},
      {"disturbed_threshold_m", {0.004, [](const ScenarioSpec& s) { return s.disturbed_threshold_m; }}},
      {"snapshots", {1, [](const ScenarioSpec& s) { return s.snapshot ? 1.0 : 0.0; }}},
  };
  expect_every_field_arrives(*run.mutable_measure(), run, measure, {});
}

// soil.pour_friction: the bed is poured with that friction and loaded under the soil's own model
// (Bed::pour_model): the run's microproperties are unchanged, only the pour's friction differs.
TEST(RunSpecConvert, PourFrictionPoursWithItAndRunsWithTheSoilsModel) {
  furrow::v1::RunSpec run = hoe_run("single_shoot_spread");
  EXPECT_FALSE(furrow::spec::to_scenario(run).bed.pour_model.has_value());
  run.mutable_soil()->set_pour_friction(0);
  const auto s = furrow::spec::to_scenario(run);
  ASSERT_TRUE(s.bed.pour_model.has_value());
  EXPECT_EQ(s.bed.pour_model->ball_ball.friction, 0.0);
  EXPECT_EQ(s.bed.pour_model->ball_wall.friction, 0.0);
  EXPECT_EQ(s.bed.pour_model->ball_ball.effective_modulus_pa,
            s.bed.soil.model.ball_ball.effective_modulus_pa);
  EXPECT_EQ(s.bed.soil.model.ball_ball.friction, 0.5);  // the run keeps the clay's 0.5
}
