// Bed preparation: batches of jittered lattice particles poured into the bin, settled unbonded,
// trimmed, relaxed, cached by content hash (docs/scenarios.md, "Soil beds").
#include "furrow/scenarios/bed.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include "file_lock.h"
#include "furrow/dem/content_hash.h"
#include "furrow/dem/version.h"

namespace furrow::scenarios {
namespace {

// Bump when the preparation algorithm changes (old cache files then stop matching).
constexpr int kBedAlgorithmVersion = 2;
constexpr double kStudyParticles = 228978;
constexpr double kStudyDiameter = 0.005;
constexpr int kBatches = 3;                // the study poured 3 batches
constexpr double kPourFraction = 0.30;     // solid fraction of a freshly inserted batch
constexpr double kFillFactor = 1.15;       // settled height / trim height to aim for
constexpr double kSettledFraction = 0.58;  // poured random packing (for the particle count only)
constexpr std::int64_t kMaxSettleSteps = 400000;
// Physical-time cap per settling phase: a bed that has not met the criterion after this is
// used as it is and flagged (BedState::settled = false, a WARNING in the notes).
constexpr double kMaxSettleSeconds = 3.0;
constexpr std::int64_t kCheckEvery = 100;
// Minimum relaxation of a bed loaded with a modulus other than the one it settled with.
constexpr double kRelaxSeconds = 0.02;

// Portable uniform [0, 1): std distributions are implementation-defined, mt19937_64 is not.
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

void check_bed(const Bed& b) {
  auto bad = [](const std::string& f, double v, const std::string& range) {
    std::ostringstream o;
    o << "bed." << f << " = " << v << " out of range " << range;
    throw std::invalid_argument(o.str());
  };
  const double d = b.soil.particle_diameter_m;
  if (!(d >= 1e-3 && d <= 0.05)) bad("soil.particle_diameter_m", d, "[0.001, 0.05] m");
  if (!(b.bin_width_m >= 4 * d && b.bin_width_m <= 10))
    bad("bin_width_m", b.bin_width_m, "[4 d, 10] m");
  if (!b.cylinder && !(b.bin_length_m >= 4 * d && b.bin_length_m <= 20))
    bad("bin_length_m", b.bin_length_m, "[4 d, 20] m");
  if (!(b.bed_depth_m >= 2 * d && b.bed_depth_m <= b.bin_height_m))
    bad("bed_depth_m", b.bed_depth_m, "[2 d, bin_height_m]");
  if (!(b.soil.size_spread >= 0 && b.soil.size_spread <= 0.5))
    bad("soil.size_spread", b.soil.size_spread, "[0, 0.5]");
  if (!(b.soil.particle_density_kg_m3 > 0))
    bad("soil.particle_density_kg_m3", b.soil.particle_density_kg_m3, "(0, inf)");
  if (!(b.settle_energy_j > 0)) bad("settle_energy_j", b.settle_energy_j, "(0, inf) J");
  if (!(b.settle_modulus_pa >= 0 && b.settle_modulus_pa <= 1e10))
    bad("settle_modulus_pa", b.settle_modulus_pa, "0 (the soil's) or (0, 1e10] Pa");
}

void put(std::ostringstream& o, const char* k, double v) {
  o << k << '=' << std::hexfloat << v << ';';
}
void put_linear(std::ostringstream& o, const char* k, const dem::LinearContactParams& p) {
  o << k << '{';
  put(o, "E", p.effective_modulus_pa);
  put(o, "kr", p.stiffness_ratio);
  put(o, "mu", p.friction);
  put(o, "bn", p.normal_damping_ratio);
  put(o, "bs", p.shear_damping_ratio);
  put(o, "dp", p.dashpot_mode);
  put(o, "ad", p.adhesion_pa);
  o << '}';
}

// Settling model: the soil's contact model (or Bed::pour_model) without bonds (beds are poured
// unbonded), with the ball-ball modulus replaced by Bed::settle_modulus_pa when that is set.
dem::ModelParams settle_params(const Bed& b) {
  dem::ModelParams p = b.pour_model.value_or(b.soil.model);
  p.bond = dem::ParallelBondParams{};  // modulus 0: no bonds while settling
  if (b.settle_modulus_pa > 0) p.ball_ball.effective_modulus_pa = b.settle_modulus_pa;
  return p;
}

// Steps until the mean kinetic energy per particle is below the threshold (or the cap).
std::int64_t settle(dem::Simulation& sim, double threshold, std::int64_t min_steps,
                    std::int64_t max_steps, bool& met, const std::function<bool()>& cancelled) {
  std::int64_t n = 0;
  met = false;
  const double t0 = sim.time();
  while (n < max_steps && sim.time() - t0 < kMaxSettleSeconds) {
    sim.step(kCheckEvery);
    n += kCheckEvery;
    if (cancelled && cancelled()) throw Cancelled{};
    if (n >= min_steps && sim.mean_mechanical_energy() < threshold) {
      met = true;
      break;
    }
  }
  return n;
}

}  // namespace

double settle_threshold_per_particle_j(const Bed& b) {
  const double s = b.soil.particle_diameter_m / kStudyDiameter;
  return b.settle_energy_j / kStudyParticles * s * s * s;
}

std::string bed_hash(const Bed& b) {
  std::ostringstream o;
  o << "furrow-bed-v" << kBedAlgorithmVersion << ';' << dem::model_version() << ';';
  put(o, "d", b.soil.particle_diameter_m);
  put(o, "rho", b.soil.particle_density_kg_m3);
  put(o, "spread", b.soil.size_spread);
  // The packing depends on the model it was settled with (settle_params), not the run's.
  const dem::ModelParams sp = settle_params(b);
  put_linear(o, "bb", sp.ball_ball);
  put_linear(o, "bw", sp.ball_wall);
  put(o, "roll", sp.rolling.coefficient);
  put(o, "rolld", sp.rolling.damping_ratio);
  put(o, "alpha", sp.local_damping);
  put(o, "gx", sp.gravity.x);
  put(o, "gy", sp.gravity.y);
  put(o, "gz", sp.gravity.z);
  put(o, "dts", sp.timestep_safety);
  put(o, "skin", sp.skin_fraction);
  put(o, "W", b.bin_width_m);
  put(o, "L", b.bin_length_m);
  put(o, "H", b.bin_height_m);
  put(o, "h", b.bed_depth_m);
  put(o, "cyl", b.cylinder ? 1 : 0);
  put(o, "E", b.settle_energy_j);
  o << "seed=" << b.seed;
  return dem::fnv1a64_hex(o.str());
}

std::size_t add_bin(dem::Simulation& sim, const Bed& b, const dem::LinearContactParams& wall) {
  dem::WallPose pose;
  if (b.cylinder) {
    return sim.add_wall(dem::make_cylinder_interior(b.bin_width_m / 2, b.bin_height_m), pose, {},
                        wall);
  }
  return sim.add_wall(
      dem::make_box_interior({-b.bin_width_m / 2, 0, 0},
                             {b.bin_width_m / 2, b.bin_length_m, b.bin_height_m}, true),
      pose, {}, wall);
}

namespace {

// The pour's geometry: how many particles a batch holds and the band it is inserted into.
struct PourPlan {
  double r0 = 0, rmax = 0;  // mean and largest radius (m)
  double area = 0;          // the bin's floor area (m^2)
  double gap = 0;           // clearance from the walls and between particles (m)
  double band = 0;          // height of the band a batch is inserted into (m)
  std::size_t per_batch = 0;
};

PourPlan plan_pour(const Bed& b) {
  PourPlan p;
  p.r0 = b.soil.particle_diameter_m / 2;
  p.rmax = p.r0 * (1 + b.soil.size_spread);
  p.area = b.cylinder ? std::numbers::pi * b.bin_width_m * b.bin_width_m / 4
                      : b.bin_width_m * b.bin_length_m;
  const double vp = 4.0 / 3.0 * std::numbers::pi * p.r0 * p.r0 * p.r0 *
                    (1 + b.soil.size_spread * b.soil.size_spread);
  const auto target =
      static_cast<std::size_t>(kFillFactor * b.bed_depth_m * p.area * kSettledFraction / vp);
  p.per_batch = (target + kBatches - 1) / kBatches;
  p.band = static_cast<double>(p.per_batch) * vp / (p.area * kPourFraction);
  p.gap = 0.02 * p.rmax;
  return p;
}

// Random sequential insertion of one batch into the band [z0, z1]: up to plan.per_batch
// particles from the seed's stream, each clear of the walls and of the others by plan.gap (a
// hash grid of 2 rmax cells finds the neighbours).
void insert_batch(const Bed& b, const PourPlan& plan, double z0, double z1, std::mt19937_64& rng,
                  std::vector<dem::Vec3>& placed, std::vector<double>& placed_r) {
  const double gap = plan.gap;
  const double cell = 2 * plan.rmax + gap;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  auto key = [cell](double x, double y, double z) {
    const auto i = static_cast<std::int64_t>(std::floor(x / cell)) + 4096;
    const auto j = static_cast<std::int64_t>(std::floor(y / cell)) + 4096;
    const auto k = static_cast<std::int64_t>(std::floor(z / cell)) + 4096;
    return (i * 8192 + j) * 8192 + k;
  };
  std::size_t misses = 0;
  while (placed.size() < plan.per_batch && misses < 200 * plan.per_batch) {
    const double r = plan.r0 * (1 + b.soil.size_spread * (2 * uniform(rng) - 1));
    const double m = r + gap;
    dem::Vec3 c;
    if (b.cylinder) {
      const double R = b.bin_width_m / 2 - m;
      c = {R * (2 * uniform(rng) - 1), R * (2 * uniform(rng) - 1), 0};
      if (std::hypot(c.x, c.y) > R) {
        ++misses;
        continue;
      }
    } else {
      c = {-b.bin_width_m / 2 + m + (b.bin_width_m - 2 * m) * uniform(rng),
           m + (b.bin_length_m - 2 * m) * uniform(rng), 0};
    }
    c.z = z0 + m + (z1 - z0 - 2 * m) * uniform(rng);
    bool ok = true;
    const double fx = std::floor(c.x / cell), fy = std::floor(c.y / cell),
                 fz = std::floor(c.z / cell);
    for (int di = -1; di <= 1 && ok; ++di)
      for (int dj = -1; dj <= 1 && ok; ++dj)
        for (int dk = -1; dk <= 1 && ok; ++dk) {
          auto it = grid.find(
              key((fx + di + 0.5) * cell, (fy + dj + 0.5) * cell, (fz + dk + 0.5) * cell));
          if (it == grid.end()) continue;
          for (std::size_t q : it->second) {
            const dem::Vec3 e = placed[q] - c;
            const double s2 = r + placed_r[q] + gap;
            if (dot(e, e) < s2 * s2) {
              ok = false;
              break;
            }
          }
        }
    if (!ok) {
      ++misses;
      continue;
    }
    grid[key(c.x, c.y, c.z)].push_back(placed.size());
    placed.push_back(c);
    placed_r.push_back(r);
  }
}

// The settled, trimmed packing in stable id order (independent of the engine's sorting) and its
// solid fraction below the surface h (spherical caps clipped at h).
void record_packing(const dem::Simulation& sim, double h, double area, BedState& st) {
  st.surface_z_m = h;
  double vs = 0;
  st.positions.reserve(sim.size());
  st.radii.reserve(sim.size());
  for (std::size_t k = 0; k < sim.size(); ++k) {
    const std::size_t i = sim.index_of(k);
    st.positions.push_back(sim.position(i));
    st.radii.push_back(sim.radius(i));
    const double r = sim.radius(i), z = sim.position(i).z;
    const double a = std::clamp(h - (z - r), 0.0, 2 * r);
    vs += std::numbers::pi * a * a * (3 * r - a) / 3;
  }
  st.solid_fraction = vs / (area * h);
}

// Pours, settles, trims and relaxes the bed (the expensive part of prepare_bed).
BedState build_bed(const Bed& b, const std::function<bool()>& cancelled,
                   const std::function<void(double)>& progress) {
  BedState st;
  st.hash = bed_hash(b);
  const auto t0 = std::chrono::steady_clock::now();
  // Random sequential insertion: each batch fills a band above the settled top at a solid
  // fraction of kPourFraction (non-overlapping, from the seed), then falls and settles.
  const PourPlan plan = plan_pour(b);
  std::mt19937_64 rng(b.seed);
  const dem::ModelParams pour = settle_params(b);
  dem::Simulation sim(pour);
  add_bin(sim, b, pour.ball_wall);
  const double threshold = settle_threshold_per_particle_j(b);
  const double rho = b.soil.particle_density_kg_m3;
  double top = 0;  // highest particle top so far
  for (int batch = 0; batch < kBatches; ++batch) {
    const double z0 = top + plan.gap;
    const double z1 = z0 + std::max(plan.band, 2 * plan.rmax + 2 * plan.gap);
    if (z1 > b.bin_height_m) {
      throw std::invalid_argument("bed: bin_height_m too low for the pour (needs " +
                                  std::to_string(z1) + " m)");
    }
    std::vector<dem::Vec3> placed;
    std::vector<double> placed_r;
    insert_batch(b, plan, z0, z1, rng, placed, placed_r);
    for (std::size_t q = 0; q < placed.size(); ++q) sim.add_particle(placed[q], placed_r[q], rho);
    // Settle the batch: at least the free-fall time over its height, then to the energy
    // criterion (step cap kMaxSettleSteps).
    sim.step(1);
    const double fall_s = std::sqrt(2 * z1 / 9.81);
    const auto min_steps = static_cast<std::int64_t>(fall_s / sim.timestep());
    bool met = false;
    st.settle_steps += settle(sim, threshold, min_steps, kMaxSettleSteps, met, cancelled);
    st.settled = met;
    top = 0;
    for (std::size_t i = 0; i < sim.size(); ++i)
      top = std::max(top, sim.position(i).z + sim.radius(i));
    if (progress) progress(0.8 * (batch + 1) / kBatches);
  }
  // Trim: delete particles whose centre is above the bed height (the study deleted "particles
  // above 100 mm"), then relax to the criterion again.
  const double h = b.bed_depth_m;
  sim.remove_particles([h](const dem::Vec3& p, double) { return p.z > h; });
  bool met = false;
  st.settle_steps += settle(sim, threshold, 0, kMaxSettleSteps, met, cancelled);
  st.settled = st.settled && met;
  sim.zero_velocities();
  if (progress) progress(1.0);
  record_packing(sim, h, plan.area, st);
  st.prepare_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

}  // namespace

BedState prepare_bed(const Bed& b, const std::filesystem::path& cache_dir,
                     const std::function<bool()>& cancelled,
                     const std::function<void(double)>& progress) {
  check_bed(b);
  if (cache_dir.empty()) return build_bed(b, cancelled, progress);
  BedState st;
  st.hash = bed_hash(b);
  const std::filesystem::path file = cache_dir / ("bed-" + st.hash + ".bin");
  if (read_bed_file(file, st)) {
    st.from_cache = true;
    st.prepare_seconds = 0;
    return st;
  }
  // One preparer per bed: a sweep's first runs all ask for the same bed at once, and at the
  // paper fidelity each preparation is minutes of both cores. With the lock held, look again:
  // a preparer that held it before has written the file (unless it was cancelled or died, and
  // then this one prepares the bed).
  std::filesystem::create_directories(cache_dir);
  const FileLock lock(cache_dir / ("bed-" + st.hash + ".lock"), cancelled);
  if (!lock.held()) throw Cancelled{};
  if (read_bed_file(file, st)) {
    st.from_cache = true;
    st.prepare_seconds = 0;
    return st;
  }
  st = build_bed(b, cancelled, progress);
  write_bed_file(file, st);
  return st;
}

std::size_t load_bed(dem::Simulation& sim, const Bed& b, const BedState& st,
                     double strength_depth_gradient_per_m) {
  const std::size_t bin = add_bin(sim, b, b.soil.model.ball_wall);
  for (std::size_t i = 0; i < st.positions.size(); ++i) {
    sim.add_particle(st.positions[i], st.radii[i], b.soil.particle_density_kg_m3);
  }
  if (b.soil.model.bond.effective_modulus_pa > 0) {
    const double zs = st.surface_z_m, g = strength_depth_gradient_per_m;
    if (g != 0) {
      sim.install_bonds(0.0,
                        [zs, g](const dem::Vec3& m) { return 1 + g * std::max(0.0, zs - m.z); });
    } else {
      sim.install_bonds(0.0);
    }
  }
  // A packing settled with another modulus (Bed::settle_modulus_pa) or model (Bed::pour_model)
  // is not quite in equilibrium with the run's contacts: softer contacts let it sag (by
  // ~weight / kn: 3e-5 m per contact at E* = 2e5 Pa with 10 mm grains, far less once bonded).
  // Relax it, bonded, before the tool arrives: at least kRelaxSeconds (several elastic periods
  // of a 0.1 m column of soft grains, ~10 ms), then to the settling criterion (capped at
  // kMaxSettleSeconds).
  if (b.relax_after_assign &&
      (b.pour_model.has_value() ||
       (b.settle_modulus_pa > 0 &&
        b.settle_modulus_pa != b.soil.model.ball_ball.effective_modulus_pa))) {
    sim.step(1);
    const auto min_steps = static_cast<std::int64_t>(kRelaxSeconds / sim.timestep());
    bool met = false;
    settle(sim, settle_threshold_per_particle_j(b), min_steps, kMaxSettleSteps, met, {});
    sim.zero_velocities();
  }
  return bin;
}

// File layout: 8-byte magic "FRWBED01", 16-byte hash, u64 count, doubles surface_z,
// solid_fraction, u8 settled, i64 settle_steps, then count x (x, y, z, r) doubles.
void write_bed_file(const std::filesystem::path& file, const BedState& st) {
  // A unique temporary name: two workers preparing the same bed at once each write their own
  // file and the last rename wins (both hold the same bytes).
  const std::filesystem::path tmp =
      file.string() + ".tmp" + std::to_string(::getpid()) + "-" +
      std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("bed cache: cannot write " + tmp.string());
    auto w = [&f](const void* p, std::size_t n) {
      f.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
    };
    w("FRWBED01", 8);
    char hash[16] = {};
    std::memcpy(hash, st.hash.data(), std::min<std::size_t>(16, st.hash.size()));
    w(hash, 16);
    const std::uint64_t n = st.positions.size();
    w(&n, 8);
    w(&st.surface_z_m, 8);
    w(&st.solid_fraction, 8);
    const std::uint8_t settled = st.settled ? 1 : 0;
    w(&settled, 1);
    w(&st.settle_steps, 8);
    for (std::size_t i = 0; i < n; ++i) {
      const double v[4] = {st.positions[i].x, st.positions[i].y, st.positions[i].z, st.radii[i]};
      w(v, sizeof v);
    }
    if (!f) throw std::runtime_error("bed cache: write failed " + tmp.string());
  }
  std::filesystem::rename(tmp, file);  // atomic: readers never see a half-written bed
}

bool read_bed_file(const std::filesystem::path& file, BedState& st) {
  std::ifstream f(file, std::ios::binary);
  if (!f) return false;
  auto r = [&f](void* p, std::size_t n) {
    f.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
    return static_cast<bool>(f);
  };
  char magic[8];
  if (!r(magic, 8) || std::memcmp(magic, "FRWBED01", 8) != 0) return false;
  char hash[16];
  if (!r(hash, 16) || std::string(hash, 16) != st.hash) return false;
  std::uint64_t n = 0;
  std::uint8_t settled = 0;
  if (!r(&n, 8) || !r(&st.surface_z_m, 8) || !r(&st.solid_fraction, 8) || !r(&settled, 1) ||
      !r(&st.settle_steps, 8))
    return false;
  if (n > (1ull << 28)) return false;
  st.settled = settled != 0;
  st.positions.resize(n);
  st.radii.resize(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    double v[4];
    if (!r(v, sizeof v)) return false;
    st.positions[i] = {v[0], v[1], v[2]};
    st.radii[i] = v[3];
  }
  return true;
}

}  // namespace furrow::scenarios
