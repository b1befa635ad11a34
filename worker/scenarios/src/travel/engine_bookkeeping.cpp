// The engine's bookkeeping, for the cost of a run (docs/models.md, "Neighbour search" and
// "Sleeping soil"): rebuilds, wall refreshes, the share of ball-steps asleep, and the bonds broken.
#include "measurement.h"

namespace furrow::scenarios::travel {
namespace {

class EngineBookkeeping : public TravelMeasurement {
 public:
  void finish(const TravelContext& c, const dem::Simulation& sim, ScenarioResult& r) override {
    r.steps = static_cast<std::int64_t>(sim.stats().steps);
    r.timestep_s = sim.timestep();
    r.metrics.push_back(
        {"neighbour_rebuilds", static_cast<double>(sim.stats().neighbour_rebuilds)});
    r.metrics.push_back({"wall_refreshes", static_cast<double>(sim.stats().wall_refreshes)});
    if (c.spec.sleeping_soil && r.steps > 0 && sim.size() > 0)  // the integration work saved
      r.metrics.push_back({"asleep_ball_step_fraction",
                           static_cast<double>(sim.stats().asleep_ball_steps) /
                               (static_cast<double>(r.steps) * static_cast<double>(sim.size()))});
    const dem::BondCounts bc = sim.bonds();
    r.bonds_broken_tension = static_cast<std::int64_t>(bc.broken_tension);
    r.bonds_broken_shear = static_cast<std::int64_t>(bc.broken_shear);
  }
};

}  // namespace

std::unique_ptr<TravelMeasurement> make_engine_bookkeeping() {
  return std::make_unique<EngineBookkeeping>();
}

}  // namespace furrow::scenarios::travel
