// The opener generator makes closed, outward meshes with the study's dimensions, and the
// engine's mesh wall accepts them.
#include "furrow/scenarios/hoe.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "furrow/dem/mesh_io.h"

namespace furrow::scenarios {
namespace {

double span_x(const std::vector<dem::Triangle>& t, double z_max) {
  double lo = 0, hi = 0;
  for (const auto& tri : t)
    for (const dem::Vec3& v : {tri.a, tri.b, tri.c})
      if (v.z <= z_max) {
        lo = std::min(lo, v.x);
        hi = std::max(hi, v.x);
      }
  return hi - lo;
}

TEST(Hoe, PresetsAreClosedOutwardAndLoad) {
  for (const std::string& name : hoe_preset_names()) {
    const OpenerGeometry g = build_opener(hoe_preset(name));
    const MeshCheck m = check_closed_outward(g.triangles);
    EXPECT_TRUE(m.closed) << name << " open edges " << m.open_edges;
    EXPECT_TRUE(m.outward) << name;
    EXPECT_GT(m.volume_m3, 0) << name;
    EXPECT_NO_THROW(dem::make_mesh(g.triangles)) << name;
    EXPECT_FALSE(g.assumptions.empty());
  }
}

TEST(Hoe, WorkingWidthsFromGeometryMd) {
  // Single shoot spread: total working width 101.6 mm (25.4 + 2 x 38 = 101.4 as given in parts).
  const OpenerGeometry spread = build_opener(hoe_preset("single_shoot_spread"));
  EXPECT_NEAR(spread.working_width_m, 0.1014, 1e-9);
  EXPECT_NEAR(span_x(spread.triangles, 0.02), 0.1014, 1e-9);
  // Side band: 19 mm point + one 38.1 mm wing, asymmetric.
  const OpenerGeometry band = build_opener(hoe_preset("double_shoot_side_band"));
  EXPECT_NEAR(span_x(band.triangles, 0.02), 0.019 + 0.0381, 1e-9);
}

TEST(Hoe, FlippedShellIsDetected) {
  std::vector<dem::Triangle> t = build_opener(hoe_preset("triple_shoot")).triangles;
  ASSERT_TRUE(check_closed_outward(t).outward);
  for (std::size_t i = 0; i < 12; ++i) std::swap(t[i].b, t[i].c);  // the point, inside out
  EXPECT_FALSE(check_closed_outward(t).outward);
  t.pop_back();
  EXPECT_FALSE(check_closed_outward(t).closed);
}

TEST(Hoe, StlRoundTrip) {
  const OpenerGeometry g = build_opener(hoe_preset("double_shoot_paired_row"));
  const std::string stl = to_stl(g.triangles, "paired_row", 0.001);
  const std::vector<dem::Triangle> back = dem::parse_stl(stl, 0.001);
  ASSERT_EQ(back.size(), g.triangles.size());
  EXPECT_TRUE(check_closed_outward(back).closed);
  EXPECT_NEAR(check_closed_outward(back).volume_m3, check_closed_outward(g.triangles).volume_m3,
              1e-9);
}

TEST(Hoe, BadInputNamesTheField) {
  HoeTool h = hoe_preset("triple_shoot");
  h.rake_deg = 120;
  try {
    build_opener(h);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rake_deg"), std::string::npos);
  }
}

}  // namespace
}  // namespace furrow::scenarios
