// The draft, vertical and lateral force and the axial torque over the steady window, as block
// averages with their standard errors (docs/scenarios.md, "Steady window"), and the window's
// first and last step (the server recomputes the means from the stored history over them).
#include "furrow/scenarios/stats.h"
#include "measurement.h"

namespace furrow::scenarios::travel {
namespace {

constexpr int kStatBlocks = 10;

class WindowForces : public TravelMeasurement {
 public:
  void on_sample(const TravelContext&, const dem::Simulation&, const TravelSample& s) override {
    if (!s.in_window) return;
    if (draft_.empty()) first_step_ = s.history.step;
    last_step_ = s.history.step;
    draft_.push_back(s.history.draft_n);
    vertical_.push_back(s.history.vertical_n);
    lateral_.push_back(s.history.lateral_n);
    torque_.push_back(s.history.torque_nm);
  }
  void finish(const TravelContext&, const dem::Simulation&, ScenarioResult& r) override {
    r.window_first_step = first_step_;
    r.window_last_step = last_step_;
    r.draft_n = block_stat(draft_, kStatBlocks);
    r.vertical_n = block_stat(vertical_, kStatBlocks);
    r.lateral_n = block_stat(lateral_, kStatBlocks);
    r.torque_nm = block_stat(torque_, kStatBlocks);
  }

 private:
  std::vector<double> draft_, vertical_, lateral_, torque_;
  std::int64_t first_step_ = 0, last_step_ = 0;
};

}  // namespace

std::unique_ptr<TravelMeasurement> make_window_forces() { return std::make_unique<WindowForces>(); }

}  // namespace furrow::scenarios::travel
