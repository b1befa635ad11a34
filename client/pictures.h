#pragma once
// Disturbance pictures of one run as standalone SVG (docs/measurements.md, "Pictures"), as the
// study shows them: a top view of disturbed soil with the tool path (its figures 16 and 31) and
// a furrow cross-section, surface before and after (figures 32 and 34). Every picture's caption
// names the run, fidelity, seed and model version that produced it.
#include <string>

#include "furrow/v1/study_service.pb.h"

namespace furrow::client {

// Whether the run's summary carries a top view / cross-section profiles.
bool has_top_view(const furrow::v1::Run& run);
bool has_cross_section(const furrow::v1::Run& run);

// Top view: each horizontal run of consecutive disturbed cells is one
// <rect class="disturbed" data-cells="N">, so the picture stays small; the data-cells sum is the
// number of disturbed cells. Throws std::invalid_argument when the raster is inconsistent.
std::string top_view_svg(const furrow::v1::Run& run);
// Cross-section: the surface before and after across the furrow (absolute heights, mm).
std::string cross_section_svg(const furrow::v1::Run& run);

// Particle sections (docs/measurements.md, "Pictures"): the slab along the tool path with the
// tool mid-way through the bin (the study's figure 34) and the slab across the furrow after the
// pass (its figure 32). One <circle class="disturbed"> or <circle class="undisturbed"> per
// particle in the slab, the tool's outline as <path class="tool">. Throws std::invalid_argument
// when the section's arrays differ in length.
enum class Section { kRunning, kAfter };
bool has_section(const furrow::v1::Run& run, Section which);
std::string particle_section_svg(const furrow::v1::Run& run, Section which);

// "run R (label): fidelity F, seed S, model M" for captions.
std::string provenance(const furrow::v1::Run& run);

}  // namespace furrow::client
