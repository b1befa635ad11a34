// Disturbance pictures from a synthetic displaced-particle set whose disturbed cells are known by
// construction: the raster (scenarios/pictures.h), the particle sections (scenarios/sections.h),
// and their conversion into the RunSummary (worker/summary_pictures.cpp), which the pages draw.
// Exact counts:
// every particle sits at a cell centre, so no particle is near a cell edge and nothing depends on
// rounding.
#include "furrow/scenarios/pictures.h"
#include "furrow/scenarios/sections.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "furrow/v1/study_service.pb.h"
#include "summary_pictures.h"
#include "xml_check.h"

namespace {

using furrow::scenarios::Snapshot;
namespace sc = furrow::scenarios;
namespace v1 = furrow::v1;

constexpr double kCell = 0.005, kR = 0.0025, kThreshold = 0.005;
constexpr int kNx = 12, kNy = 20;  // a 60 mm x 100 mm patch of bin, x in [-30, 30) mm

// Two layers of particles, one per column per layer, at cell centres.
struct Bed {
  Snapshot before, after;
  std::size_t index(int ix, int iy, int layer) const {
    return static_cast<std::size_t>((layer * kNy + iy) * kNx + ix);
  }
};

Bed lattice() {
  Bed b;
  for (int layer = 0; layer < 2; ++layer)
    for (int iy = 0; iy < kNy; ++iy)
      for (int ix = 0; ix < kNx; ++ix) {
        b.before.positions.push_back(
            {-0.03 + (ix + 0.5) * kCell, (iy + 0.5) * kCell, kR + layer * 2 * kR});
        b.before.radii.push_back(kR);
      }
  b.after = b.before;
  return b;
}

// The known disturbance: top particles of columns ix 3..5, iy 2..9 lifted 8 mm (24 cells);
// a bottom particle at (8, 15) pushed down 6 mm (disturbed but covered: not seen from above);
// a top particle at (10, 4) lifted 4 mm (below the threshold: not disturbed).
Bed disturbed_bed() {
  Bed b = lattice();
  for (int ix = 3; ix <= 5; ++ix)
    for (int iy = 2; iy <= 9; ++iy) b.after.positions[b.index(ix, iy, 1)].z += 0.008;
  b.after.positions[b.index(8, 15, 0)].z -= 0.006;
  b.after.positions[b.index(10, 4, 1)].z += 0.004;
  return b;
}

sc::TopView raster(const Bed& b) {
  const auto moved = sc::disturbed(b.before, b.after, kThreshold);
  return sc::top_view(b.before, b.after, moved, -0.03, 0.03, 0.0, kNy * kCell, kCell);
}

TEST(TopViewRaster, KnownDisturbedCellsFromSyntheticParticles) {
  const Bed b = disturbed_bed();
  const sc::TopView t = raster(b);
  ASSERT_EQ(t.nx, kNx);
  ASSERT_EQ(t.ny, kNy);
  EXPECT_EQ(t.disturbed_cells(), 24);
  for (int iy = 0; iy < kNy; ++iy)
    for (int ix = 0; ix < kNx; ++ix) {
      const auto k = static_cast<std::size_t>(iy * kNx + ix);
      const bool lifted = ix >= 3 && ix <= 5 && iy >= 2 && iy <= 9;
      EXPECT_EQ(t.top_disturbed[k], lifted ? 1 : 0) << ix << "," << iy;
      // Two particles per column: one of two disturbed in the lifted and the covered cells.
      const bool covered = ix == 8 && iy == 15;
      EXPECT_FLOAT_EQ(t.disturbed_fraction[k], lifted || covered ? 0.5f : 0.0f) << ix << "," << iy;
      // Rise = top after - top before: 8 mm where lifted, 4 mm at (10, 4), 0 elsewhere (the
      // covered particle moved down under an unmoved top).
      const double rise = lifted ? 0.008 : (ix == 10 && iy == 4 ? 0.004 : 0.0);
      EXPECT_NEAR(t.surface_rise_m[k], rise, 1e-6) << ix << "," << iy;  // float storage
    }
}

TEST(TopViewRaster, BinsByFinalPositionSeenFromAbove) {
  // A top particle thrown sideways by one cell lands in the neighbouring column, on top of it:
  // that column now shows disturbed soil, and the column it left shows its bottom particle.
  Bed b = lattice();
  b.after.positions[b.index(2, 2, 1)].x += kCell;  // to the centre of column 3
  b.after.positions[b.index(2, 2, 1)].z += 0.01;   // above that column's own top particle
  const sc::TopView t = raster(b);
  EXPECT_EQ(t.disturbed_cells(), 1);
  EXPECT_EQ(t.top_disturbed[2 * kNx + 3], 1);
  EXPECT_EQ(t.top_disturbed[2 * kNx + 2], 0);
  EXPECT_NEAR(t.surface_rise_m[2 * kNx + 2], -2 * kR, 1e-6);  // lost its top particle
}

TEST(TopViewRaster, RejectsBadCellSize) {
  const Bed b = lattice();
  const auto moved = sc::disturbed(b.before, b.after, kThreshold);
  EXPECT_THROW(sc::top_view(b.before, b.after, moved, -0.03, 0.03, 0, 0.1, 0.0),
               std::invalid_argument);
  EXPECT_THROW(sc::top_view(b.before, b.after, moved, -0.03, 0.03, 0, 0.1, 1e-6),
               std::invalid_argument);  // 6e3 x 1e5 cells: a unit mistake, not a picture
}

// Column ix = 4's and row iy = 15's centre lines: neighbouring centres lie a whole cell away, so
// a slab of half a cell either side holds exactly that column's (row's) particles.
constexpr double kColumn4X = -0.03 + 4.5 * kCell, kRow15Y = 15.5 * kCell;

TEST(ParticleSection, HoldsExactlyTheSlabsParticlesWithTheirFlags) {
  const Bed b = disturbed_bed();
  const auto moved = sc::disturbed(b.before, b.after, kThreshold);
  // Along travel through column 4: its 20 rows x 2 layers; lifted top particles at iy 2..9.
  const sc::ParticleSection along = sc::particle_section(b.after, moved, 0, kColumn4X, kCell / 2);
  ASSERT_EQ(along.u_m.size(), 2u * kNy);
  int flagged = 0;
  for (std::size_t k = 0; k < along.u_m.size(); ++k) {
    flagged += along.disturbed[k];
    EXPECT_NEAR(along.r_m[k], kR, 1e-9);
    const int iy = static_cast<int>(std::floor(along.u_m[k] / kCell));  // u is y here
    const bool top = along.z_m[k] > 2 * kR;
    EXPECT_EQ(along.disturbed[k], top && iy >= 2 && iy <= 9 ? 1 : 0) << iy;
  }
  EXPECT_EQ(flagged, 8);
  // Across the furrow through row 15: its 12 columns x 2 layers; only the covered bottom
  // particle at (8, 15) is disturbed, and u is x.
  const sc::ParticleSection across = sc::particle_section(b.after, moved, 1, kRow15Y, kCell / 2);
  ASSERT_EQ(across.u_m.size(), 2u * kNx);
  for (std::size_t k = 0; k < across.u_m.size(); ++k) {
    const bool covered = std::abs(across.u_m[k] - (-0.03 + 8.5 * kCell)) < 1e-6 &&
                         across.z_m[k] < 2 * kR;
    EXPECT_EQ(across.disturbed[k], covered ? 1 : 0) << across.u_m[k];
  }
  EXPECT_THROW(sc::particle_section(b.after, moved, 2, 0, kCell), std::invalid_argument);
  EXPECT_THROW(sc::particle_section(b.after, moved, 0, 0, 0), std::invalid_argument);
  EXPECT_THROW(sc::particle_section(b.after, {}, 0, 0, kCell), std::invalid_argument);
}

// A triangle the plane x = 0 cuts: edge a-b at (0, 0, 0), edge c-a at (0, 0.5, 0.5) (half-way).
const furrow::dem::Triangle kCrossingTriangle{{-1, 0, 0}, {1, 0, 0}, {1, 1, 1}};

TEST(ParticleSection, ToolOutlineIsWhereThePlaneCutsTheTriangles) {
  sc::ParticleSection s;
  s.plane_axis = 0;
  s.plane_m = 0;
  sc::add_tool_outline(s, {kCrossingTriangle, {{0.5, 0, 0}, {1, 0, 0}, {1, 1, 0}}});
  ASSERT_EQ(s.tool_segments_m.size(), 4u);  // the second triangle lies beside the plane
  // (u, z) pairs, in either order.
  const double a = s.tool_segments_m[0] + s.tool_segments_m[1];
  const double c = s.tool_segments_m[2] + s.tool_segments_m[3];
  EXPECT_NEAR(std::min(a, c), 0.0, 1e-7);
  EXPECT_NEAR(std::max(a, c), 1.0, 1e-7);
  // A closed disc (radius 0.15, thickness 5 mm) cut through its axis: the outline spans the
  // diameter, within the 72-gon's chord error R (1 - cos(pi / 72)), and the thickness.
  sc::ParticleSection d;
  d.plane_axis = 0;
  d.plane_m = 0;
  sc::add_tool_outline(d, sc::disc_outline_triangles(0.15, 0.1475, 0.005));
  ASSERT_FALSE(d.tool_segments_m.empty());
  double u_lo = 1, u_hi = -1, z_lo = 1, z_hi = -1;
  for (std::size_t k = 0; k < d.tool_segments_m.size(); k += 2) {
    u_lo = std::min(u_lo, double{d.tool_segments_m[k]});
    u_hi = std::max(u_hi, double{d.tool_segments_m[k]});
    z_lo = std::min(z_lo, double{d.tool_segments_m[k + 1]});
    z_hi = std::max(z_hi, double{d.tool_segments_m[k + 1]});
  }
  const double chord_error = 0.15 * (1 - std::cos(std::numbers::pi / 72));
  EXPECT_NEAR(u_hi, 0.15, chord_error + 1e-7);
  EXPECT_NEAR(u_lo, -0.15, chord_error + 1e-7);
  EXPECT_NEAR(z_lo, 0.0, 1e-7);
  EXPECT_NEAR(z_hi, 0.005, 1e-7);
}

v1::Run run_with_pictures() {
  const Bed b = disturbed_bed();
  sc::ScenarioResult r;
  r.top_view = raster(b);
  const auto prof = sc::surface_profiles(b.before, b.after, -0.03, 0.03, 0.0, kNy * kCell, kCell);
  r.profile_x_m = prof.x_m;
  r.profile_before_z_m = prof.before_z_m;
  r.profile_after_z_m = prof.after_z_m;
  r.profile_z_m.assign(prof.x_m.size(), 0.0);
  r.surface_z_m = 4 * kR;
  r.tool_path_x_m = -0.0125;
  r.travel_start_y_m = -0.01;
  r.travel_end_y_m = 0.09;
  r.disturbed_threshold_m = kThreshold;
  const auto moved = sc::disturbed(b.before, b.after, kThreshold);
  r.running_section = sc::particle_section(b.after, moved, 0, kColumn4X, kCell / 2);
  r.running_section.tool_y_m = 0.05;
  r.running_section.tool_tip_z_m = 0.001;
  sc::add_tool_outline(r.running_section, {kCrossingTriangle});
  r.after_section = sc::particle_section(b.after, moved, 1, kRow15Y, kCell / 2);
  v1::Run run;
  run.set_run_id("st-test-r0");
  run.set_state(v1::RUN_STATE_SUCCEEDED);
  run.mutable_spec()->set_label("disc gang 30");
  run.mutable_spec()->mutable_point()->set_depth_m(0.004);
  v1::RunSummary& s = *run.mutable_summary();
  for (double x : r.profile_x_m) s.add_furrow_profile_x_m(x);
  for (double z : r.profile_z_m) s.add_furrow_profile_z_m(z);
  s.set_fidelity("test");
  s.set_seed(7);
  s.set_model_version("furrow-dem 9.9");
  furrow::worker::add_pictures(r, s);
  return run;
}

// What the pages draw (dashboard/public/js/pictures.js and runplots.js, in the dashboard, in
// `furrow report` and in `furrow export`'s run.html; the browser test checks they are drawn):
// the summary's pictures hold the known disturbance exactly.
TEST(SummaryPictures, CarryTheRasterProfilesAndSectionsOfTheKnownDisturbance) {
  const v1::Run run = run_with_pictures();
  const auto& s = run.summary();
  ASSERT_TRUE(s.has_top_view());
  EXPECT_EQ(s.top_view().nx(), kNx);
  EXPECT_EQ(s.top_view().ny(), kNy);
  EXPECT_EQ(std::count(s.top_view().top_disturbed().begin(), s.top_view().top_disturbed().end(), 1),
            24);
  // The before surface is the flat bed top: 10 mm everywhere; after: lifted columns 3..5 by
  // 8 mm in 8 of 20 y bins, so their mean top is 10 + 8 * 8 / 20 = 13.2 mm.
  ASSERT_EQ(s.furrow_profile_before_z_m_size(), kNx);
  ASSERT_EQ(s.furrow_profile_after_z_m_size(), kNx);
  for (int i = 0; i < kNx; ++i) {
    EXPECT_NEAR(s.furrow_profile_before_z_m(i), 0.010, 1e-12);
    const double expect = (i >= 3 && i <= 5) ? 0.0132 : (i == 10 ? 0.010 + 0.004 / 20 : 0.010);
    EXPECT_NEAR(s.furrow_profile_after_z_m(i), expect, 1e-12) << i;
  }
  for (const bool running : {true, false}) {
    const v1::ParticleSection& c = running ? s.running_section() : s.after_section();
    const auto n = static_cast<int>(running ? 2 * kNy : 2 * kNx);
    ASSERT_EQ(c.u_m_size(), n);
    ASSERT_EQ(c.z_m_size(), n);
    ASSERT_EQ(c.r_m_size(), n);
    ASSERT_EQ(static_cast<int>(c.disturbed().size()), n);
    EXPECT_EQ(std::count(c.disturbed().begin(), c.disturbed().end(), 1), running ? 8 : 1);
    EXPECT_EQ(c.tool_segments_m_size() > 0, running);
  }
}

TEST(SnapshotVtp, WellFormedWithOnePointPerParticleAndTheDisturbedFlag) {
  const Bed b = disturbed_bed();
  const auto moved = sc::disturbed(b.before, b.after, kThreshold);
  const std::string vtp = sc::snapshot_vtp(b.before, b.after, moved, 1.25);
  const auto doc = furrow::test::parse_xml(vtp);
  ASSERT_TRUE(doc.ok) << doc.error;
  const auto pieces = doc.named("Piece");
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0]->attributes.at("NumberOfPoints"), std::to_string(2 * kNx * kNy));
  int flagged = -1;
  bool displacement = false;
  for (const auto* e : doc.named("DataArray")) {
    if (e->attributes.at("Name") == "displacement") displacement = true;
    if (e->attributes.at("Name") != "disturbed") continue;
    std::istringstream in(e->text);
    int v = 0, n = 0;
    flagged = 0;
    while (in >> v) {
      ++n;
      flagged += v;
    }
    EXPECT_EQ(n, 2 * kNx * kNy);
  }
  EXPECT_TRUE(displacement);
  EXPECT_EQ(flagged, 24 + 1);  // the lifted tops and the covered bottom particle
}

}  // namespace
