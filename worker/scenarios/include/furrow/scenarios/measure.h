#pragma once
// Soil-disturbance measurements (docs/measurements.md gives each rule and its parameters).
// Frame as in bed.h: x lateral, y travel, z up; particle arrays indexed by stable particle id.
#include <optional>
#include <string>
#include <vector>

#include "furrow/dem/simulation.h"
#include "furrow/dem/vec3.h"

namespace furrow::scenarios {

struct Snapshot {
  std::vector<dem::Vec3> positions;
  std::vector<double> radii;
};
// Positions and radii in stable-id order.
Snapshot snapshot(const dem::Simulation& sim);

// Disturbed: displaced more than threshold between `before` and `after` (study: 5 mm).
std::vector<bool> disturbed(const Snapshot& before, const Snapshot& after, double threshold_m);

// Bulk-edge rule for the lateral throw in one slice and on one side: the farthest disturbed
// particle (from the furrow centre line) that has >= min_neighbours other disturbed particles
// within radius_d particle diameters (centre distance, 3D). Percentile rule: the given
// percentile of the lateral distances instead (used when percentile > 0).
struct EdgeRule {
  int min_neighbours = 3;
  double radius_d = 2.5;
  double percentile = 0;  // 0: neighbour rule; e.g. 95 or 98: percentile rule
  std::string label() const;
};

struct ThrowSettings {
  double furrow_x_m = 0;
  std::vector<double> stations_y_m;
  double slice_thickness_m = 0.01;
  double particle_diameter_m = 0.005;
};

struct ThrowResult {
  std::vector<double> station_y_m, left_m, right_m;  // per station (0 where nothing thrown)
  double left_m_mean = 0, right_m_mean = 0, total_m_mean = 0;
};

// Lateral throw per side (left: -x side, right: +x side) at each station, and means.
ThrowResult lateral_throw(const Snapshot& after, const std::vector<bool>& moved,
                          const ThrowSettings& settings, const EdgeRule& rule);

// Surface-height change across the bin: in x bins of `bin_m` from x_lo to x_hi, the top of the
// highest particle (z + r) per (x bin, y bin of bin_m) over y in [y_lo, y_hi], after minus
// before, averaged over the y bins. Negative = furrow, positive = ridge of thrown soil.
struct Profile {
  std::vector<double> x_m, dz_m;
};
Profile surface_change(const Snapshot& before, const Snapshot& after, double x_lo, double x_hi,
                       double y_lo, double y_hi, double bin_m);

// Cross-section area of disturbed bulk soil: disturbed solid volume with initial y in
// [y_lo, y_hi], divided by the length and by the bed's solid fraction.
double disturbed_area(const Snapshot& before, const std::vector<bool>& moved, double y_lo,
                      double y_hi, double solid_fraction);

// Soil heaped ahead of a travelling tool (the surcharge on the McKyes wedge's failure wedge,
// PHYSICS.md section 10): in `bins` bins along travel of `bin` each, starting at y_front, the
// rise of the surface (top of the highest particle per cell of `bin` x `bin`, as in
// surface_change) from `before` to `now`, averaged over the cells of x in [x_lo, x_hi].
std::vector<double> surface_rise_ahead(const Snapshot& before, const Snapshot& now, double x_lo,
                                       double x_hi, double y_front, double bin, int bins);

// Vertical throw height: max over time of (z_i - z_surface) for disturbed particles inside a
// box that moves with the tool (call update() every few history samples).
class ThrowHeightTracker {
 public:
  ThrowHeightTracker(const Snapshot& before, double surface_z, double threshold_m)
      : before_(before), zs_(surface_z), threshold_(threshold_m) {}
  void update(const dem::Simulation& sim, double y_lo, double y_hi, double x_lo, double x_hi);
  std::optional<double> max_height() const { return max_; }

 private:
  const Snapshot& before_;
  double zs_, threshold_;
  std::optional<double> max_;
};

}  // namespace furrow::scenarios
