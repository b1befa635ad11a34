// Named fidelities (docs/scenarios.md): particle size and bin per tool kind.
#include <stdexcept>
#include <string>

#include "furrow/scenarios/scenario.h"

namespace furrow::scenarios {

void apply_fidelity(const std::string& fidelity, ToolKind tool, Bed& bed) {
  double d = 0;
  if (fidelity == "test" || fidelity == "coarse")
    d = 0.010;
  else if (fidelity == "medium")
    d = 0.0075;
  else if (fidelity == "paper")
    d = 0.005;
  else
    throw std::invalid_argument("fidelity '" + fidelity +
                                "' unknown; valid names: test, coarse, medium, paper");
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
