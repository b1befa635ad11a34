#pragma once
// A scene file (YAML, docs/scene-format.md) parsed into plain engine inputs: model parameters,
// particles, walls with pose and motion, run length and outputs. Parsing validates everything:
// an unknown key is an error naming the key and the allowed keys; a bad value names its field.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "furrow/dem/params.h"
#include "furrow/dem/wall.h"

namespace furrow::dem::scene {

struct ParticleSpec {
  Vec3 position;  // m
  double radius = 0;
  double density = 0;  // kg/m^3
  Vec3 velocity;       // m/s
  Vec3 spin;           // rad/s
};

struct WallSpec {
  std::string name;  // unique, used in output file names
  std::string type;  // plane, box, block, cylinder, disc, mesh
  std::unique_ptr<Wall> geometry;
  WallPose pose;
  WallMotion motion;
  LinearContactParams material;
  bool fixed_reference = false;  // moments about `reference` (world) instead of the wall origin
  Vec3 reference;
};

struct Scene {
  std::string name;
  ModelParams params;
  std::vector<ParticleSpec> particles;
  std::vector<WallSpec> walls;
  // Run length: exactly one of steps > 0 or time_s > 0.
  std::size_t steps = 0;
  double time_s = 0;
  bool install_bonds = false;
  std::size_t bond_step = 0;  // install bonds after this many steps (0 = before the first)
  double bond_max_gap_m = 0;
  std::string output_dir;              // absolute or relative to the working directory
  std::size_t wall_history_every = 0;  // steps; 0 = no wall history
  std::size_t vtk_every = 0;           // steps; 0 = no snapshots
  bool vtk_binary = true;              // raw appended binary (false: ASCII)
};

// Parses YAML text; relative file names (STL, CSV, LAMMPS data, output directory) are taken
// relative to base_dir. Throws std::invalid_argument with the field path in the message.
Scene parse_scene(const std::string& yaml_text, const std::string& base_dir);
Scene load_scene(const std::string& path);

}  // namespace furrow::dem::scene
