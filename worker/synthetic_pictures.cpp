// The synthetic runner's made-up bed: a 0.2 m x 0.3 m lattice of 10 mm spheres, 3 layers, with
// the particles within 15 mm of the line x = 0 lifted by 20 mm and pushed sideways (a "furrow").
// Deterministic and tiny (1800 particles): a TEST DOUBLE for the service tests, not physics.
#include "synthetic_pictures.h"

#include <cmath>

#include "furrow/scenarios/pictures.h"
#include "summary_pictures.h"

namespace furrow::worker {

SyntheticArtefacts synthetic_artefacts(const v1::RunSpec& spec, v1::RunSummary& summary) {
  constexpr double kR = 0.005, kWidth = 0.2, kLength = 0.3, kHalfFurrow = 0.015, kThreshold = 0.005;
  constexpr int kLayers = 3;
  scenarios::Snapshot before, after;
  const int nx = static_cast<int>(kWidth / (2 * kR)), ny = static_cast<int>(kLength / (2 * kR));
  for (int k = 0; k < kLayers; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const dem::Vec3 p{-kWidth / 2 + (i + 0.5) * 2 * kR, (j + 0.5) * 2 * kR, (k + 0.5) * 2 * kR};
        before.positions.push_back(p);
        before.radii.push_back(kR);
        dem::Vec3 q = p;
        if (std::abs(p.x) < kHalfFurrow && k == kLayers - 1) {
          q.z += 0.02;                      // thrown up
          q.x += p.x < 0 ? -0.001 : 0.001;  // and a little sideways
        }
        after.positions.push_back(q);
        after.radii.push_back(kR);
      }
  const std::vector<bool> moved = scenarios::disturbed(before, after, kThreshold);
  scenarios::ScenarioResult r;
  r.top_view =
      scenarios::top_view(before, after, moved, -kWidth / 2, kWidth / 2, 0, kLength, 2 * kR);
  const scenarios::SurfaceProfiles prof =
      scenarios::surface_profiles(before, after, -kWidth / 2, kWidth / 2, 0.1, 0.2, 2 * kR);
  r.profile_x_m = prof.x_m;
  r.profile_before_z_m = prof.before_z_m;
  r.profile_after_z_m = prof.after_z_m;
  for (std::size_t i = 0; i < prof.x_m.size(); ++i)
    r.profile_z_m.push_back(prof.after_z_m[i] - prof.before_z_m[i]);
  r.profile_y_lo_m = 0.1;
  r.profile_y_hi_m = 0.2;
  r.surface_z_m = kLayers * 2 * kR;
  r.tool_path_x_m = 0;
  r.travel_start_y_m = -0.02;
  r.travel_end_y_m = kLength - 0.02;
  r.disturbed_threshold_m = kThreshold;
  add_pictures(r, summary);
  summary.clear_furrow_profile_x_m();
  summary.clear_furrow_profile_z_m();
  summary.mutable_furrow_profile_x_m()->Add(r.profile_x_m.begin(), r.profile_x_m.end());
  summary.mutable_furrow_profile_z_m()->Add(r.profile_z_m.begin(), r.profile_z_m.end());
  SyntheticArtefacts a;
  a.particles = static_cast<int>(before.positions.size());
  if (spec.measure().snapshots()) {
    a.snapshot_vtp = scenarios::snapshot_vtp(before, after, moved, 0.0);
    // Say what it is inside the file too: an XML comment after the declaration.
    const auto eol = a.snapshot_vtp.find('\n');
    a.snapshot_vtp.insert(eol + 1,
                          "<!-- furrow synthetic runner: TEST DOUBLE, made-up particles, not "
                          "physics -->\n");
  }
  return a;
}

}  // namespace furrow::worker
