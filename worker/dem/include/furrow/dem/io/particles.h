#pragma once
// Particle files: VTK XML PolyData snapshots (ParaView), CSV beds and LAMMPS/LIGGGHTS data
// files (atom_style sphere). Plain arrays, independent of the Simulation. SI units throughout.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "furrow/dem/vec3.h"

namespace furrow::dem::io {

// One set of particles. position and radius have n entries; every other array is either empty
// (absent) or has n entries.
struct ParticleData {
  std::vector<Vec3> position;      // m
  std::vector<double> radius;      // m
  std::vector<Vec3> velocity;      // m/s
  std::vector<Vec3> spin;          // rad/s
  std::vector<std::int64_t> id;    // stable ids
  std::vector<Vec3> displacement;  // m, since a reference state
  std::vector<double> density;     // kg/m^3
  std::vector<int> type;           // LAMMPS atom type (1 when absent)

  std::size_t size() const { return position.size(); }
  // Throws std::invalid_argument naming the array whose length is wrong.
  void validate() const;
};

// --- VTK XML PolyData (.vtp, ASCII): one vertex per particle, point arrays radius, and when
// present velocity, spin, id, displacement, density. `time_s` goes to the TimeValue field.
std::string format_vtp(const ParticleData& particles, double time_s);
void write_vtp(const std::string& path, const ParticleData& particles, double time_s);
// A ParaView collection (.pvd) listing (time, file) pairs; file names relative to the .pvd.
void write_pvd(const std::string& path,
               const std::vector<std::pair<double, std::string>>& time_and_file);

// --- CSV: columns x,y,z,r[,vx,vy,vz] (m, m/s). A header line naming the columns is optional
// (written always); with a header, columns are matched by name (x, y, z, r or radius, vx, vy,
// vz, id, density) and others are an error. Lines starting with '#' are comments.
ParticleData parse_particles_csv(const std::string& text, const std::string& name = "<memory>");
ParticleData read_particles_csv(const std::string& path);
std::string format_particles_csv(const ParticleData& particles);
void write_particles_csv(const std::string& path, const ParticleData& particles);

// --- LAMMPS data file, atom_style sphere (LIGGGHTS uses the same): "Atoms # sphere" lines
// id type diameter density x y z [ix iy iz], optional "Velocities" lines id vx vy vz wx wy wz.
// Values are taken as SI (LAMMPS "units si"); other sections (Masses, ...) are skipped.
struct LammpsBox {
  Vec3 lo, hi;  // m
};
ParticleData parse_lammps_data(const std::string& text, const std::string& name = "<memory>",
                               LammpsBox* box = nullptr);
ParticleData read_lammps_data(const std::string& path, LammpsBox* box = nullptr);
// density must be present or default_density_kg_m3 > 0 is used for every atom.
std::string format_lammps_data(const ParticleData& particles, const LammpsBox& box,
                               double default_density_kg_m3 = 0);
void write_lammps_data(const std::string& path, const ParticleData& particles, const LammpsBox& box,
                       double default_density_kg_m3 = 0);

// Whole-file helpers shared by the readers and writers.
std::string read_text_file(const std::string& path);
void write_text_file(const std::string& path, const std::string& text);

}  // namespace furrow::dem::io
