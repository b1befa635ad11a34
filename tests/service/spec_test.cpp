// furrow_spec: validation names the field and range, grids expand in index order, YAML and JSON
// read the same, unknown fields are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <cstring>
#include <limits>
#include <sstream>
#include <tuple>
#include <utility>

#include "furrow/spec/dataset.h"
#include "furrow/spec/expand.h"
#include "furrow/spec/spec_io.h"
#include "furrow/scenarios/effects.h"
#include "furrow/spec/validate.h"

namespace {

using furrow::spec::InvalidSpec;

const char* kSweep = R"(
name: gang sweep
kind: sweep
fidelity: test
seed: 7
soil: {preset: sandy_loam}
tools: [{disc: {diameter_m: 0.305}}]
grid:
  base: {depth_m: 0.0375, speed_m_s: 2.22}
  gang_angle_deg: [0, 10, 20]
  depth_m: [0.03, 0.05]
measure: {history_every_n_steps: 10}
)";

std::string field_of(const furrow::v1::StudySpec& s) {
  try {
    furrow::spec::validate_study(s);
  } catch (const InvalidSpec& e) {
    return e.field();
  }
  return "";
}

TEST(Spec, YamlSweepExpandsToTheCartesianProductInIndexOrder) {
  const auto s = furrow::spec::parse_study(kSweep);
  EXPECT_EQ(s.kind(), furrow::v1::STUDY_KIND_SWEEP);
  EXPECT_EQ(s.fidelity(), furrow::v1::FIDELITY_TEST);
  EXPECT_NO_THROW(furrow::spec::validate_study(s));
  const auto runs = furrow::spec::expand(s);
  ASSERT_EQ(runs.size(), 6u);
  // gang varies slowest, depth fastest
  EXPECT_EQ(runs[0].point().gang_angle_deg(), 0);
  EXPECT_EQ(runs[1].point().depth_m(), 0.05);
  EXPECT_EQ(runs[2].point().gang_angle_deg(), 10);
  EXPECT_EQ(runs[5].point().speed_m_s(), 2.22);
  EXPECT_EQ(runs[5].label(), "gang=20deg depth=0.05m");
  for (const auto& r : runs) {
    EXPECT_EQ(r.seed(), 7u);
    EXPECT_TRUE(r.tool().has_disc());
    EXPECT_NO_THROW(furrow::spec::validate_run(r));
  }
  EXPECT_EQ(furrow::spec::swept_axes(s), (std::vector<std::string>{"gang_angle_deg", "depth_m"}));
}

TEST(Spec, JsonAndYamlReadTheSame) {
  const auto y = furrow::spec::parse_study(kSweep);
  const auto j = furrow::spec::parse_study(furrow::spec::to_json(y));
  EXPECT_EQ(y.SerializeAsString(), j.SerializeAsString());
}

// The loop's screen and confirmation fidelities take the short spelling as the study's does.
TEST(Spec, LoopFidelitiesTakeTheShortSpelling) {
  const auto s = furrow::spec::parse_study(
      "kind: loop\nfidelity: test\nloop: {dataset_id: ds-x, design: sequential, "
      "screen_fidelity: mini, confirm_fidelity: medium}\n");
  EXPECT_EQ(s.loop().screen_fidelity(), furrow::v1::FIDELITY_MINI);
  EXPECT_EQ(s.loop().confirm_fidelity(), furrow::v1::FIDELITY_MEDIUM);
}

TEST(Spec, UnknownFieldIsRefusedByName) {
  try {
    furrow::spec::parse_study("kind: sweep\ntools: [{disc: {}}]\ngird: {}\n");
    FAIL() << "unknown field accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gird"), std::string::npos) << e.what();
  }
}

