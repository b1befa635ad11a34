#pragma once
// Disturbance pictures and particle snapshots of one run (docs/measurements.md, "Pictures" and
// "Snapshots"): the data behind the study's top views of disturbed soil (its figures 16 and 31)
// and furrow cross-sections (figures 32 and 34). Frame as in bed.h: x lateral, y travel, z up.
#include <cstdint>
#include <string>
#include <vector>

#include "furrow/scenarios/measure.h"
#include "furrow/scenarios/scenario.h"

namespace furrow::scenarios {

// The top view (struct TopView in scenario.h). Particles are binned by their FINAL centre (where
// the soil lies after the pass, as seen from above). Per cell:
//   top_disturbed       1 when the highest particle in the column (largest z + r) is disturbed:
//                       what the study's top views show (particles turn orange above 5 mm);
//   disturbed_fraction  disturbed particles / particles in the column (0 for an empty column);
//   surface_rise_m      top of the column after minus before (before: binned by initial centre);
//                       0 where either state has no particle in the column.
// Rasterises [x_lo, x_hi] x [y_lo, y_hi] (the bin). cell_m > 0; `moved` is disturbed(before,
// after, threshold). Throws std::invalid_argument naming the bad argument.
TopView top_view(const Snapshot& before, const Snapshot& after, const std::vector<bool>& moved,
                 double x_lo, double x_hi, double y_lo, double y_hi, double cell_m);

// Absolute surface heights across the furrow, before and after, in x bins of bin_m from x_lo to
// x_hi: per (x bin, y bin) the top of the highest particle (z + r), averaged over the y bins in
// [y_lo, y_hi] that hold a particle in that state.
struct SurfaceProfiles {
  std::vector<double> x_m, before_z_m, after_z_m;
};
SurfaceProfiles surface_profiles(const Snapshot& before, const Snapshot& after, double x_lo,
                                 double x_hi, double y_lo, double y_hi, double bin_m);

// The final particle state as VTK XML PolyData (ASCII): point arrays radius, id, displacement
// (after - before, m) and disturbed (UInt8, 1 when displaced more than the threshold). ParaView
// opens it directly; time_s goes to the TimeValue field.
std::string snapshot_vtp(const Snapshot& before, const Snapshot& after,
                         const std::vector<bool>& moved, double time_s);

}  // namespace furrow::scenarios

namespace furrow::scenarios {

// Fills res.top_view (over the whole bin, cells of max(spec.picture_cell_m, particle diameter)),
// surface_z_m, disturbed_threshold_m and, when spec.snapshot, snapshot_vtp. Called by the
// travelling runs.
void add_pictures(const ScenarioSpec& spec, const Snapshot& before, const Snapshot& after,
                  const std::vector<bool>& moved, double time_s, ScenarioResult& res);

}  // namespace furrow::scenarios
