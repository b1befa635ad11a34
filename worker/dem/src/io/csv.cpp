// Particle CSV: x,y,z,r[,vx,vy,vz] with an optional header naming the columns.
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "furrow/dem/io/particles.h"

namespace furrow::dem::io {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  return out;
}

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return *end == '\0';
}

}  // namespace

ParticleData parse_particles_csv(const std::string& text, const std::string& name) {
  enum Col { kX, kY, kZ, kR, kVx, kVy, kVz, kId, kDensity, kCount };
  const char* names[kCount] = {"x", "y", "z", "r", "vx", "vy", "vz", "id", "density"};
  std::vector<int> column;  // file column -> Col
  ParticleData p;
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  bool has_velocity = false, has_id = false, has_density = false;
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(name + ": CSV line " + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const std::vector<std::string> cells = split(line);
    double first;
    if (column.empty() && !parse_number(cells[0], first)) {  // header
      for (const std::string& c : cells) {
        int k = 0;
        while (k < kCount && c != names[k] && !(k == kR && c == "radius")) ++k;
        if (k == kCount)
          fail("unknown column '" + c +
               "' (allowed: x, y, z, r or radius, vx, vy, vz, id, density)");
        column.push_back(k);
      }
      continue;
    }
    if (column.empty()) {  // no header: positional x,y,z,r[,vx,vy,vz]
      if (cells.size() != 4 && cells.size() != 7)
        fail("expected 4 (x,y,z,r) or 7 (x,y,z,r,vx,vy,vz) columns, got " +
             std::to_string(cells.size()));
      for (std::size_t k = 0; k < cells.size(); ++k) column.push_back(static_cast<int>(k));
    }
    for (int k : column) {
      has_velocity |= k == kVx || k == kVy || k == kVz;
      has_id |= k == kId;
      has_density |= k == kDensity;
    }
    if (cells.size() != column.size())
      fail("expected " + std::to_string(column.size()) + " columns, got " +
           std::to_string(cells.size()));
    double v[kCount] = {};
    for (std::size_t k = 0; k < cells.size(); ++k) {
      double x;
      if (!parse_number(cells[k], x) || !std::isfinite(x))
        fail("column '" + std::string(names[column[k]]) + "': '" + cells[k] +
             "' is not a finite number");
      v[column[k]] = x;
    }
    if (!(v[kR] > 0)) fail("radius must be > 0, got " + std::to_string(v[kR]));
    p.position.push_back({v[kX], v[kY], v[kZ]});
    p.radius.push_back(v[kR]);
    if (has_velocity) p.velocity.push_back({v[kVx], v[kVy], v[kVz]});
    if (has_id) p.id.push_back(static_cast<std::int64_t>(v[kId]));
    if (has_density) p.density.push_back(v[kDensity]);
  }
  bool have[kCount] = {};
  for (int k : column) have[k] = true;
  if (!column.empty() && !(have[kX] && have[kY] && have[kZ] && have[kR]))
    throw std::invalid_argument(name + ": CSV needs columns x, y, z and r");
  if (p.size() == 0) throw std::invalid_argument(name + ": CSV has no particles");
  return p;
}

ParticleData read_particles_csv(const std::string& path) {
  return parse_particles_csv(read_text_file(path), path);
}

std::string format_particles_csv(const ParticleData& p) {
  p.validate();
  std::ostringstream s;
  s.precision(17);
  s << "x,y,z,r" << (p.velocity.empty() ? "" : ",vx,vy,vz") << (p.id.empty() ? "" : ",id")
    << (p.density.empty() ? "" : ",density") << "\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    s << p.position[i].x << "," << p.position[i].y << "," << p.position[i].z << "," << p.radius[i];
    if (!p.velocity.empty())
      s << "," << p.velocity[i].x << "," << p.velocity[i].y << "," << p.velocity[i].z;
    if (!p.id.empty()) s << "," << p.id[i];
    if (!p.density.empty()) s << "," << p.density[i];
    s << "\n";
  }
  return s.str();
}

void write_particles_csv(const std::string& path, const ParticleData& p) {
  write_text_file(path, format_particles_csv(p));
}

}  // namespace furrow::dem::io
