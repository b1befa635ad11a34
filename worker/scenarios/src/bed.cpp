// Bed preparation: batches of jittered lattice particles poured into the bin, settled unbonded,
// trimmed, relaxed, cached by content hash (docs/scenarios.md, "Soil beds").
#include "furrow/scenarios/bed.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include "furrow/dem/version.h"

namespace furrow::scenarios {
namespace {

// Bump when the preparation algorithm changes (old cache files then stop matching).
constexpr int kBedAlgorithmVersion = 1;
constexpr double kStudyParticles = 228978;
constexpr double kStudyDiameter = 0.005;
constexpr int kBatches = 3;                // the study poured 3 batches
constexpr double kLatticeGap = 0.06;       // lattice spacing = d_max (1 + gap)
constexpr double kFillFactor = 1.15;       // settled height / trim height to aim for
constexpr double kSettledFraction = 0.58;  // poured random packing (for the particle count only)
constexpr std::int64_t kMaxSettleSteps = 400000;
constexpr std::int64_t kCheckEvery = 100;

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

// Settling model: the soil's contact model without bonds (beds are poured unbonded).
dem::ModelParams settle_params(const Bed& b) {
  dem::ModelParams p = b.soil.model;
  p.bond = dem::ParallelBondParams{};  // modulus 0: no bonds while settling
  return p;
}

// Steps until the mean kinetic energy per particle is below the threshold (or the cap).
std::int64_t settle(dem::Simulation& sim, double threshold, std::int64_t min_steps,
                    std::int64_t max_steps, bool& met, const std::function<bool()>& cancelled) {
  std::int64_t n = 0;
  met = false;
  while (n < max_steps) {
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

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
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
  put_linear(o, "bb", b.soil.model.ball_ball);
  put_linear(o, "bw", b.soil.model.ball_wall);
  put(o, "roll", b.soil.model.rolling.coefficient);
  put(o, "rolld", b.soil.model.rolling.damping_ratio);
  put(o, "alpha", b.soil.model.local_damping);
  put(o, "gx", b.soil.model.gravity.x);
  put(o, "gy", b.soil.model.gravity.y);
  put(o, "gz", b.soil.model.gravity.z);
  put(o, "dts", b.soil.model.timestep_safety);
  put(o, "skin", b.soil.model.skin_fraction);
  put(o, "W", b.bin_width_m);
  put(o, "L", b.bin_length_m);
  put(o, "H", b.bin_height_m);
  put(o, "h", b.bed_depth_m);
  put(o, "cyl", b.cylinder ? 1 : 0);
  put(o, "E", b.settle_energy_j);
  o << "seed=" << b.seed;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a(o.str())));
  return buf;
}

std::size_t add_bin(dem::Simulation& sim, const Bed& b) {
  dem::WallPose pose;
  if (b.cylinder) {
    return sim.add_wall(dem::make_cylinder_interior(b.bin_width_m / 2, b.bin_height_m), pose, {},
                        b.soil.model.ball_wall);
  }
  return sim.add_wall(
      dem::make_box_interior({-b.bin_width_m / 2, 0, 0},
                             {b.bin_width_m / 2, b.bin_length_m, b.bin_height_m}, true),
      pose, {}, b.soil.model.ball_wall);
}

BedState prepare_bed(const Bed& b, const std::filesystem::path& cache_dir,
                     const std::function<bool()>& cancelled,
                     const std::function<void(double)>& progress) {
  check_bed(b);
  BedState st;
  st.hash = bed_hash(b);
  const std::filesystem::path file =
      cache_dir.empty() ? std::filesystem::path{} : cache_dir / ("bed-" + st.hash + ".bin");
  if (!file.empty() && read_bed_file(file, st)) {
    st.from_cache = true;
    st.prepare_seconds = 0;
    return st;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const double r0 = b.soil.particle_diameter_m / 2;
  const double rmax = r0 * (1 + b.soil.size_spread);
  const double rho = b.soil.particle_density_kg_m3;
  const double spacing = 2 * rmax * (1 + kLatticeGap);
  const double jitter = 0.45 * (spacing - 2 * rmax);  // keeps lattice neighbours apart

  // Lattice footprint inside the bin (one particle radius plus a gap from the walls).
  const double half = b.bin_width_m / 2 - rmax - 0.5 * (spacing - 2 * rmax);
  const int nx = static_cast<int>(std::floor(2 * half / spacing)) + 1;
  const int ny = b.cylinder ? nx
                            : static_cast<int>(std::floor(
                                  (b.bin_length_m - 2 * rmax - (spacing - 2 * rmax)) / spacing)) +
                                  1;
  std::vector<std::pair<double, double>> columns;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const double x = -half + i * spacing;
      const double y =
          b.cylinder ? -half + j * spacing : rmax + 0.5 * (spacing - 2 * rmax) + j * spacing;
      if (b.cylinder && std::hypot(x, y) > b.bin_width_m / 2 - rmax - jitter - 1e-9) continue;
      columns.emplace_back(x, y);
    }
  }
  if (columns.empty()) throw std::invalid_argument("bed: bin too small for the particle size");
  const double area = b.cylinder ? std::numbers::pi * b.bin_width_m * b.bin_width_m / 4
                                 : b.bin_width_m * b.bin_length_m;
  const double vp =
      4.0 / 3.0 * std::numbers::pi * r0 * r0 * r0 * (1 + b.soil.size_spread * b.soil.size_spread);
  const auto target =
      static_cast<std::size_t>(kFillFactor * b.bed_depth_m * area * kSettledFraction / vp);
  const std::size_t per_layer = columns.size();
  const std::size_t layers = (target + per_layer - 1) / per_layer;
  const std::size_t layers_per_batch = (layers + kBatches - 1) / kBatches;