// What the worker would refuse is refused at submit: the disc's tilt beyond the placement's
// +-30 deg, and a hoe's wings tilted down (the scenarios' ranges, furrow/scenarios/ranges.h).
TEST(Spec, TheScenariosRangesAreCheckedAtSubmit) {
  auto s = furrow::spec::parse_study(kSweep);
  auto bad = s;
  bad.mutable_grid()->add_tilt_angle_deg(40);
  EXPECT_EQ(field_of(bad), "grid.tilt_angle_deg[0]");
  try {
    furrow::spec::validate_study(bad);
  } catch (const InvalidSpec& e) {
    EXPECT_NE(std::string(e.what()).find("-30 .. 30"), std::string::npos) << e.what();
  }
  bad = s;
  bad.mutable_grid()->add_tilt_angle_deg(30);  // the limit itself is allowed
  EXPECT_NO_THROW(furrow::spec::validate_study(bad));
  bad = s;
  bad.mutable_tools(0)->mutable_hoe()->set_preset("single_shoot_spread");
  bad.mutable_tools(0)->mutable_hoe()->set_wing_tilt_deg(-10);
  EXPECT_EQ(field_of(bad), "tools[0].hoe.wing_tilt_deg");
}

// The one effect table (furrow/scenarios/effects.h) against the contract: every row's proto
// number and name are the .proto's, every effect of the .proto has a row, the loop's fit range
// lies inside what a run spec accepts (a fitted value can always be put back into
// model.effects), and validation refuses just outside the accepted range, naming the field.
TEST(Spec, EveryEffectOfTheContractHasOneRowOfTheEffectTable) {
  using furrow::scenarios::effect_table;
  for (int n = furrow::v1::Effect_MIN + 1; n <= furrow::v1::Effect_MAX; ++n) {
    if (!furrow::v1::Effect_IsValid(n)) continue;
    const auto* row = furrow::scenarios::effect_by_proto_number(n);
    ASSERT_NE(row, nullptr) << furrow::v1::Effect_Name(static_cast<furrow::v1::Effect>(n));
    EXPECT_EQ(furrow::v1::Effect_Name(static_cast<furrow::v1::Effect>(n)), row->proto_name);
  }
  for (const auto& row : effect_table()) {
    EXPECT_TRUE(furrow::v1::Effect_IsValid(row.proto_number)) << row.name;
    EXPECT_LE(row.accepted.lo, row.min) << row.name;
    EXPECT_GE(row.accepted.hi, row.max) << row.name;
    EXPECT_TRUE(row.is_switch || row.accepted.contains(row.neutral)) << row.name;
    auto s = furrow::spec::parse_study(kSweep);
    auto* e = s.mutable_model()->add_effects();
    e->set_effect(static_cast<furrow::v1::Effect>(row.proto_number));
    for (double v : {row.min, row.max, row.accepted.lo, row.accepted.hi}) {
      e->set_value(v);
      EXPECT_NO_THROW(furrow::spec::validate_study(s)) << row.name << " = " << v;
    }
    e->set_value(row.accepted.hi * 1.01 + 0.01);
    EXPECT_EQ(field_of(s), "model.effects[0].value") << row.name;
    if (!row.is_switch) {  // a switch's negative value is "off", not an error
      e->set_value(row.accepted.lo - 0.01 * std::abs(row.accepted.lo) - 0.01);
      EXPECT_EQ(field_of(s), "model.effects[0].value") << row.name;
    }
  }
}

