#include "yaml_fields.h"

#include <cmath>
#include <stdexcept>

namespace furrow::dem::scene {
namespace {
[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument("scene: " + path + ": " + what);
}
std::string shown(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  return n.IsSequence() ? "a list" : (n.IsMap() ? "a map" : "nothing");
}
}  // namespace

void require_map(const YAML::Node& node, const std::string& path) {
  if (!node.IsMap()) fail(path, "expected a map of keys, got " + shown(node));
}

void check_keys(const YAML::Node& node, const std::string& path,
                std::initializer_list<const char*> allowed) {
  require_map(node, path);
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (ok) continue;
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    throw std::invalid_argument("scene: unknown key '" + key + "' in " + path +
                                " (allowed: " + list + ")");
  }
}

double get_double(const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) fail(path, "expected a number, got " + shown(node));
  double v;
  if (!YAML::convert<double>::decode(node, v) || !std::isfinite(v))
    fail(path, "expected a finite number, got " + shown(node));
  return v;
}

long long get_int(const YAML::Node& node, const std::string& path) {
  const double v = get_double(node, path);
  if (v != std::floor(v) || std::abs(v) > 9e15)
    fail(path, "expected an integer, got " + shown(node));
  return static_cast<long long>(v);
}

bool get_bool(const YAML::Node& node, const std::string& path) {
  bool v;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v))
    fail(path, "expected true or false, got " + shown(node));
  return v;
}

std::string get_string(const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) fail(path, "expected a string, got " + shown(node));
  return node.Scalar();
}

Vec3 get_vec3(const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence() || node.size() != 3)
    fail(path, "expected a list of 3 numbers [x, y, z], got " + shown(node));
  return {get_double(node[0], path + "[0]"), get_double(node[1], path + "[1]"),
          get_double(node[2], path + "[2]")};
}

}  // namespace furrow::dem::scene