  std::mt19937_64 rng(b.seed);
  dem::Simulation sim(settle_params(b));
  add_bin(sim, b);
  const double threshold = settle_threshold_per_particle_j(b);
  double top = 0;  // highest particle top so far
  std::size_t layer = 0;
  for (int batch = 0; batch < kBatches && layer < layers; ++batch) {
    double z0 = top + rmax + 0.5 * (spacing - 2 * rmax);
    double zmax = z0;
    for (std::size_t l = 0; l < layers_per_batch && layer < layers; ++l, ++layer) {
      const double z = z0 + static_cast<double>(l) * spacing;
      for (const auto& [x, y] : columns) {
        const double jx = jitter * (2 * uniform(rng) - 1), jy = jitter * (2 * uniform(rng) - 1),
                     jz = jitter * (2 * uniform(rng) - 1);
        const double r = r0 * (1 + b.soil.size_spread * (2 * uniform(rng) - 1));
        sim.add_particle({x + jx, y + jy, z + jz}, r, rho);
      }
      zmax = z;
    }
    if (zmax + rmax > b.bin_height_m) {
      throw std::invalid_argument("bed: bin_height_m too low for the pour (needs " +
                                  std::to_string(zmax + rmax) + " m)");
    }
    // Settle the batch: at least the free-fall time over its height twice over, then to the
    // energy criterion (step cap kMaxSettleSteps).
    sim.step(1);
    const double fall_s = 2 * std::sqrt(2 * std::max(zmax, spacing) / 9.81);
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

  st.surface_z_m = h;
  double vs = 0;
  st.positions.reserve(sim.size());
  st.radii.reserve(sim.size());
  for (std::size_t k = 0; k < sim.size(); ++k) {
    const std::size_t i = sim.index_of(k);  // stored in stable id order: independent of sorting
    st.positions.push_back(sim.position(i));
    st.radii.push_back(sim.radius(i));
    const double r = sim.radius(i), z = sim.position(i).z;
    // Volume below the surface (spherical cap clipping).
    const double a = std::clamp(h - (z - r), 0.0, 2 * r);
    vs += std::numbers::pi * a * a * (3 * r - a) / 3;
  }
  st.solid_fraction = vs / (area * h);
  st.prepare_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!file.empty()) {
    std::filesystem::create_directories(cache_dir);
    write_bed_file(file, st);
  }
  return st;
}

std::size_t load_bed(dem::Simulation& sim, const Bed& b, const BedState& st,
                     double strength_depth_gradient_per_m) {
  const std::size_t bin = add_bin(sim, b);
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
  return bin;
}

// File layout: 8-byte magic "FRWBED01", 16-byte hash, u64 count, doubles surface_z,
// solid_fraction, u8 settled, i64 settle_steps, then count x (x, y, z, r) doubles.
void write_bed_file(const std::filesystem::path& file, const BedState& st) {
  const std::filesystem::path tmp = file.string() + ".tmp";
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
