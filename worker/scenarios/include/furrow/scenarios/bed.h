#pragma once
// Soil-bed preparation as the study made its beds (shared/data/geometry.md): particles poured
// in batches into the bin, settled unbonded until the mean kinetic energy per particle is below
// a threshold, trimmed at the bed height, relaxed; bonds are installed when the bed is loaded
// into a run (they are installed force-free, so the settled packing stays in equilibrium).
// A bed is deterministic from (soil contact parameters, bin, particle size, seed, engine
// version) and cached on disk by content hash.
//
// Frame: x lateral (bin centre line x = 0), y travel (0 .. length), z up (floor z = 0).
// The vane can is a cylinder of radius bin_width/2 with its axis on x = y = 0.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "furrow/dem/simulation.h"
#include "furrow/scenarios/scenario.h"

namespace furrow::scenarios {

// The study's settling criterion: total kinetic energy below 0.001 J for its 228,978 particles
// of 5 mm. Per particle that is 4.4e-9 J, an rms speed of 7.1 mm/s for a 5 mm sphere; other
// particle sizes keep that speed: threshold per particle = settle_energy_j / 228978 * (d/5mm)^3.
double settle_threshold_per_particle_j(const Bed& bed);

struct BedState {
  std::vector<dem::Vec3> positions;
  std::vector<double> radii;
  double surface_z_m = 0;      // the original surface (trim height)
  double solid_fraction = 0;   // of the trimmed bed below the surface
  double prepare_seconds = 0;  // wall time spent preparing (0 when read from the cache)
  bool from_cache = false;
  bool settled = false;  // the energy criterion was met (else the step cap was hit)
  std::int64_t settle_steps = 0;
  std::string hash;
};

// Content hash of everything the packing depends on (hex, 16 digits).
std::string bed_hash(const Bed& bed);

// Prepares (or reads from `cache_dir` when non-empty) the bed. `cancelled` is polled every
// few hundred steps; `progress` gets 0..1. Throws std::invalid_argument for bad bins.
BedState prepare_bed(const Bed& bed, const std::filesystem::path& cache_dir,
                     const std::function<bool()>& cancelled = {},
                     const std::function<void(double)>& progress = {});

// Adds the bin walls and the particles to `sim` (which must be empty), then installs bonds
// (gap <= 0) when the soil has a bond modulus, with strength scaled by
// (1 + strength_depth_gradient_per_m * depth below the surface). Returns the bin wall index.
std::size_t load_bed(dem::Simulation& sim, const Bed& bed, const BedState& state,
                     double strength_depth_gradient_per_m = 0);

// Bin walls only, with the given contact model (load_bed: the soil's; preparation: the pour's).
std::size_t add_bin(dem::Simulation& sim, const Bed& bed, const dem::LinearContactParams& wall);

// Cache file I/O (binary, little-endian doubles; see docs/scenarios.md).
void write_bed_file(const std::filesystem::path& file, const BedState& state);
bool read_bed_file(const std::filesystem::path& file, BedState& state);

}  // namespace furrow::scenarios