TEST(Spec, BadValuesNameTheFieldAndRange) {
  auto s = furrow::spec::parse_study(kSweep);
  auto bad = s;
  bad.mutable_grid()->set_gang_angle_deg(1, 400);
  EXPECT_EQ(field_of(bad), "grid.gang_angle_deg[1]");
  try {
    furrow::spec::validate_study(bad);
  } catch (const InvalidSpec& e) {
    EXPECT_NE(std::string(e.what()).find("-45 .. 45"), std::string::npos) << e.what();
  }
  bad = s;
  bad.mutable_grid()->set_depth_m(0, -0.1);
  EXPECT_EQ(field_of(bad), "grid.depth_m[0]");
  bad = s;
  bad.mutable_soil()->set_friction(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(field_of(bad), "soil.friction");
  bad = s;
  bad.mutable_grid()->mutable_base()->set_speed_m_s(std::numeric_limits<double>::infinity());
  EXPECT_EQ(field_of(bad), "grid.base.speed_m_s");
  // 1 mm spheres in a 1 m deep paper bin: about 3e8 particles
  bad = s;
  bad.set_fidelity(furrow::v1::FIDELITY_PAPER);
  bad.mutable_soil()->set_particle_diameter_m(0.001);
  bad.mutable_soil()->set_bed_depth_m(1.0);
  EXPECT_EQ(field_of(bad), "soil.particle_diameter_m");
  // Soil parameters are optional: an explicit 0 is a value (frictionless is allowed, a zero
  // particle diameter is not).
  bad = s;
  bad.mutable_soil()->set_friction(0);
  EXPECT_EQ(field_of(bad), "");
  bad.mutable_soil()->set_particle_diameter_m(0);
  EXPECT_EQ(field_of(bad), "soil.particle_diameter_m");
  bad = s;
  bad.mutable_grid()->set_depth_m(1, 0.2);  // below the 0.1 m bed
  EXPECT_EQ(field_of(bad), "grid.depth_m");
  bad = s;
  bad.add_tools()->mutable_blade()->set_width_m(0.1);
  EXPECT_EQ(field_of(bad), "tools");
  // The bin's size: ranged, and counted in the particle estimate (a 10 m long, 5 m wide paper
  // bin is about 7e7 particles at 5 mm).
  bad = s;
  bad.mutable_soil()->set_bin_height_m(0.01);
  EXPECT_EQ(field_of(bad), "soil.bin_height_m");
  bad = s;
  bad.mutable_soil()->set_bin_length_m(0.45);
  bad.mutable_soil()->set_bin_height_m(0.2);
  EXPECT_EQ(field_of(bad), "");
  bad.set_fidelity(furrow::v1::FIDELITY_PAPER);
  bad.mutable_soil()->set_bin_length_m(10);
  bad.mutable_soil()->set_bin_width_m(5);
  EXPECT_EQ(field_of(bad), "soil.particle_diameter_m");
}

TEST(Spec, MalformedStlIsRefused) {
  EXPECT_THROW(furrow::spec::check_stl("solid x\nfacet normal 0 0 1\nouter loop\n", "stl"),
               InvalidSpec);
  EXPECT_THROW(furrow::spec::check_stl(std::string(100, '\x01'), "stl"), InvalidSpec);
  const std::string ok =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid t\n";
  EXPECT_EQ(furrow::spec::check_stl(ok, "stl"), 1);
  std::string binary(84 + 50, '\0');
  binary[80] = 1;
  // An all-zero binary STL parses but has no surface (issue 17: it used to fail on the worker).
  try {
    furrow::spec::check_stl(binary, "tools[0].mesh.stl");
    ADD_FAILURE() << "an all-zero STL was accepted";
  } catch (const InvalidSpec& e) {
    EXPECT_EQ(e.field(), "tools[0].mesh.stl");
    EXPECT_NE(std::string(e.what()).find("degenerate"), std::string::npos) << e.what();
  }
  // The same triangle as the ASCII one (vertices after the 12-byte normal).
  const float tri[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::memcpy(binary.data() + 84 + 12, tri, sizeof tri);
  EXPECT_EQ(furrow::spec::check_stl(binary, "stl"), 1);
  const std::string line =  // its three vertices on one line: zero area
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\n"
      "endloop\nendfacet\nendsolid t\n";
  EXPECT_THROW(furrow::spec::check_stl(line, "stl"), InvalidSpec);
  binary.pop_back();  // truncated: neither binary nor ASCII
  EXPECT_THROW(furrow::spec::check_stl(binary, "stl"), InvalidSpec);
}

// One dataset reader (docs/datasets.md): the file the CLI sends is the loop's reading of it,
// mean rows, soils, notes and comments included, and it comes back to the loop unchanged.
TEST(Spec, DatasetFileIsTheDocumentedFormatEndToEnd) {
  const std::string csv =
      "# soil bin, 2019\n"
      "row_id,tool,soil,gang_deg,tilt_deg,depth_m,speed_m_s,output,value,sd,se,count,note\n"
      "a,disc,,10,0,0.0375,2.22,draft_n,120,10,,5,\n"
      "a,disc,,10,0,0.0375,2.22,vertical_n,80,8,,5,\"plate, calibrated\"\n"
      "tilts,disc,,10,0;10;20,0.0375,2.22,draft_n,18,,,,mean over tilts\n"
      "hoe,hoe/single_shoot_spread,clay,0,0,0.038,2.22,throw_total_m,0.2124,,0.01,,\n";
  std::istringstream in(csv);
  const auto loop_ds = furrow::loop::read_dataset_csv(in, "m.csv", "m");
  const auto d = furrow::spec::to_proto(loop_ds);
  EXPECT_NO_THROW(furrow::spec::validate_dataset(d));
  ASSERT_EQ(d.rows_size(), 3);
  EXPECT_EQ(d.name(), "m");
  ASSERT_EQ(d.comments_size(), 1);
  EXPECT_EQ(d.comments(0), "soil bin, 2019");
  EXPECT_EQ(d.rows(0).row_id(), "a");
  EXPECT_EQ(d.rows(0).measurements_size(), 2);
  EXPECT_EQ(d.rows(0).measurements(1).note(), "plate, calibrated");
  EXPECT_EQ(d.rows(0).measurements(0).count(), 5);
  EXPECT_EQ(d.rows(1).mean_over_size(), 3);
  EXPECT_FALSE(d.rows(1).has_point());
  EXPECT_EQ(d.rows(1).mean_over(2).tilt_angle_deg(), 20);
  EXPECT_EQ(d.rows(2).tool(), "single_shoot_spread");
  EXPECT_EQ(d.rows(2).soil(), "clay");
  EXPECT_EQ(d.rows(2).measurements(0).standard_error(), 0.01);
  // A validation study simulates every point of every row: 1 + 3 + 1 runs.
  const auto runs = furrow::spec::dataset_runs(d);
  ASSERT_EQ(runs.size(), 5u);
  EXPECT_EQ(runs[3].row, 1);
  EXPECT_EQ(runs[3].point, 2);
  // And back to the loop: the same rows, points and measurements as the file read directly.
  const auto back = furrow::spec::to_loop(d);
  ASSERT_EQ(back.rows.size(), loop_ds.rows.size());
  for (std::size_t i = 0; i < back.rows.size(); ++i) {
    const auto &x = back.rows[i], &y = loop_ds.rows[i];
    EXPECT_EQ(x.id, y.id);
    ASSERT_EQ(x.points.size(), y.points.size());
    for (std::size_t k = 0; k < x.points.size(); ++k) {
      EXPECT_EQ(x.points[k].tool, y.points[k].tool);
      EXPECT_EQ(x.points[k].soil, y.points[k].soil);
      EXPECT_EQ(x.points[k].tilt_deg, y.points[k].tilt_deg);
      EXPECT_EQ(x.points[k].depth_m, y.points[k].depth_m);
    }
    for (std::size_t o = 0; o < furrow::loop::kOutputCount; ++o) {
      ASSERT_EQ(x.measured[o].has_value(), y.measured[o].has_value()) << i << " " << o;
      if (!x.measured[o]) continue;
      EXPECT_EQ(x.measured[o]->value, y.measured[o]->value);
      EXPECT_EQ(x.measured[o]->sd, y.measured[o]->sd);
      EXPECT_EQ(x.measured[o]->standard_error, y.measured[o]->standard_error);
      EXPECT_EQ(x.measured[o]->count, y.measured[o]->count);
      EXPECT_EQ(x.measured[o]->note, y.measured[o]->note);
    }
  }
  // The old fixed header is refused by the reader, naming the column it does not know.
  std::istringstream old("tool,gang_angle_deg,tilt_angle_deg,depth_m,speed_m_s,output,value\n");
  EXPECT_THROW(furrow::loop::read_dataset_csv(old, "old.csv", "old"), furrow::loop::DatasetError);
}

// A mean row gives its points in mean_over only, two or more; a row_id names one row; two named
// rows may share a point (the study's two PFC values for its shared point).
TEST(Spec, DatasetMeanRowsAndRowIdsAreChecked) {
  furrow::v1::Dataset d;
  d.set_name("pfc");
  auto* r = d.add_rows();
  r->set_tool("disc");
  r->set_row_id("tilt_study");
  auto* p = r->mutable_point();
  p->set_gang_angle_deg(10);
  p->set_depth_m(0.0375);
  p->set_speed_m_s(2.22);
  auto* m = r->add_measurements();
  m->set_output("vertical_n");
  m->set_value(13.71);
  *d.add_rows() = *r;
  d.mutable_rows(1)->set_row_id("gang_study");
  d.mutable_rows(1)->mutable_measurements(0)->set_value(21.25);
  EXPECT_NO_THROW(furrow::spec::validate_dataset(d));
  auto refused = [](const furrow::v1::Dataset& bad, const std::string& field) {
    try {
      furrow::spec::validate_dataset(bad);
      ADD_FAILURE() << "accepted; expected a refusal naming " << field;
    } catch (const InvalidSpec& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  auto same_id = d;
  same_id.mutable_rows(1)->set_row_id("tilt_study");
  refused(same_id, "dataset.rows[1].row_id");
  auto unnamed = d;
  unnamed.mutable_rows(0)->clear_row_id();
  unnamed.mutable_rows(1)->clear_row_id();
  refused(unnamed, "dataset.rows[1].measurements[0].output");
  auto both = d;
  *both.mutable_rows(0)->add_mean_over() = *p;
  *both.mutable_rows(0)->add_mean_over() = *p;
  refused(both, "dataset.rows[0].point");
  auto one = d;
  one.mutable_rows(0)->clear_point();
  *one.mutable_rows(0)->add_mean_over() = *p;
  refused(one, "dataset.rows[0].mean_over");
  auto far = d;
  far.mutable_rows(0)->clear_point();
  *far.mutable_rows(0)->add_mean_over() = *p;
  far.mutable_rows(0)->add_mean_over()->set_depth_m(5);
  refused(far, "dataset.rows[0].mean_over[1].depth_m");
  auto soil = d;
  soil.mutable_rows(0)->set_soil("loam");
  refused(soil, "dataset.rows[0].soil");
}

}  // namespace

// Names are plain text: control characters, terminal escapes, bidirectional overrides and
// broken UTF-8 are refused naming the field; a repeated axis value, an unknown dataset tool and
// a second value for one output at one point too; an error never echoes a huge value back.
TEST(Spec, BadStringsAndRepeatsAreRefusedByField) {
  const auto s = furrow::spec::parse_study(kSweep);
  struct Case {
    const char* what;
    std::string name;
  };
  const Case bad_names[] = {
      {"NUL", std::string("gang\0sweep", 10)},
      {"ANSI escape", "gang \x1b[31mred\x1b[0m"},
      {"OSC title", "gang \x1b]0;owned\x07"},
      {"right-to-left override",
       "gang \xe2\x80\xae"
       "txt.exe"},
      {"isolate", "gang \xe2\x81\xa6x\xe2\x81\xa9"},
      {"C1 control",
       "gang \xc2\x9b"
       "31m"},
      {"broken UTF-8", "gang \xff"},
      {"overlong UTF-8", "gang \xc0\xaf"},
      {"truncated UTF-8", "gang \xe2\x80"},
      {"newline", "gang\nsweep"},
      {"201 bytes", std::string(201, 'g')},
  };
  for (const Case& c : bad_names) {
    auto bad = s;
    bad.set_name(c.name);
    EXPECT_EQ(field_of(bad), "name") << c.what;
  }
  auto good = s;
  good.set_name(
      "Gang sweep \xe2\x80\x93 Stra\xc3\x9f"
      "e, 10\xc2\xb0");  // en dash, sharp s, degree
  EXPECT_NO_THROW(furrow::spec::validate_study(good));

  auto bad = s;
  bad.mutable_grid()->add_gang_angle_deg(10);  // [0, 10, 20, 10]
  EXPECT_EQ(field_of(bad), "grid.gang_angle_deg[3]");

  bad = s;
  bad.mutable_soil()->set_preset(std::string(1 << 20, 'x'));
  try {
    furrow::spec::validate_study(bad);
    FAIL() << "a 1 MiB preset was accepted";
  } catch (const InvalidSpec& e) {
    EXPECT_EQ(e.field(), "soil.preset");
    EXPECT_LT(std::string(e.what()).size(), 300u) << "the error echoes the whole value";
  }

  furrow::v1::Dataset d;
  d.set_name("bin 2025");
  auto* row = d.add_rows();
  row->set_tool("disc");
  row->mutable_point()->set_gang_angle_deg(10);
  row->mutable_point()->set_depth_m(0.0375);
  row->mutable_point()->set_speed_m_s(2.22);
  auto* m = row->add_measurements();
  m->set_output("draft_n");
  m->set_value(18);
  EXPECT_NO_THROW(furrow::spec::validate_dataset(d));
  auto dd = d;
  dd.mutable_rows(0)->set_tool("spaceship");
  try {
    furrow::spec::validate_dataset(dd);
    FAIL() << "an unknown tool was accepted";
  } catch (const InvalidSpec& e) {
    EXPECT_EQ(e.field(), "dataset.rows[0].tool");
  }
  dd = d;
  *dd.add_rows() = d.rows(0);  // the same output at the same point again
  try {
    furrow::spec::validate_dataset(dd);
    FAIL() << "two values for one output at one point were accepted";
  } catch (const InvalidSpec& e) {
    EXPECT_EQ(e.field(), "dataset.rows[1].measurements[0].output");
  }
  dd = d;
  dd.set_name(
      "bin \xe2\x80\xae"
      "2025");
  try {
    furrow::spec::validate_dataset(dd);
    FAIL() << "a bidi override in a dataset name was accepted";
  } catch (const InvalidSpec& e) {
    EXPECT_EQ(e.field(), "dataset.name");
  }
}

// The tool fits its bin at every grid point, checked at submit by the worker's own placement
// (furrow/scenarios/placement.h, issue 17): the test fidelity's bed is 0.07 m deep and its bin
// 0.24 x 0.30 m; the coarse fidelity's the study's 0.4 x 0.6 m and 0.1 m.
TEST(Spec, TheToolMustFitItsBinAtEveryGridPoint) {
  furrow::v1::RunSpec run;
  run.set_fidelity(furrow::v1::FIDELITY_TEST);
  run.mutable_soil()->set_preset("sandy_loam");
  run.mutable_tool()->mutable_disc();
  run.mutable_point()->set_gang_angle_deg(10);
  run.mutable_point()->set_depth_m(0.0375);
  run.mutable_point()->set_speed_m_s(2.22);
  EXPECT_NO_THROW(furrow::spec::validate_run(run));
  auto refused = [](const furrow::v1::RunSpec& r) -> std::pair<std::string, std::string> {
    try {
      furrow::spec::validate_run(r);
    } catch (const InvalidSpec& e) {
      return {e.field(), e.what()};
    }
    return {"", "accepted"};
  };
  // 75 mm: deeper than the test bed (the study's depth sweep's end), not the coarse one.
  auto deep = run;
  deep.mutable_point()->set_depth_m(0.075);
  auto [field, what] = refused(deep);
  EXPECT_EQ(field, "run.point.depth_m") << what;
  EXPECT_NE(what.find("(0, 0.07) m"), std::string::npos) << what;
  EXPECT_NE(what.find("at fidelity test (bin 0.24 x 0.3 m, bed 0.07 m deep)"), std::string::npos)
      << what;
  deep.set_fidelity(furrow::v1::FIDELITY_COARSE);
  EXPECT_NO_THROW(furrow::spec::validate_run(deep));
  // A disc at 45 deg and 65 mm spans 0.18 m across travel off the bin's centre line: wider than
  // the 0.24 m bin allows; a 0.4 m bin holds it.
  auto wide = run;
  wide.mutable_point()->set_gang_angle_deg(45);
  wide.mutable_point()->set_depth_m(0.065);
  std::tie(field, what) = refused(wide);
  EXPECT_EQ(field, "run.soil.bin_width_m") << what;
  EXPECT_NE(what.find("outside the bin"), std::string::npos) << what;
  wide.mutable_soil()->set_bin_width_m(0.4);
  EXPECT_NO_THROW(furrow::spec::validate_run(wide));
  // The disc's 0.2 m chord at 37.5 mm leaves no steady window in a 0.15 m bin.
  auto shorter = run;
  shorter.mutable_soil()->set_bin_length_m(0.15);
  std::tie(field, what) = refused(shorter);
  EXPECT_EQ(field, "run.soil.bin_length_m") << what;
  EXPECT_NE(what.find("too short"), std::string::npos) << what;
  // A hoe opener and a blade are placed too; a blade deeper than the test bed is refused.
  auto hoe = run;
  hoe.mutable_tool()->mutable_hoe()->set_preset("single_shoot_spread");
  EXPECT_NO_THROW(furrow::spec::validate_run(hoe));
  auto blade = run;
  blade.mutable_tool()->mutable_blade()->set_width_m(0.06);
  blade.mutable_point()->set_depth_m(0.08);
  EXPECT_EQ(refused(blade).first, "run.point.depth_m");
  // A disc tilted 20 deg about its centre (the default pivot) rises 9.2 mm: set at 5 mm it would
  // leave the soil; about its lowest point it stays at 5 mm. An unknown pivot is named.
  auto lifted = run;
  lifted.mutable_point()->set_tilt_angle_deg(20);
  lifted.mutable_point()->set_depth_m(0.005);
  std::tie(field, what) = refused(lifted);
  EXPECT_EQ(field, "run.point.depth_m") << what;
  EXPECT_NE(what.find("tilt_pivot"), std::string::npos) << what;
  lifted.mutable_tool()->mutable_disc()->set_tilt_pivot("lowest_point");
  EXPECT_NO_THROW(furrow::spec::validate_run(lifted));
  lifted.mutable_tool()->mutable_disc()->set_tilt_pivot("hub");
  std::tie(field, what) = refused(lifted);
  EXPECT_EQ(field, "run.tool.disc.tilt_pivot") << what;
  EXPECT_NE(what.find("centre, lowest_point"), std::string::npos) << what;
  // The vane turns inside its can: a can no wider than the blades is refused.
  auto vane = run;
  vane.mutable_tool()->mutable_vane()->set_can_radius_m(0.1);
  EXPECT_NO_THROW(furrow::spec::validate_run(vane));
  vane.mutable_tool()->mutable_vane()->set_can_radius_m(0.03);  // blades 16.5 mm: 33 mm across
  std::tie(field, what) = refused(vane);
  EXPECT_EQ(field, "run.tool.vane.can_radius_m") << what;
}

// Every study the project ships (the demo, the reproduction's studies) is accepted at submit at
// every grid point: a shipped study that the bin check refuses would fail for its users.
TEST(Spec, EveryShippedStudyFitsItsBins) {
  const char* root = std::getenv("FURROW_SOURCE_DIR");
  ASSERT_NE(root, nullptr) << "FURROW_SOURCE_DIR is set by ctest";
  std::vector<std::filesystem::path> files = {std::filesystem::path(root) / "deploy/local/demo-study.yaml"};
  for (const auto& e :
       std::filesystem::directory_iterator(std::filesystem::path(root) / "docs/reproduction/studies"))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  ASSERT_GT(files.size(), 10u);
  for (const auto& f : files) {
    const auto study = furrow::spec::parse_study_file(f.string());
    if (study.kind() == furrow::v1::STUDY_KIND_VALIDATION || study.kind() == furrow::v1::STUDY_KIND_LOOP)
      continue;  // their points come from a dataset
    const auto runs = furrow::spec::expand(study);
    for (std::size_t i = 0; i < runs.size(); ++i) {
      try {
        furrow::spec::validate_run(runs[i], "runs[" + std::to_string(i) + "]");
      } catch (const InvalidSpec& e) {
        ADD_FAILURE() << f.filename() << ": " << e.what();
      }
    }
  }
}
