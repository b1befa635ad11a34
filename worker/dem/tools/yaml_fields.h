#pragma once
// Typed, path-naming access to YAML scene nodes (errors say which field and what was wanted).
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>

#include "furrow/dem/vec3.h"

namespace furrow::dem::scene {

// Throws if `node` (a map) has a key not in `allowed`, naming the key and the allowed keys.
void check_keys(const YAML::Node& node, const std::string& path,
                std::initializer_list<const char*> allowed);
void require_map(const YAML::Node& node, const std::string& path);
double get_double(const YAML::Node& node, const std::string& path);
long long get_int(const YAML::Node& node, const std::string& path);
bool get_bool(const YAML::Node& node, const std::string& path);
std::string get_string(const YAML::Node& node, const std::string& path);
Vec3 get_vec3(const YAML::Node& node, const std::string& path);

// Reads map[key] into `out` if present (leaves the default otherwise).
inline void read(const YAML::Node& map, const std::string& path, const char* key, double& out) {
  if (map[key]) out = get_double(map[key], path + "." + key);
}
inline void read(const YAML::Node& map, const std::string& path, const char* key, int& out) {
  if (map[key]) out = static_cast<int>(get_int(map[key], path + "." + key));
}
inline void read(const YAML::Node& map, const std::string& path, const char* key, bool& out) {
  if (map[key]) out = get_bool(map[key], path + "." + key);
}
inline void read(const YAML::Node& map, const std::string& path, const char* key, Vec3& out) {
  if (map[key]) out = get_vec3(map[key], path + "." + key);
}

}  // namespace furrow::dem::scene
