// The dataset CSV format: parsing, errors that name line and column, the shipped datasets, and
// the effect registry's table.
#include <gtest/gtest.h>

#include <fstream>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "furrow/loop/dataset.h"
#include "furrow/loop/effects.h"

namespace furrow::loop {
namespace {

const char* kHeader =
    "row_id,tool,soil,gang_deg,tilt_deg,depth_m,speed_m_s,output,value,sd,se,count,note\n";

Dataset parse(const std::string& text) {
  std::istringstream in(text);
  return read_dataset_csv(in, "test.csv", "test");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const DatasetError& e) {
    return e.what();
  }
  return "";
}

TEST(DatasetCsv, ParsesRowsOutputsAndUncertainties) {
  const auto ds = parse(std::string("# a comment\n") + kHeader +
                        "a,disc,s,10,0,0.0375,2.22,draft_n,18,3,,4,\"x, y\"\n"
                        "a,disc,s,10,0,0.0375,2.22,vertical_n,21,,1.5,,\n"
                        "b,disc,s,10,0;10;20,0.0375,2.22,draft_n,17,,,,\n");
  ASSERT_EQ(ds.rows.size(), 2u);
  EXPECT_EQ(ds.comments.front(), "a comment");
  EXPECT_EQ(ds.observation_count(), 3u);
  const auto& a = ds.rows[0];
  const auto& draft = *a.measured[static_cast<std::size_t>(Output::kDraft)];
  EXPECT_EQ(draft.value, 18);
  EXPECT_EQ(draft.note, "x, y");
  EXPECT_DOUBLE_EQ(*measurement_uncertainty(draft), 3 / std::sqrt(4.0));  // sd / sqrt(count)
  EXPECT_DOUBLE_EQ(*measurement_uncertainty(*a.measured[1]), 1.5);        // se wins
  ASSERT_EQ(ds.rows[1].points.size(), 3u);                                // a mean over three tilts
  EXPECT_EQ(ds.rows[1].points[2].tilt_deg, 20);
  EXPECT_EQ(ds.rows[1].points[2].gang_deg, 10);
  EXPECT_FALSE(measurement_uncertainty(*ds.rows[1].measured[0]).has_value());
}

TEST(DatasetCsv, ErrorsNameLineAndColumn) {
  const std::string h = kHeader;
  EXPECT_EQ(error_of(h + "a,disc,s,10,0,abc,2.22,draft_n,18,,,,\n"),
            "test.csv:2: column 'depth_m': 'abc' is not a number");
  EXPECT_NE(
      error_of(h + "a,disc,s,10,0,2.5,2.22,draft_n,18,,,,\n")
          .find("test.csv:2: column 'depth_m': value 2.5 is outside the allowed range [0, 1] m"),
      std::string::npos);
  const auto unknown_output = error_of(h + "\n\na,disc,s,10,0,0.03,2.22,drag,18,,,,\n");
  EXPECT_NE(unknown_output.find("test.csv:4: column 'output': unknown output 'drag'"),
            std::string::npos);
  EXPECT_NE(unknown_output.find("draft_n, vertical_n"), std::string::npos);
  EXPECT_NE(error_of("row_id,tool,depth\n").find("column 'depth': unknown column (column 3)"),
            std::string::npos);
  EXPECT_NE(error_of("row_id,tool,gang_deg,tilt_deg,depth_m,speed_m_s,output\n")
                .find("column 'value': required column missing"),
            std::string::npos);
  EXPECT_NE(error_of(h + "a,disc,s,10,0,0.03,2.22,draft_n,18,,,,\n"
                         "a,disc,s,20,0,0.03,2.22,vertical_n,18,,,,\n")
                .find("test.csv:3: column 'row_id': row 'a' was given a different operating "
                      "point on line 2"),
            std::string::npos);
  EXPECT_NE(error_of(h + "a,disc,s,10,0,0.03,2.22,draft_n,18,,,,\n"
                         "a,disc,s,10,0,0.03,2.22,draft_n,19,,,,\n")
                .find("already has a value for draft_n"),
            std::string::npos);
  EXPECT_NE(error_of(h + "a,disc,s,10,0,0.03,2.22,draft_n,18,,0,,\n").find("column 'se'"),
            std::string::npos);
  EXPECT_NE(error_of(h + "a,disc,s,10,0,0.03,2.22,draft_n,18,,,2.5,\n")
                .find("column 'count': '2.5' is not a whole number"),
            std::string::npos);
  EXPECT_NE(error_of(h + "a,disc,s,10,0;10,0.03;0.04;0.05,2.22,draft_n,18,,,,\n")
                .find("lists of operating variables must all have the same length"),
            std::string::npos);
  EXPECT_NE(error_of(h + "a,disc,s,10,0,0.03,2.22,draft_n,18,,,\n").find("has 12 fields"),
            std::string::npos);
  EXPECT_NE(error_of(h).find("no data lines"), std::string::npos);
}

// The study's measurements ship as datasets; they must parse and hold what docs/datasets.md says.
TEST(ShippedDatasets, ParseAndHoldTheStudysNumbers) {
  const char* src = std::getenv("FURROW_SOURCE_DIR");
  ASSERT_NE(src, nullptr) << "FURROW_SOURCE_DIR is set by furrow_test()";
  const std::string dir = std::string(src) + "/datasets/";
  const auto disc = read_dataset_file(dir + "disc_soilbin_tilt_mean.csv");
  ASSERT_EQ(disc.rows.size(), 1u);
  EXPECT_EQ(disc.rows[0].points.size(), 3u);  // mean over tilts 0, 10, 20
  EXPECT_EQ(disc.rows[0].measured[0]->value, 18);
  EXPECT_EQ(disc.rows[0].measured[1]->value, 21);
  const auto hoe = read_dataset_file(dir + "hoe_field_table3.csv");
  ASSERT_EQ(hoe.rows.size(), 3u);
  double mean = 0;
  for (const auto& r : hoe.rows) mean += r.measured[3]->value / 3;
  EXPECT_NEAR(mean, 0.2124, 5e-5);  // Table 3 average 212.4 mm (rounded to 0.1 mm)
  const auto vane = read_dataset_file(dir + "hoe_field_vane_torque.csv");
  ASSERT_EQ(vane.rows.size(), 3u);
  EXPECT_EQ(vane.rows[0].measured[7]->value, 2.22);
  // The study's PFC tables (simulated, not measured): 19 numbers in 8 rows at 7 points, with the shared
  // point's two vertical forces kept as two rows.
  const auto pfc = read_dataset_file(dir + "study_pfc_disc.csv");
  ASSERT_EQ(pfc.rows.size(), 8u);
  EXPECT_EQ(pfc.observation_count(), 19u);
  EXPECT_NE(pfc.comments.front().find("SIMULATED, NOT MEASURED"), std::string::npos);
  EXPECT_EQ(pfc.rows[0].measured[0]->value, 19.1);   // tilt 0: draft
  EXPECT_EQ(pfc.rows[0].measured[1]->value, 13.71);  // tilt 0: vertical
  EXPECT_EQ(pfc.rows[5].measured[1]->value, 28.39);  // gang 30: vertical
  EXPECT_EQ(pfc.rows[7].measured[2]->value, 116.49);  // depth 75 mm: lateral
  // The hoes' PFC numbers: 14 in four rows, one per opener.
  const auto hoes = read_dataset_file(dir + "study_pfc_hoe.csv");
  ASSERT_EQ(hoes.rows.size(), 4u);
  EXPECT_EQ(hoes.observation_count(), 14u);
  EXPECT_NE(hoes.comments.front().find("SIMULATED, NOT MEASURED"), std::string::npos);
  EXPECT_EQ(hoes.rows[0].points[0].tool, "hoe/single_shoot_spread");
  EXPECT_EQ(hoes.rows[0].measured[1]->value, 87.19);   // single shoot spread: vertical
  EXPECT_EQ(hoes.rows[1].measured[0]->value, 287.16);  // side band: draft
  EXPECT_EQ(hoes.rows[3].measured[6]->value, 0.14046);  // triple shoot: throw height
}

TEST(EffectRegistry, TableIsConsistent) {
  const scenarios::Effects neutral;
  ASSERT_GE(effect_registry().size(), 6u);
  for (const auto& e : effect_registry()) {
    SCOPED_TRACE(std::string(e.name));
    EXPECT_LE(e.min, e.neutral);
    EXPECT_GE(e.max, e.neutral);
    EXPECT_GT(e.fd_step, 0);
    const double ref = e.is_switch ? e.reference : e.neutral;
    EXPECT_LE(ref + 2 * e.fd_step, e.max);  // both linearity steps inside the range
    if (!e.is_switch) {
      // The neutral value reproduces the baseline model's Effects exactly.
      const auto n = effects_with(e, e.neutral);
      EXPECT_EQ(n.rolling_resistance, neutral.rolling_resistance);
      EXPECT_EQ(n.tool_friction_factor, neutral.tool_friction_factor);
      EXPECT_EQ(n.tool_adhesion_pa, neutral.tool_adhesion_pa);
      EXPECT_EQ(n.free_rolling_disc, neutral.free_rolling_disc);
      EXPECT_EQ(n.strength_depth_gradient_per_m, neutral.strength_depth_gradient_per_m);
      EXPECT_EQ(n.rate_damping_per_m_s, neutral.rate_damping_per_m_s);
      EXPECT_EQ(n.bond_radius_factor, neutral.bond_radius_factor);
    }
    EXPECT_EQ(&find_effect(e.name), &e);
  }
  const auto on = effects_with(find_effect("free_rolling_disc"), 0.3);
  EXPECT_TRUE(on.free_rolling_disc);
  EXPECT_EQ(on.bearing_torque_nm, 0.3);
  // The loop tries the effects when no candidates are named; unstated inputs only when named.
  const auto defaults = default_candidates();
  EXPECT_EQ(std::count(defaults.begin(), defaults.end(), "bond_radius"), 0);
  EXPECT_EQ(find_effect("bond_radius").kind, CandidateKind::kUnstatedInput);
  EXPECT_EQ(effects_with(find_effect("bond_radius"), 0.7).bond_radius_factor, 0.7);
  for (const auto& e : effect_registry()) {
    if (e.kind == CandidateKind::kEffect) {
      EXPECT_EQ(std::count(defaults.begin(), defaults.end(), std::string(e.name)), 1) << e.name;
    }
  }
}

// docs/loop.md's registry table is the registry's own rendering (registry_markdown): a row
// changed in the effect table and not in the docs, or the other way round, fails here.
TEST(EffectRegistry, TheDocsTableIsTheRegistry) {
  const char* src = std::getenv("FURROW_SOURCE_DIR");
  ASSERT_NE(src, nullptr) << "FURROW_SOURCE_DIR is set by furrow_test()";
  std::ifstream in(std::string(src) + "/docs/loop.md");
  ASSERT_TRUE(in) << "docs/loop.md";
  std::string line, table;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("| name | Effects field |", 0) == 0) inside = true;
    if (inside && line.rfind("|", 0) != 0) break;
    if (inside) table += line + "\n";
  }
  EXPECT_EQ(table, registry_markdown())
      << "replace the table in docs/loop.md (\"The effect registry\") with:\n"
      << registry_markdown();
}

TEST(EffectRegistry, UnknownNameListsValidNames) {
  try {
    find_effect("moisture");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown effect 'moisture'"), std::string::npos);
    for (const auto& x : effect_registry()) EXPECT_NE(what.find(x.name), std::string::npos);
  }
}

}  // namespace
}  // namespace furrow::loop
