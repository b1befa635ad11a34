// The mesh wall: validation errors, closest features and the no-double-counting rules of
// PHYSICS.md section 4, checked against hand-computed (exact) geometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "furrow/dem/mesh_io.h"
#include "mesh_test_shapes.h"

namespace furrow::dem {
namespace {

using test::hex_prism;
using test::subdivided_box;

// Geometry here is exact to rounding: positions are O(1) m, so 1e-12 m covers the few ulps.
constexpr double kTol = 1e-12;

std::vector<WallHit> query(const Wall& w, const Vec3& c, double r, double range = 0) {
  std::vector<WallHit> hits;
  w.query(c, r, range, hits);
  return hits;
}

void expect_vec(const Vec3& got, const Vec3& want, double tol = kTol) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

std::string error_of(std::vector<Triangle> tris, MeshOptions o = {}) {
  try {
    make_mesh(std::move(tris), o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MeshValidation, OpenMeshNamesTheOpenEdge) {
  auto tris = box_triangles({0, 0, 0}, {1, 1, 1}, false);
  tris.pop_back();
  const std::string e = error_of(tris);
  EXPECT_NE(e.find("not closed"), std::string::npos) << e;
  EXPECT_NE(e.find("3 open edge(s)"), std::string::npos) << e;  // a missing triangle: 3 edges
  EXPECT_NE(e.find("11 facets"), std::string::npos) << e;
}

TEST(MeshValidation, InwardMeshHasNegativeVolume) {
  const std::string e = error_of(box_triangles({0, 0, 0}, {1, 1, 1}, true));
  EXPECT_NE(e.find("negative signed volume"), std::string::npos) << e;
  EXPECT_NE(e.find("container"), std::string::npos) << e;
  // The same triangles are a valid container; an outward box is not.
  EXPECT_NO_THROW(make_mesh(box_triangles({0, 0, 0}, {1, 1, 1}, true), {.container = true}));
  const std::string c = error_of(box_triangles({0, 0, 0}, {1, 1, 1}, false), {.container = true});
  EXPECT_NE(c.find("positive signed volume"), std::string::npos) << c;
}

TEST(MeshValidation, FlippedFacetIsInconsistentOrientation) {
  auto tris = box_triangles({0, 0, 0}, {1, 1, 1}, false);
  std::swap(tris[3].b, tris[3].c);
  const std::string e = error_of(tris);
  EXPECT_NE(e.find("not consistently oriented"), std::string::npos) << e;
}

TEST(MeshValidation, EmptyNonFiniteAndNonManifold) {
  EXPECT_NE(error_of({}).find("no triangles"), std::string::npos);
  auto tris = box_triangles({0, 0, 0}, {1, 1, 1}, false);
  tris[0].a.x = std::nan("");
  EXPECT_NE(error_of(tris).find("non-finite"), std::string::npos);
  // Two boxes sharing one edge: that edge has 4 facets.
  auto two = box_triangles({0, 0, 0}, {1, 1, 1}, false);
  auto other = box_triangles({1, 1, 0}, {2, 2, 1}, false);
  two.insert(two.end(), other.begin(), other.end());
  EXPECT_NE(error_of(two).find("not manifold"), std::string::npos) << error_of(two);
}

TEST(MeshValidation, WeldsDuplicateVerticesWithinTolerance) {
  auto tris = box_triangles({0, 0, 0}, {1, 1, 1}, false);
  tris[0].a.x += 1e-10;  // below the 1e-9 m weld tolerance: still closed
  EXPECT_NO_THROW(make_mesh(tris));
  tris[0].a.x += 1e-8;  // above it: the corner splits and three edges open
  EXPECT_NE(error_of(tris).find("not closed"), std::string::npos);
}

// A sphere pressed onto the shared edge of two coplanar facets and onto the vertex shared by
// the 6 coplanar facets of a fan: exactly one contact, with the face normal.
TEST(MeshNoDoubleCounting, SharedEdgeAndFanVertexOfAFlatRegionGiveOneFaceContact) {
  const double h = 1.0, r = 0.1, overlap = 0.01;
  auto wall = make_mesh(hex_prism(1.0, h));
  const double spoke = 0.5;  // on the spoke edge from the centre to rim vertex 0 (x axis)
  for (const Vec3& foot : {Vec3{0, 0, h}, Vec3{spoke, 0, h}, Vec3{0.3, 0.1, h}}) {
    const auto hits = query(*wall, foot + Vec3{0, 0, r - overlap}, r);
    ASSERT_EQ(hits.size(), 1u) << foot.x << " " << foot.y;
    expect_vec(hits[0].normal, {0, 0, 1});
    expect_vec(hits[0].point, foot);
    EXPECT_NEAR(hits[0].gap, -overlap, kTol);
  }
  // Same patch all over the flat top: history hands over across the 6 facets.
  const auto a = query(*wall, {0.3, 0.1, h + r - overlap}, r);
  const auto b = query(*wall, {-0.2, -0.3, h + r - overlap}, r);
  const auto c = query(*wall, {0, 0, h + r - overlap}, r);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a[0].patch, b[0].patch);
  EXPECT_EQ(a[0].patch, c[0].patch);
}

// Convex corner of a solid box: one vertex contact with the diagonal normal; an edge region
// gives one edge contact; a point over a face diagonal gives one face contact.
TEST(MeshNoDoubleCounting, ConvexBoxCornerEdgeAndFaceDiagonal) {
  auto wall = make_mesh(box_triangles({0, 0, 0}, {1, 1, 1}, false));
  const double r = 0.1, s = 0.07;  // centre 0.07 from the feature: overlap 0.03
  const Vec3 diag = normalized({1, 1, 1});
  auto hits = query(*wall, Vec3{1, 1, 1} + diag * s, r);
  ASSERT_EQ(hits.size(), 1u);
  expect_vec(hits[0].point, {1, 1, 1});
  expect_vec(hits[0].normal, diag);
  EXPECT_NEAR(hits[0].gap, s - r, kTol);

  const Vec3 en = normalized({0, 1, 1});
  hits = query(*wall, Vec3{0.3, 1, 1} + en * s, r);
  ASSERT_EQ(hits.size(), 1u);
  expect_vec(hits[0].point, {0.3, 1, 1});
  expect_vec(hits[0].normal, en);
  EXPECT_NEAR(hits[0].gap, s - r, kTol);

  for (const Vec3& foot : {Vec3{0.5, 0.5, 1}, Vec3{0.25, 0.25, 1}, Vec3{1, 0.5, 0.5}}) {
    const Vec3 n = foot.z == 1 ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
    hits = query(*wall, foot + n * s, r);
    ASSERT_EQ(hits.size(), 1u);
    expect_vec(hits[0].normal, n);
    expect_vec(hits[0].point, foot);
  }
}

// Container: at an inner (concave) corner the three walls legitimately give three face
// contacts, one per wall, each with its own patch.
TEST(MeshContainer, ConcaveCornerGivesOneFaceContactPerWall) {
  auto wall = make_mesh(box_triangles({0, 0, 0}, {1, 1, 1}, true), {.container = true});
  const double r = 0.1;
  auto hits = query(*wall, {0.08, 0.09, 0.05}, r);
  ASSERT_EQ(hits.size(), 3u);
  std::sort(hits.begin(), hits.end(), [](const WallHit& a, const WallHit& b) {
    return a.normal.x * 4 + a.normal.y * 2 + a.normal.z >
           b.normal.x * 4 + b.normal.y * 2 + b.normal.z;
  });
  expect_vec(hits[0].normal, {1, 0, 0});
  expect_vec(hits[1].normal, {0, 1, 0});
  expect_vec(hits[2].normal, {0, 0, 1});
  EXPECT_NEAR(hits[0].gap, 0.08 - r, kTol);
  EXPECT_NEAR(hits[1].gap, 0.09 - r, kTol);
  EXPECT_NEAR(hits[2].gap, 0.05 - r, kTol);
  EXPECT_NE(hits[0].patch, hits[1].patch);
  EXPECT_NE(hits[1].patch, hits[2].patch);
  EXPECT_NE(hits[0].patch, hits[2].patch);
}

TEST(MeshQuery, RangeAndOneSidedness) {
  auto wall = make_mesh(box_triangles({0, 0, 0}, {1, 1, 1}, false));
  const double r = 0.1;
  // Gap 0.01: returned with range 0.02, not with range 0.005.
  EXPECT_EQ(query(*wall, {0.5, 0.5, 1.11}, r, 0.02).size(), 1u);
  EXPECT_NEAR(query(*wall, {0.5, 0.5, 1.11}, r, 0.02)[0].gap, 0.01, kTol);
  EXPECT_TRUE(query(*wall, {0.5, 0.5, 1.11}, r, 0.005).empty());
  // Centre inside the solid, 0.05 below the top face: facets are one-sided, no contact.
  EXPECT_TRUE(query(*wall, {0.5, 0.5, 0.95}, r).empty());
  // Far away: nothing, and the bounds are the box.
  EXPECT_TRUE(query(*wall, {5, 5, 5}, r).empty());
  EXPECT_EQ(wall->body_bounds().hi, (Vec3{1, 1, 1}));
}

// Exhaustive check against the analytic box: a box whose faces are split into 8 x 8 quads (768
// facets, so the facet grid has many cells) must give, for any sphere, exactly the contacts of
// the exact box: outside a solid box, one contact at the clamped point; inside a container, one
// per wall within range. Centres are drawn on the quad lattice (exactly over shared edges and
// vertices) and at random.
TEST(MeshQuery, SubdividedBoxMatchesTheExactBoxEverywhere) {
  const Vec3 lo{-0.2, 0.1, 0.0}, hi{0.6, 0.5, 0.4};
  const int n = 8;
  auto solid = make_mesh(subdivided_box(lo, hi, n, false));
  auto cavity = make_mesh(subdivided_box(lo, hi, n, true), {.container = true});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.15, 1.15);
  std::uniform_int_distribution<int> lattice(-1, n + 1);
  const double range = 0.01;
  int solid_checked = 0, cavity_checked = 0;
  for (int trial = 0; trial < 8000; ++trial) {
    // Spheres smaller and larger than the 0.1 x 0.05 m facets (a big sphere reaches many
    // facets, edges and vertices that must not count).
    const double r = trial % 4 < 2 ? 0.05 : 0.12;
    const bool on_lattice = trial % 2 == 0;
    auto coord = [&](double a, double b) {
      const double t = on_lattice ? static_cast<double>(lattice(rng)) / n : u(rng);
      return a + (b - a) * t;
    };
    Vec3 c{coord(lo.x, hi.x), coord(lo.y, hi.y), coord(lo.z, hi.z)};
    // Exact closest point on the solid box.
    const Vec3 p{std::clamp(c.x, lo.x, hi.x), std::clamp(c.y, lo.y, hi.y),
                 std::clamp(c.z, lo.z, hi.z)};
    const bool outside = !(p == c);
    if (outside) {
      const double dist = norm(c - p);
      const auto hits = query(*solid, c, r, range);
      if (dist - r < range - 1e-9 && dist > 1e-9) {
        ASSERT_EQ(hits.size(), 1u) << c.x << " " << c.y << " " << c.z;
        expect_vec(hits[0].point, p, 1e-12);
        EXPECT_NEAR(hits[0].gap, dist - r, 1e-12);
        ++solid_checked;
      } else if (dist - r > range + 1e-9) {
        EXPECT_TRUE(hits.empty());
      }
    } else {
      // Inside: one contact per wall whose distance is within range.
      const double d[6] = {c.x - lo.x, hi.x - c.x, c.y - lo.y, hi.y - c.y, c.z - lo.z, hi.z - c.z};
      std::size_t want = 0;
      bool borderline = false;
      for (double di : d) {
        if (di - r < range) ++want;
        borderline = borderline || std::abs(di - r - range) < 1e-9 || di < 1e-9;
      }
      if (borderline) continue;
      const auto hits = query(*cavity, c, r, range);
      ASSERT_EQ(hits.size(), want) << c.x << " " << c.y << " " << c.z;
      for (const WallHit& h : hits) EXPECT_NEAR(norm(h.normal), 1.0, 1e-12);
      ++cavity_checked;
    }
  }
  // The sample must actually exercise both sides (not vacuous).
  EXPECT_GT(solid_checked, 200);
  EXPECT_GT(cavity_checked, 200);
}

// The same check with the box turned by a generic rotation: coordinates are no longer exact, so
// centres over shared edges and vertices sit there only to rounding. The contacts must still be
// those of the exact box (one outside; one per wall within range inside), with the gap to 1e-12.
TEST(MeshQuery, RotatedSubdividedBoxStillCountsEachContactOnce) {
  const Vec3 ax = normalized({0.3, -0.5, 0.81});
  const double ang = 0.7;
  auto rot = [&](const Vec3& v) {  // Rodrigues
    return v * std::cos(ang) + cross(ax, v) * std::sin(ang) +
           ax * (dot(ax, v) * (1 - std::cos(ang)));
  };
  const Vec3 lo{-0.2, 0.1, 0.0}, hi{0.6, 0.5, 0.4};
  const int n = 8;
  auto turned = [&](bool inward) {
    auto t = subdivided_box(lo, hi, n, inward);
    for (Triangle& tr : t) tr = {rot(tr.a), rot(tr.b), rot(tr.c)};
    return t;
  };
  auto solid = make_mesh(turned(false));
  auto cavity = make_mesh(turned(true), {.container = true});
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> lattice(-1, n + 1);
  const double r = 0.12, range = 0.01;
  int checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    auto coord = [&](double a, double b) { return a + (b - a) * lattice(rng) / n; };
    const Vec3 c{coord(lo.x, hi.x), coord(lo.y, hi.y), coord(lo.z, hi.z)};
    const Vec3 p{std::clamp(c.x, lo.x, hi.x), std::clamp(c.y, lo.y, hi.y),
                 std::clamp(c.z, lo.z, hi.z)};
    if (!(p == c)) {
      const double dist = norm(c - p);
      if (std::abs(dist - r - range) < 1e-9) continue;
      const auto hits = query(*solid, rot(c), r, range);
      if (dist - r < range) {
        ASSERT_EQ(hits.size(), 1u) << c.x << " " << c.y << " " << c.z;
        EXPECT_NEAR(hits[0].gap, dist - r, 1e-12);
        expect_vec(hits[0].point, rot(p), 1e-12);
        ++checked;
      } else {
        EXPECT_TRUE(hits.empty());
      }
    } else {
      const double d[6] = {c.x - lo.x, hi.x - c.x, c.y - lo.y, hi.y - c.y, c.z - lo.z, hi.z - c.z};
      std::size_t want = 0;
      bool borderline = false;
      for (double di : d) {
        if (di - r < range) ++want;
        borderline = borderline || std::abs(di - r - range) < 1e-9 || di < 1e-9;
      }
      if (borderline) continue;
      ASSERT_EQ(query(*cavity, rot(c), r, range).size(), want) << c.x << " " << c.y << " " << c.z;
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

}  // namespace
}  // namespace furrow::dem
