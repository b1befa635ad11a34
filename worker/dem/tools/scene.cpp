// Top level of a scene file: name, model, particles, walls, run, output.
#include "scene.h"

#include <filesystem>
#include <set>
#include <stdexcept>

#include "furrow/dem/io/particles.h"
#include "scene_parts.h"
#include "yaml_fields.h"

namespace furrow::dem::scene {

std::string resolve(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  if (p.is_absolute() || base_dir.empty()) return file;
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

Scene parse_scene(const std::string& yaml_text, const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("scene: not valid YAML: ") + e.what());
  }
  check_keys(root, "scene", {"name", "model", "particles", "walls", "run", "output"});
  Scene s;
  s.name = root["name"] ? get_string(root["name"], "name") : "scene";
  s.params = parse_model(root["model"], "model");
  s.particles = parse_particles(root["particles"], "particles", base_dir);
  if (const YAML::Node walls = root["walls"]) {
    if (!walls.IsSequence()) throw std::invalid_argument("scene: walls: expected a list of walls");
    std::set<std::string> names;
    for (std::size_t i = 0; i < walls.size(); ++i) {
      WallSpec w = parse_wall(walls[i], "walls[" + std::to_string(i) + "]", base_dir, s.params, i);
      if (!names.insert(w.name).second)
        throw std::invalid_argument("scene: walls[" + std::to_string(i) + "].name: '" + w.name +
                                    "' is used twice (wall names must be unique)");
      s.walls.push_back(std::move(w));
    }
  }
  if (s.particles.empty() && s.walls.empty())
    throw std::invalid_argument("scene: has neither particles nor walls");

  const YAML::Node run = root["run"];
  if (!run) throw std::invalid_argument("scene: needs a 'run' section (steps or time_s)");
  check_keys(run, "run", {"steps", "time_s", "install_bonds"});
  if (static_cast<bool>(run["steps"]) == static_cast<bool>(run["time_s"]))
    throw std::invalid_argument("scene: run: give exactly one of 'steps' or 'time_s'");
  if (run["steps"]) {
    const long long n = get_int(run["steps"], "run.steps");
    if (n <= 0) throw std::invalid_argument("scene: run.steps: must be > 0");
    s.steps = static_cast<std::size_t>(n);
  } else {
    s.time_s = get_double(run["time_s"], "run.time_s");
    if (!(s.time_s > 0)) throw std::invalid_argument("scene: run.time_s: must be > 0 (s)");
  }
  if (const YAML::Node b = run["install_bonds"]) {
    check_keys(b, "run.install_bonds", {"at_step", "max_gap_m"});
    s.install_bonds = true;
    if (b["at_step"]) {
      const long long k = get_int(b["at_step"], "run.install_bonds.at_step");
      if (k < 0) throw std::invalid_argument("scene: run.install_bonds.at_step: must be >= 0");
      s.bond_step = static_cast<std::size_t>(k);
    }
    read(b, "run.install_bonds", "max_gap_m", s.bond_max_gap_m);
    if (s.bond_max_gap_m < 0)
      throw std::invalid_argument("scene: run.install_bonds.max_gap_m: must be >= 0 (m)");
  }

  s.output_dir = resolve(base_dir, s.name + "-out");
  if (const YAML::Node out = root["output"]) {
    check_keys(out, "output", {"directory", "wall_history_every", "vtk_every", "vtk_format"});
    if (out["directory"])
      s.output_dir = resolve(base_dir, get_string(out["directory"], "output.directory"));
    auto every = [&](const char* key, std::size_t& v) {
      if (!out[key]) return;
      const long long k = get_int(out[key], std::string("output.") + key);
      if (k < 0)
        throw std::invalid_argument(std::string("scene: output.") + key + ": must be >= 0");
      v = static_cast<std::size_t>(k);
    };
    every("wall_history_every", s.wall_history_every);
    every("vtk_every", s.vtk_every);
    if (out["vtk_format"]) {
      const std::string f = get_string(out["vtk_format"], "output.vtk_format");
      if (f != "binary" && f != "ascii")
        throw std::invalid_argument("scene: output.vtk_format: '" + f +
                                    "' is not a format (allowed: binary, ascii)");
      s.vtk_binary = f == "binary";
    }
  }
  return s;
}

Scene load_scene(const std::string& path) {
  std::string text;
  try {
    text = io::read_text_file(path);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(std::string("scene: ") + e.what());
  }
  return parse_scene(text, std::filesystem::path(path).parent_path().string());
}

}  // namespace furrow::dem::scene
