// The measurements that read a running Simulation (kept apart so the pure rules link alone).
#include "furrow/scenarios/measure.h"

namespace furrow::scenarios {

Snapshot snapshot(const dem::Simulation& sim) {
  Snapshot s;
  const std::size_t n = sim.size();
  s.positions.resize(n);
  s.radii.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t id = sim.id(i);
    s.positions[id] = sim.position(i);
    s.radii[id] = sim.radius(i);
  }
  return s;
}

void ThrowHeightTracker::update(const dem::Simulation& sim, double y_lo, double y_hi, double x_lo,
                                double x_hi) {
  for (std::size_t i = 0; i < sim.size(); ++i) {
    const dem::Vec3 p = sim.position(i);
    if (p.y < y_lo || p.y > y_hi || p.x < x_lo || p.x > x_hi) continue;
    const std::size_t id = sim.id(i);
    if (id >= before_.positions.size() || norm(p - before_.positions[id]) <= threshold_) continue;
    const double h = p.z - zs_;
    if (!max_ || h > *max_) max_ = h;
  }
}

}  // namespace furrow::scenarios
