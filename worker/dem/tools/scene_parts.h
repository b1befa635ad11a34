#pragma once
// The sections of a scene file, each parsed by its own file.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "scene.h"

namespace furrow::dem::scene {

ModelParams parse_model(const YAML::Node& node, const std::string& path);
LinearContactParams parse_linear(const YAML::Node& node, const std::string& path,
                                 LinearContactParams defaults);
std::vector<ParticleSpec> parse_particles(const YAML::Node& node, const std::string& path,
                                          const std::string& base_dir);
WallSpec parse_wall(const YAML::Node& node, const std::string& path, const std::string& base_dir,
                    const ModelParams& model, std::size_t index);
// base_dir / file unless file is absolute.
std::string resolve(const std::string& base_dir, const std::string& file);

}  // namespace furrow::dem::scene
