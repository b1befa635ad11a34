// STL: binary and ASCII round trips, explicit units, and clear errors for malformed files.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "furrow/dem/mesh_io.h"

namespace furrow::dem {
namespace {

std::string error_of(const std::string& bytes, double unit = 1.0) {
  try {
    parse_stl(bytes, unit, "test.stl");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Coordinates that are exact in binary32, so the float binary format round-trips exactly too.
std::vector<Triangle> sample() { return box_triangles({-0.25, 0.5, 0}, {0.75, 1.5, 0.125}, false); }

TEST(Stl, BinaryAndAsciiRoundTripExactlyThroughFiles) {
  const auto tris = sample();
  const auto dir = std::filesystem::temp_directory_path();
  for (StlFormat f : {StlFormat::kBinary, StlFormat::kAscii}) {
    const std::string path =
        (dir / (f == StlFormat::kBinary ? "furrow_rt_bin.stl" : "furrow_rt_ascii.stl")).string();
    write_stl(path, tris, f);
    const auto back = read_stl(path, 1.0);
    ASSERT_EQ(back.size(), tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i) {
      EXPECT_EQ(back[i].a, tris[i].a);
      EXPECT_EQ(back[i].b, tris[i].b);
      EXPECT_EQ(back[i].c, tris[i].c);
    }
    std::remove(path.c_str());
  }
  // Binary size is exactly 84 + 50 n.
  EXPECT_EQ(format_stl(tris, StlFormat::kBinary).size(), 84u + 50u * tris.size());
}

TEST(Stl, AsciiKeepsFullDoublePrecision) {
  const std::vector<Triangle> tris{{{0.1, 0.2, 0.3}, {1.0 / 3, 0, 0}, {0, 2.0 / 7, 1e-7}}};
  const auto back = parse_stl(format_stl(tris, StlFormat::kAscii), 1.0);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].b.x, 1.0 / 3);
  EXPECT_EQ(back[0].c.y, 2.0 / 7);
}

TEST(Stl, UnitIsAppliedOnReadAndWrite) {
  const auto tris = sample();
  // Written in millimetres, read back in millimetres: metres again.
  for (StlFormat f : {StlFormat::kBinary, StlFormat::kAscii}) {
    const std::string mm = format_stl(tris, f, 0.001);
    const auto back = parse_stl(mm, 0.001);
    // The mm values are 1000x; 0.125 m = 125 mm is exact, the product back by 0.001 rounds.
    EXPECT_NEAR(back[0].a.x, tris[0].a.x, 1e-15);
    EXPECT_NEAR(back[5].c.z, tris[5].c.z, 1e-15);
    const auto raw = parse_stl(mm, 1.0);  // read as if metres: 1000x too big
    EXPECT_NEAR(raw[0].a.x, 1000 * tris[0].a.x, 1e-9);
  }
  EXPECT_NE(error_of(format_stl(tris, StlFormat::kAscii), 0).find("unit"), std::string::npos);
  EXPECT_NE(error_of(format_stl(tris, StlFormat::kAscii), -1).find("unit"), std::string::npos);
}

TEST(Stl, AsciiWithSolidInBinaryHeaderIsStillBinary) {
  // Many exporters write "solid" at the start of a binary header: the size decides.
  std::string bin = format_stl(sample(), StlFormat::kBinary);
  bin.replace(0, 6, "solid ");
  EXPECT_EQ(parse_stl(bin, 1.0).size(), 12u);
}

TEST(Stl, MalformedFilesGiveClearErrors) {
  const std::string bin = format_stl(sample(), StlFormat::kBinary);
  // Truncated binary: count mismatch.
  std::string e = error_of(bin.substr(0, bin.size() - 7));
  EXPECT_NE(e.find("header says 12 triangles"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  // Too short to be anything.
  e = error_of("abc");
  EXPECT_NE(e.find("too short"), std::string::npos) << e;
  // Zero triangles, binary and ASCII.
  std::string empty(84, '\0');
  EXPECT_NE(error_of(empty).find("zero triangles"), std::string::npos);
  EXPECT_NE(error_of("solid x\nendsolid x\n").find("zero triangles"), std::string::npos);
  // NaN coordinate, binary (bytes of a float NaN at the first vertex x) and ASCII.
  std::string nan_bin = bin;
  const unsigned char qnan[4] = {0x00, 0x00, 0xc0, 0x7f};
  for (int k = 0; k < 4; ++k) nan_bin[84 + 12 + k] = static_cast<char>(qnan[k]);
  EXPECT_NE(error_of(nan_bin).find("non-finite"), std::string::npos);
  std::string ascii = format_stl(sample(), StlFormat::kAscii);
  std::string nan_ascii = ascii;
  nan_ascii.replace(nan_ascii.find("vertex ") + 7, 5, "nan  ");
  e = error_of(nan_ascii);
  EXPECT_NE(e.find("non-finite"), std::string::npos) << e;
  // Truncated ASCII (no endsolid) and a facet with two vertices.
  e = error_of(ascii.substr(0, ascii.size() / 2));
  EXPECT_FALSE(e.empty());
  EXPECT_NE(error_of(ascii.substr(0, ascii.rfind("endsolid"))).find("truncated"),
            std::string::npos);
  std::string two = ascii;
  const auto v = two.find("vertex");
  two.erase(v, two.find('\n', v) - v + 1);
  EXPECT_NE(error_of(two).find("exactly 3 vertices"), std::string::npos) << error_of(two);
  // A garbage word names its line.
  std::string bad = ascii;
  bad.replace(bad.find("outer"), 5, "inner");
  EXPECT_NE(error_of(bad).find("line 3"), std::string::npos) << error_of(bad);
  // Missing files are a runtime_error naming the path.
  EXPECT_THROW(read_stl("/nonexistent/furrow.stl", 1.0), std::runtime_error);
}

TEST(Stl, ReadMeshIsAValidClosedWall) {
  // A container written inward as ASCII mm and read back builds a container wall.
  const auto inward = box_triangles({0, 0, 0}, {0.2, 0.2, 0.2}, true);
  const auto back = parse_stl(format_stl(inward, StlFormat::kAscii, 0.001), 0.001);
  EXPECT_NO_THROW(make_mesh(back, {.container = true}));
  EXPECT_THROW(make_mesh(back), std::invalid_argument);
}

}  // namespace
}  // namespace furrow::dem
