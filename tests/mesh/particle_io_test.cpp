// Particle files: VTK XML PolyData well-formedness and counts, CSV and LAMMPS data round trips.
#include <gtest/gtest.h>

#include <cstring>
#include <regex>
#include <stdexcept>

#include "furrow/dem/io/particles.h"

namespace furrow::dem::io {
namespace {

ParticleData sample(std::size_t n) {
  ParticleData p;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    p.position.push_back({0.1 * t, -0.3 + 1.0 / (t + 3), 1e-3 * t * t});
    p.radius.push_back(0.0025 + 1e-5 * t);
    p.velocity.push_back({t, -2 * t, 0.5});
    p.spin.push_back({0, 0.25 * t, -1});
    p.id.push_back(static_cast<std::int64_t>(10 + i));
    p.density.push_back(2650 + t);
    p.type.push_back(1 + static_cast<int>(i % 2));
  }
  return p;
}

// Minimal XML check: every tag closes in order, attributes are quoted; returns the tag names.
std::vector<std::string> check_xml(const std::string& xml) {
  std::vector<std::string> stack, all;
  std::size_t i = 0;
  while ((i = xml.find('<', i)) != std::string::npos) {
    const std::size_t j = xml.find('>', i);
    EXPECT_NE(j, std::string::npos);
    std::string tag = xml.substr(i + 1, j - i - 1);
    i = j + 1;
    if (tag[0] == '?') continue;
    const bool closing = tag[0] == '/';
    const bool self = tag.back() == '/';
    const std::string name = tag.substr(closing, tag.find_first_of(" /", 1) - closing);
    if (closing) {
      EXPECT_FALSE(stack.empty());
      if (stack.empty()) break;
      EXPECT_EQ(stack.back(), name);
      stack.pop_back();
    } else {
      all.push_back(name);
      if (!self) stack.push_back(name);
      EXPECT_EQ(std::count(tag.begin(), tag.end(), '"') % 2, 0) << tag;
    }
  }
  EXPECT_TRUE(stack.empty());
  return all;
}

// Number of whitespace-separated values inside the DataArray named `name`.
std::size_t values_in(const std::string& xml, const std::string& name) {
  const auto start = xml.find("Name=\"" + name + "\"");
  if (start == std::string::npos) return 0;
  const auto open = xml.find('>', start) + 1;
  const auto close = xml.find("</DataArray>", open);
  std::istringstream s(xml.substr(open, close - open));
  std::string w;
  std::size_t n = 0;
  while (s >> w) ++n;
  return n;
}

TEST(Vtp, WellFormedWithTheRightCounts) {
  const std::size_t n = 37;
  ParticleData p = sample(n);
  p.displacement.assign(n, Vec3{1e-3, 0, 0});
  const std::string xml = format_vtp(p, 0.125);
  const auto tags = check_xml(xml);
  EXPECT_EQ(tags.front(), "VTKFile");
  EXPECT_NE(xml.find("type=\"PolyData\""), std::string::npos);
  EXPECT_NE(xml.find("NumberOfPoints=\"37\""), std::string::npos);
  EXPECT_NE(xml.find("NumberOfVerts=\"37\""), std::string::npos);
  EXPECT_EQ(values_in(xml, "position"), 3 * n);
  EXPECT_EQ(values_in(xml, "radius"), n);
  EXPECT_EQ(values_in(xml, "velocity"), 3 * n);
  EXPECT_EQ(values_in(xml, "displacement"), 3 * n);
  EXPECT_EQ(values_in(xml, "id"), n);
  EXPECT_EQ(values_in(xml, "connectivity"), n);
  EXPECT_EQ(values_in(xml, "offsets"), n);
  EXPECT_EQ(values_in(xml, "TimeValue"), 1u);
  // Last offset is n (one vertex per cell).
  EXPECT_NE(xml.find(" 37\n        </DataArray>\n      </Verts>"), std::string::npos);
}

TEST(Vtp, OptionalArraysAreLeftOutAndSizesChecked) {
  ParticleData p;
  p.position = {{0, 0, 0}, {1, 0, 0}};
  p.radius = {0.1, 0.2};
  const std::string xml = format_vtp(p, 0);
  check_xml(xml);
  EXPECT_EQ(xml.find("velocity"), std::string::npos);
  EXPECT_EQ(values_in(xml, "position"), 6u);
  p.velocity = {{1, 1, 1}};  // wrong length
  try {
    format_vtp(p, 0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'velocity' has 1 entries"), std::string::npos);
  }
}

// Raw appended binary: the XML part is well formed, every array's block sits at its declared
// offset with its byte count, and the values decode exactly.
TEST(Vtp, BinaryAppendedBlocksDecodeExactly) {
  const std::size_t n = 23;
  ParticleData p = sample(n);
  const std::string f = format_vtp(p, 0.5, VtpEncoding::kBinary);
  const std::size_t app = f.find("  <AppendedData encoding=\"raw\">");
  ASSERT_NE(app, std::string::npos);
  check_xml(f.substr(0, app) + "</VTKFile>\n");
  const std::size_t base = f.find('_', app) + 1;  // offsets count from after the underscore
  auto block = [&](const std::string& name, std::size_t bytes) {
    const std::size_t at = f.find("Name=\"" + name + "\"");
    EXPECT_NE(at, std::string::npos) << name;
    const std::size_t o = f.find("offset=\"", at) + 8;
    const std::size_t off = std::stoull(f.substr(o, f.find('"', o) - o));
    std::uint64_t count;
    std::memcpy(&count, f.data() + base + off, 8);
    EXPECT_EQ(count, bytes) << name;
    return f.data() + base + off + 8;
  };
  const char* pos = block("position", 3 * n * 8);
  const char* rad = block("radius", n * 8);
  const char* ids = block("id", n * 8);
  block("velocity", 3 * n * 8);
  block("connectivity", n * 8);
  const char* offs = block("offsets", n * 8);
  for (std::size_t i = 0; i < n; ++i) {
    double x[3], r;
    std::int64_t id, last;
    std::memcpy(x, pos + 24 * i, 24);
    std::memcpy(&r, rad + 8 * i, 8);
    std::memcpy(&id, ids + 8 * i, 8);
    std::memcpy(&last, offs + 8 * i, 8);
    EXPECT_EQ((Vec3{x[0], x[1], x[2]}), p.position[i]);
    EXPECT_EQ(r, p.radius[i]);
    EXPECT_EQ(id, p.id[i]);
    EXPECT_EQ(last, static_cast<std::int64_t>(i + 1));
  }
  // 6 arrays (radius, velocity, spin, id, density, position) + 2 cell arrays, each with
  // an 8-byte count: the appended section is exactly that long.
  const std::size_t doubles = n * (1 + 3 + 3 + 1 + 3), int64s = n * 3;
  const std::size_t end = f.find("\n  </AppendedData>");
  EXPECT_EQ(end - base, 8 * (doubles + int64s) + 8 * 8);
}

TEST(Csv, RoundTripIsExact) {
  ParticleData p = sample(20);
  p.spin.clear();
  p.type.clear();
  const ParticleData back = parse_particles_csv(format_particles_csv(p));
  ASSERT_EQ(back.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(back.position[i], p.position[i]);
    EXPECT_EQ(back.radius[i], p.radius[i]);
    EXPECT_EQ(back.velocity[i], p.velocity[i]);
    EXPECT_EQ(back.id[i], p.id[i]);
    EXPECT_EQ(back.density[i], p.density[i]);
  }
}

TEST(Csv, HeaderlessPositionalAndErrors) {
  const ParticleData p = parse_particles_csv("# bed\n0,0,0.1,0.005\n1,2,3,0.5\n");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_TRUE(p.velocity.empty());
  EXPECT_EQ(p.position[1], (Vec3{1, 2, 3}));
  const ParticleData v = parse_particles_csv("0,0,0.1,0.005,1,2,3\n");
  EXPECT_EQ(v.velocity[0], (Vec3{1, 2, 3}));
  auto error = [](const std::string& text) {
    try {
      parse_particles_csv(text, "bed.csv");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("x,y,z,q\n1,2,3,4\n").find("unknown column 'q'"), std::string::npos);
  EXPECT_NE(error("1,2,3\n").find("expected 4"), std::string::npos);
  EXPECT_NE(error("x,y,z,r\n1,2,3\n").find("line 2"), std::string::npos);
  EXPECT_NE(error("1,2,3,-1\n").find("radius must be > 0"), std::string::npos);
  EXPECT_NE(error("1,2,abc,1\n").find("not a finite number"), std::string::npos);
  EXPECT_NE(error("x,y,z,r\n").find("no particles"), std::string::npos);
  EXPECT_NE(error("x,y,r\n1,2,3\n").find("needs columns"), std::string::npos);
}

TEST(LammpsData, RoundTripIsExact) {
  const ParticleData p = sample(15);
  const LammpsBox box{{-1, -2, -3}, {4, 5, 6}};
  const std::string text = format_lammps_data(p, box);
  LammpsBox back_box;
  const ParticleData back = parse_lammps_data(text, "bed.data", &back_box);
  ASSERT_EQ(back.size(), p.size());
  EXPECT_EQ(back_box.lo, box.lo);
  EXPECT_EQ(back_box.hi, box.hi);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(back.position[i], p.position[i]);
    // diameter = 2 r is exact in binary; r = d / 2 back is exact too.
    EXPECT_EQ(back.radius[i], p.radius[i]);
    EXPECT_EQ(back.velocity[i], p.velocity[i]);
    EXPECT_EQ(back.spin[i], p.spin[i]);
    EXPECT_EQ(back.id[i], p.id[i]);
    EXPECT_EQ(back.type[i], p.type[i]);
    EXPECT_EQ(back.density[i], p.density[i]);
  }
}

TEST(LammpsData, ReadsAFileAsLammpsWritesItAndRejectsBadOnes) {
  // As written by LAMMPS write_data (image flags, Masses-free sphere style, comments).
  const std::string lammps =
      "LAMMPS data file via write_data, version 23 Jun 2022, timestep = 1000\n\n"
      "2 atoms\n1 atom types\n\n0 0.4 xlo xhi\n0 0.6 ylo yhi\n0 0.2 zlo zhi\n\n"
      "Atoms # sphere\n\n"
      "2 1 0.005 2650 0.1 0.2 0.0025 0 0 0\n"
      "1 1 0.004 2650 0.3 0.2 0.002 0 0 0\n\n"
      "Velocities\n\n1 0 0 -1 0 0 0\n2 0 0 0 0 0 0\n";
  const ParticleData p = parse_lammps_data(lammps);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.id[0], 2);
  EXPECT_DOUBLE_EQ(p.radius[1], 0.002);
  EXPECT_EQ(p.velocity[1], (Vec3{0, 0, -1}));  // matched by id, not by line
  auto error = [](const std::string& text) {
    try {
      parse_lammps_data(text, "bed.data");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string count = lammps;
  count.replace(count.find("2 atoms"), 7, "3 atoms");
  EXPECT_NE(error(count).find("header says 3 atoms"), std::string::npos);
  std::string style = lammps;
  style.replace(style.find("# sphere"), 8, "# atomic");
  EXPECT_NE(error(style).find("only atom_style sphere"), std::string::npos);
  std::string cols = lammps;
  cols.replace(cols.find("2 1 0.005 2650"), 14, "2 1 0.005");
  EXPECT_NE(error(cols).find("7 values"), std::string::npos);
  ParticleData no_density;
  no_density.position = {{0, 0, 0}};
  no_density.radius = {0.1};
  EXPECT_THROW(format_lammps_data(no_density, {}), std::invalid_argument);
}

}  // namespace
}  // namespace furrow::dem::io
