// STL reading and writing (binary and ASCII). The unit is always explicit.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "furrow/dem/mesh_io.h"

namespace furrow::dem {
namespace {

void check_unit(double metres_per_unit) {
  if (!(metres_per_unit > 0) || !std::isfinite(metres_per_unit))
    throw std::invalid_argument("STL unit (metres per file unit) must be finite and > 0, got " +
                                std::to_string(metres_per_unit));
}

Vec3 checked(const Vec3& p, double scale, const std::string& name, std::size_t tri) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    throw std::invalid_argument(name + ": triangle " + std::to_string(tri) +
                                " has a non-finite coordinate (NaN or infinity)");
  return p * scale;
}

bool starts_with_solid(const std::string& bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  return bytes.compare(i, 5, "solid") == 0;
}

std::uint32_t read_u32(const char* p) {
  const auto* u = reinterpret_cast<const unsigned char*>(p);
  return std::uint32_t{u[0]} | (std::uint32_t{u[1]} << 8) | (std::uint32_t{u[2]} << 16) |
         (std::uint32_t{u[3]} << 24);
}

float read_f32(const char* p) {
  const std::uint32_t u = read_u32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

std::vector<Triangle> parse_binary(const std::string& bytes, double scale,
                                   const std::string& name) {
  const std::uint32_t n = read_u32(bytes.data() + 80);
  std::vector<Triangle> tris;
  tris.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const char* rec = bytes.data() + 84 + 50 * static_cast<std::size_t>(i);
    Vec3 v[3];
    for (int k = 0; k < 3; ++k)
      v[k] = checked(
          {read_f32(rec + 12 + 12 * k), read_f32(rec + 16 + 12 * k), read_f32(rec + 20 + 12 * k)},
          scale, name, i);
    tris.push_back({v[0], v[1], v[2]});
  }
  return tris;
}

// ASCII: solid / facet normal n n n / outer loop / vertex x y z (3x) / endloop / endfacet /
// endsolid; several solids in one file are read in turn.
std::vector<Triangle> parse_ascii(const std::string& bytes, double scale, const std::string& name) {
  std::istringstream in(bytes);
  std::vector<Triangle> tris;
  std::string line;
  std::size_t line_no = 0;
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(name + ": ASCII STL line " + std::to_string(line_no) + ": " + what);
  };
  enum { kOutside, kSolid, kFacet, kLoop } state = kOutside;
  Vec3 v[3];
  int nv = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word)) continue;
    if (word == "solid") {
      if (state != kOutside) fail("'solid' inside a solid");
      state = kSolid;
    } else if (word == "endsolid") {
      if (state != kSolid) fail("'endsolid' inside a facet");
      state = kOutside;
    } else if (word == "facet") {
      if (state != kSolid) fail("'facet' outside a solid or inside a facet");
      state = kFacet;
      nv = 0;
    } else if (word == "outer") {
      if (state != kFacet) fail("'outer loop' outside a facet");
      state = kLoop;
    } else if (word == "vertex") {
      if (state != kLoop) fail("'vertex' outside 'outer loop'");
      if (nv == 3) fail("more than 3 vertices in a facet");
      std::string xs, ys, zs;
      if (!(ls >> xs >> ys >> zs)) fail("'vertex' needs 3 numbers");
      double c[3];
      const std::string* s[3] = {&xs, &ys, &zs};
      for (int k = 0; k < 3; ++k) {
        char* end = nullptr;
        c[k] = std::strtod(s[k]->c_str(), &end);
        if (end == s[k]->c_str() || *end != '\0') fail("'" + *s[k] + "' is not a number");
      }
      v[nv++] = checked({c[0], c[1], c[2]}, scale, name, tris.size());
    } else if (word == "endloop") {
      if (state != kLoop) fail("'endloop' without 'outer loop'");
      if (nv != 3) fail("a facet needs exactly 3 vertices, got " + std::to_string(nv));
      state = kFacet;
    } else if (word == "endfacet") {
      if (state != kFacet || nv != 3) fail("'endfacet' before a complete 'outer loop'");
      tris.push_back({v[0], v[1], v[2]});
      state = kSolid;
    } else {
      fail("unexpected '" + word + "'");
    }
  }
  if (state != kOutside)
    throw std::invalid_argument(name + ": ASCII STL is truncated (no closing 'endsolid')");
  return tris;
}

