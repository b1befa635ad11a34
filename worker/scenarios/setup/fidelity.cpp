// Named fidelities (docs/scenarios.md): particle size and bin per tool kind.
#include <stdexcept>
#include <string>

#include "furrow/scenarios/scenario.h"

namespace furrow::scenarios {

void apply_fidelity(const std::string& fidelity, ToolKind tool, Bed& bed) {
  double d = 0;
  if (fidelity == "mini")
    d = 0.020;
  else if (fidelity == "test" || fidelity == "coarse")
    d = 0.010;
  else if (fidelity == "medium")
    d = 0.0075;
  else if (fidelity == "paper")
    d = 0.005;
  else
    throw std::invalid_argument("fidelity '" + fidelity +
                                "' unknown; valid names: mini, test, coarse, medium, paper");
  // Moduli and stresses are scale-consistent (PFC deformability method): only the size changes.
  bed.soil.particle_diameter_m = d;
  bed.bed_depth_m = 0.1;
  if (tool == ToolKind::kVane) {
    bed.cylinder = true;
    bed.bin_width_m = 0.15;  // can radius 75 mm
    bed.bin_length_m = 0.15;
    bed.bin_height_m = 0.2;
    return;
  }
  bed.cylinder = false;
  if (fidelity == "mini") {
    // The cheapest bed that still runs the real DEM unchanged: the same soil parameters
    // (scale-consistent), 20 mm spheres (8x fewer per volume than 10 mm, a 2x longer step), a
    // bed of five particle layers. The blade's footprint along travel is its thickness, so its
    // bin is short; the disc needs room for its chord (0.25 m engaged at 50 mm, with the
    // one-diameter margins) plus a steady window; the hoe keeps the test bin's length.
    // Depths should be at least 2 particle diameters (40 mm): docs/scenarios.md.
    // The hoe's measured output is its throw (about 0.2 m in total): its bin keeps the study's
    // 0.4 m width so the throw is not cut off by the side walls.
    bed.bin_width_m = tool == ToolKind::kHoe ? 0.4 : 0.24;
    bed.bin_length_m = tool == ToolKind::kBlade ? 0.2 : tool == ToolKind::kDisc ? 0.4 : 0.3;
    bed.bin_height_m = 0.2;  // the pour needs 0.17 m above the floor
    bed.bed_depth_m = 0.1;
    return;
  }
  if (fidelity == "test") {
    // Narrow, short, shallow: the whole disc run in seconds on one core.
    bed.bin_width_m = 0.24;
    bed.bin_length_m = 0.3;
    bed.bin_height_m = 0.15;
    bed.bed_depth_m = 0.07;
    return;
  }
  bed.bin_width_m = 0.4;
  bed.bin_length_m = 0.6;
  bed.bin_height_m = tool == ToolKind::kDisc ? 0.3 : 0.2;  // soil-disc / soil-hoe bins
}

}  // namespace furrow::scenarios
