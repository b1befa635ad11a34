#include "furrow/loop/run_cache.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "furrow/dem/version.h"

namespace furrow::loop {
namespace {

std::string exact(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

std::string run_key(const SimRequest& r) {
  const auto& p = r.point;
  const auto& e = r.effects;
  std::ostringstream k;
  k << dem::model_version() << " " << r.fidelity << " seed " << r.seed << " " << p.tool << " "
    << (p.soil.empty() ? std::string("-") : p.soil);
  for (double v : {p.gang_deg, p.tilt_deg, p.depth_m, p.speed_m_s, e.rolling_resistance,
                   e.tool_friction_factor, e.tool_adhesion_pa, e.bearing_torque_nm,
                   e.strength_depth_gradient_per_m, e.rate_damping_per_m_s, e.bond_radius_factor})
    k << " " << exact(v);
  k << (e.free_rolling_disc ? " free" : " imposed");
  return k.str();
}

RunCache::RunCache(std::string path) : path_(std::move(path)) {
  if (path_.empty()) return;
  std::ifstream in(path_);
  std::string line;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline after it: cut short by a crash
    const auto tab = line.find('\t');
    if (tab == std::string::npos) continue;
    Outputs o;
    std::istringstream values(line.substr(tab + 1));
    std::string kv;
    while (values >> kv) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) continue;
      o[output_from_name(kv.substr(0, eq))] = std::stod(kv.substr(eq + 1));
    }
    runs_[line.substr(0, tab)] = o;
  }
}

const Outputs* RunCache::find(const std::string& key) const {
  const auto it = runs_.find(key);
  return it == runs_.end() ? nullptr : &it->second;
}

void RunCache::add(const std::string& key, const Outputs& o) {
  runs_[key] = o;
  if (path_.empty()) return;
  std::ofstream out(path_, std::ios::app);
  out << key << "\t";
  for (std::size_t k = 0; k < kOutputCount; ++k)
    if (o.values[k]) out << " " << output_name(static_cast<Output>(k)) << "=" << exact(*o.values[k]);
  out << "\n" << std::flush;
}

}  // namespace furrow::loop