void put_f32(std::string& out, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((u >> (8 * k)) & 0xff));
}

}  // namespace

std::vector<Triangle> parse_stl(const std::string& bytes, double metres_per_unit,
                                const std::string& name) {
  check_unit(metres_per_unit);
  std::vector<Triangle> tris;
  if (bytes.size() >= 84) {
    const std::uint64_t n = read_u32(bytes.data() + 80);
    if (84 + 50 * n == bytes.size()) {
      tris = parse_binary(bytes, metres_per_unit, name);
    } else if (!starts_with_solid(bytes)) {
      throw std::invalid_argument(name + ": binary STL header says " + std::to_string(n) +
                                  " triangles (" + std::to_string(84 + 50 * n) +
                                  " bytes) but the file has " + std::to_string(bytes.size()) +
                                  " bytes (truncated or count mismatch)");
    }
  } else if (!starts_with_solid(bytes)) {
    throw std::invalid_argument(name + ": " + std::to_string(bytes.size()) +
                                " bytes is too short for a binary STL (84-byte header) and it "
                                "does not start with 'solid' (ASCII)");
  }
  if (tris.empty() && starts_with_solid(bytes) &&
      !(bytes.size() >= 84 && 84 + 50 * std::uint64_t{read_u32(bytes.data() + 80)} == bytes.size()))
    tris = parse_ascii(bytes, metres_per_unit, name);
  if (tris.empty()) throw std::invalid_argument(name + ": STL has zero triangles");
  return tris;
}

std::vector<Triangle> read_stl(const std::string& path, double metres_per_unit) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open STL file " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return parse_stl(s.str(), metres_per_unit, path);
}

std::string format_stl(const std::vector<Triangle>& triangles, StlFormat format,
                       double metres_per_unit, const std::string& solid_name) {
  check_unit(metres_per_unit);
  const double inv = 1.0 / metres_per_unit;
  auto unit_normal = [](const Triangle& t) {
    const Vec3 n = cross(t.b - t.a, t.c - t.a);
    const double l = norm(n);
    return l > 0 ? n / l : Vec3{};
  };
  std::string out;
  if (format == StlFormat::kBinary) {
    std::string header = "furrow binary STL: " + solid_name;
    header.resize(80, ' ');
    out = header;
    const auto n = static_cast<std::uint32_t>(triangles.size());
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((n >> (8 * k)) & 0xff));
    for (const Triangle& t : triangles) {
      const Vec3 nn = unit_normal(t);
      for (const Vec3& p : {nn, t.a * inv, t.b * inv, t.c * inv}) {
        put_f32(out, static_cast<float>(p.x));
        put_f32(out, static_cast<float>(p.y));
        put_f32(out, static_cast<float>(p.z));
      }
      out.push_back(0);
      out.push_back(0);
    }
    return out;
  }
  std::ostringstream s;
  s.precision(17);  // doubles round-trip exactly through ASCII
  s << "solid " << solid_name << "\n";
  for (const Triangle& t : triangles) {
    const Vec3 nn = unit_normal(t);
    s << "  facet normal " << nn.x << " " << nn.y << " " << nn.z << "\n    outer loop\n";
    for (const Vec3& p : {t.a * inv, t.b * inv, t.c * inv})
      s << "      vertex " << p.x << " " << p.y << " " << p.z << "\n";
    s << "    endloop\n  endfacet\n";
  }
  s << "endsolid " << solid_name << "\n";
  return s.str();
}

void write_stl(const std::string& path, const std::vector<Triangle>& triangles, StlFormat format,
               double metres_per_unit, const std::string& solid_name) {
  const std::string bytes = format_stl(triangles, format, metres_per_unit, solid_name);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write STL file " + path);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("error writing STL file " + path);
}

}  // namespace furrow::dem
