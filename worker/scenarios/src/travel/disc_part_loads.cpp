// The disc's load by part over the steady window (cutting face, back face, bevel band): which
// part of the tool carries which force (docs/measurements.md). A touching ball is on the cutting
// face's side when its centre lies before the face's plane, on the back face when behind it within
// the back face's radius, on the band otherwise (the band's normal leans back by 34 deg: its balls
// sit beyond the back radius). A fourth part: the band's balls ahead of the disc's axis along
// travel, where the rolling rim comes down into the soil (the rest: where it rises out of it).
#include <array>
#include <string>

#include "measurement.h"

namespace furrow::scenarios::travel {
namespace {

using dem::Vec3;

class DiscPartLoads : public TravelMeasurement {
 public:
  void on_sample(const TravelContext& c, const dem::Simulation& sim,
                 const TravelSample& s) override {
    if (!s.in_window) return;
    const DiscTool& dt = c.spec.tool.disc;
    const Vec3 o = sim.wall_origin(c.wall), axis = c.place.spin_axis;  // axis: face -> back
    for (const auto& pf : sim.wall_particle_forces(c.wall)) {
      const Vec3 d = sim.position(pf.particle) - o;
      const double z = dot(d, axis), rho = norm(d - axis * z);
      // the face the bevel turns away from by the side alone, the other by the radius
      const int part = dt.bevel_on_cutting_side
                           ? (z > dt.thickness_m ? 1 : rho <= dt.back_radius_m ? 0 : 2)
                           : (z < 0 ? 0 : rho <= dt.back_radius_m ? 1 : 2);
      load_[static_cast<std::size_t>(part)] += pf.force;
      if (part == 2 && d.y > 0) load_[3] += pf.force;  // travel is +y
    }
    ++samples_;
  }
  void finish(const TravelContext&, const dem::Simulation&, ScenarioResult& r) override {
    if (samples_ == 0) return;
    static const char* kPart[4] = {"face", "back", "band", "band_ahead"};
    for (std::size_t k = 0; k < 4; ++k) {
      const Vec3 f = load_[k] / static_cast<double>(samples_);
      const std::string q = std::string("disc_") + kPart[k];
      r.metrics.push_back({q + "_draft_n", -f.y});
      r.metrics.push_back({q + "_vertical_n", f.z});
      r.metrics.push_back({q + "_lateral_n", -f.x});
    }
  }

 private:
  std::array<Vec3, 4> load_{};  // 0 cutting face, 1 back face, 2 band, 3 the band ahead
  int samples_ = 0;
};

}  // namespace

std::unique_ptr<TravelMeasurement> make_disc_part_loads() {
  return std::make_unique<DiscPartLoads>();
}

}  // namespace furrow::scenarios::travel
