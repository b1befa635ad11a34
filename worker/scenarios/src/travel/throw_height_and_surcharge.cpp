// Every fifth sample in the steady window: the highest soil thrown in front of the tool (the
// study's vertical throw height) and the surface's rise ahead of it (the wedge's surcharge
// q = gamma h, tests/scenarios/blade_test.cpp), in bins of one diameter over three tool depths:
// past the failure wedge's surface length d (cot alpha + cot beta), 1.2 - 2 d for a vertical blade.
#include <algorithm>
#include <cmath>
#include <string>

#include "measurement.h"

namespace furrow::scenarios::travel {
namespace {

constexpr int kHeightEvery = 5;         // history samples between scans
constexpr double kHeightWindowM = 0.1;  // throw-height box: this far ahead of the tool front
constexpr double kSurchargeDepths = 3;  // surface-rise profile: this many tool depths ahead

class ThrowHeightAndSurcharge : public TravelMeasurement {
 public:
  explicit ThrowHeightAndSurcharge(const TravelContext& c)
      : height_(c.before, c.spec.bed.bed_depth_m, c.spec.disturbed_threshold_m),
        bins_(std::max(4, static_cast<int>(std::ceil(kSurchargeDepths * c.spec.point.depth_m /
                                                     c.spec.bed.soil.particle_diameter_m)))),
        rise_sum_(static_cast<std::size_t>(bins_), 0.0) {}

  void on_sample(const TravelContext& c, const dem::Simulation& sim,
                 const TravelSample& s) override {
    if (!s.in_window || s.index % kHeightEvery != 0) return;
    const Placement& pl = c.place;
    const double dp = c.spec.bed.soil.particle_diameter_m, front = s.y_ref_m + pl.ahead_m;
    height_.update(sim, s.y_ref_m - dp, front + kHeightWindowM, pl.x_lo_m - 2 * dp,
                   pl.x_hi_m + 2 * dp);
    const std::vector<double> rise =
        surface_rise_ahead(c.before, snapshot(sim), pl.x_lo_m, pl.x_hi_m, front, dp, bins_);
    for (std::size_t k = 0; k < rise.size(); ++k) rise_sum_[k] += rise[k];
    ++scans_;
  }
  void finish(const TravelContext&, const dem::Simulation&, ScenarioResult& r) override {
    r.throw_height_m = height_.max_height();
    for (std::size_t k = 0; k < rise_sum_.size() && scans_ > 0; ++k)
      r.metrics.push_back({"surcharge_rise_m_" + std::to_string(k), rise_sum_[k] / scans_});
  }

 private:
  ThrowHeightTracker height_;
  int bins_;
  std::vector<double> rise_sum_;
  int scans_ = 0;
};

}  // namespace

std::unique_ptr<TravelMeasurement> make_throw_height_and_surcharge(const TravelContext& c) {
  return std::make_unique<ThrowHeightAndSurcharge>(c);
}

}  // namespace furrow::scenarios::travel
