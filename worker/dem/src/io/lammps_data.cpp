// LAMMPS data files, atom_style sphere (also LIGGGHTS): id type diameter density x y z.
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "furrow/dem/io/particles.h"

namespace furrow::dem::io {
namespace {

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream s(line.substr(0, line.find('#')));
  std::string w;
  while (s >> w) out.push_back(w);
  return out;
}

bool is_number(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0';
}

}  // namespace

ParticleData parse_lammps_data(const std::string& text, const std::string& name, LammpsBox* box) {
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(name + ": LAMMPS data line " + std::to_string(line_no) + ": " +
                                what);
  };
  std::getline(in, line);  // the first line is a title, always
  ++line_no;
  long long n_atoms = -1;
  LammpsBox b{{0, 0, 0}, {0, 0, 0}};
  std::string section;  // "" = header
  ParticleData p;
  std::map<long long, std::size_t> index_of_id;
  std::vector<bool> has_velocity;
  while (std::getline(in, line)) {
    ++line_no;
    const std::vector<std::string> w = words(line);
    if (w.empty()) continue;
    double first;
    if (!is_number(w[0], first)) {  // a section keyword
      section = w[0];
      if (w.size() > 1) section += " " + w[1];
      if (section == "Atoms") {
        const auto hash = line.find('#');
        if (hash != std::string::npos) {
          const std::vector<std::string> style = words(line.substr(hash + 1));
          if (!style.empty() && style[0] != "sphere")
            fail("atom style '" + style[0] + "' is not supported (only atom_style sphere)");
        }
      }
      continue;
    }
    if (section.empty()) {  // header: "N atoms", "lo hi xlo xhi", ...
      double v2;
      if (w.size() >= 2 && w[1] == "atoms") n_atoms = static_cast<long long>(first);
      if (w.size() >= 4 && is_number(w[1], v2)) {
        if (w[2] == "xlo") b.lo.x = first, b.hi.x = v2;
        if (w[2] == "ylo") b.lo.y = first, b.hi.y = v2;
        if (w[2] == "zlo") b.lo.z = first, b.hi.z = v2;
      }
      continue;
    }
    if (section == "Atoms") {
      if (w.size() != 7 && w.size() != 10)
        fail(
            "an Atoms line of atom_style sphere has 7 values (id type diameter density x y z) "
            "or 10 (with image flags), got " +
            std::to_string(w.size()));
      double v[7];
      for (int k = 0; k < 7; ++k)
        if (!is_number(w[k], v[k]) || !std::isfinite(v[k])) fail("'" + w[k] + "' is not a number");
      const auto id = static_cast<long long>(v[0]);
      if (index_of_id.count(id)) fail("atom id " + w[0] + " appears twice");
      if (!(v[2] > 0)) fail("diameter must be > 0, got " + w[2]);
      if (!(v[3] > 0)) fail("density must be > 0, got " + w[3]);
      index_of_id[id] = p.size();
      p.id.push_back(id);
      p.type.push_back(static_cast<int>(v[1]));
      p.radius.push_back(0.5 * v[2]);
      p.density.push_back(v[3]);
      p.position.push_back({v[4], v[5], v[6]});
    } else if (section == "Velocities") {
      if (w.size() != 7)
        fail("a Velocities line of atom_style sphere has 7 values (id vx vy vz wx wy wz), got " +
             std::to_string(w.size()));
      double v[7];
      for (int k = 0; k < 7; ++k)
        if (!is_number(w[k], v[k]) || !std::isfinite(v[k])) fail("'" + w[k] + "' is not a number");
      const auto it = index_of_id.find(static_cast<long long>(v[0]));
      if (it == index_of_id.end()) fail("velocity for unknown atom id " + w[0]);
      p.velocity.resize(p.size());
      p.spin.resize(p.size());
      p.velocity[it->second] = {v[1], v[2], v[3]};
      p.spin[it->second] = {v[4], v[5], v[6]};
    }  // other sections (Masses, coefficients, Bonds ...) are not needed for a sphere bed
  }
  if (n_atoms < 0) throw std::invalid_argument(name + ": LAMMPS data has no 'N atoms' line");
  if (static_cast<long long>(p.size()) != n_atoms)
    throw std::invalid_argument(name + ": header says " + std::to_string(n_atoms) +
                                " atoms but the Atoms section has " + std::to_string(p.size()));
  if (p.size() == 0) throw std::invalid_argument(name + ": LAMMPS data has no atoms");
  if (!p.velocity.empty()) {  // atoms listed after the Velocities section got none
    p.velocity.resize(p.size());
    p.spin.resize(p.size());
  }
  if (box) *box = b;
  return p;
}

ParticleData read_lammps_data(const std::string& path, LammpsBox* box) {
  return parse_lammps_data(read_text_file(path), path, box);
}

std::string format_lammps_data(const ParticleData& p, const LammpsBox& box,
                               double default_density_kg_m3) {
  p.validate();
  if (p.density.empty() && !(default_density_kg_m3 > 0))
    throw std::invalid_argument(
        "LAMMPS data needs a density per atom: give ParticleData::density or a default > 0");
  int types = 1;
  for (int t : p.type) types = std::max(types, t);
  std::ostringstream s;
  s.precision(17);
  s << "LAMMPS data file (atom_style sphere, units si) written by furrow\n\n"
    << p.size() << " atoms\n"
    << types << " atom types\n\n"
    << box.lo.x << " " << box.hi.x << " xlo xhi\n"
    << box.lo.y << " " << box.hi.y << " ylo yhi\n"
    << box.lo.z << " " << box.hi.z << " zlo zhi\n\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    s << (p.id.empty() ? static_cast<std::int64_t>(i + 1) : p.id[i]) << " "
      << (p.type.empty() ? 1 : p.type[i]) << " " << 2 * p.radius[i] << " "
      << (p.density.empty() ? default_density_kg_m3 : p.density[i]) << " " << p.position[i].x << " "
      << p.position[i].y << " " << p.position[i].z << "\n";
  if (!p.velocity.empty()) {
    s << "\nVelocities\n\n";
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 w = p.spin.empty() ? Vec3{} : p.spin[i];
      s << (p.id.empty() ? static_cast<std::int64_t>(i + 1) : p.id[i]) << " " << p.velocity[i].x
        << " " << p.velocity[i].y << " " << p.velocity[i].z << " " << w.x << " " << w.y << " "
        << w.z << "\n";
    }
  }
  return s.str();
}

void write_lammps_data(const std::string& path, const ParticleData& p, const LammpsBox& box,
                       double default_density_kg_m3) {
  write_text_file(path, format_lammps_data(p, box, default_density_kg_m3));
}

}  // namespace furrow::dem::io
