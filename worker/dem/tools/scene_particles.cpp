// The `particles` section: a list, CSV and LAMMPS data files, and jittered lattices, in turn.
#include <cmath>
#include <random>
#include <stdexcept>

#include "furrow/dem/io/particles.h"
#include "scene_parts.h"
#include "yaml_fields.h"

namespace furrow::dem::scene {
namespace {

void require(bool ok, const std::string& path, const std::string& what) {
  if (!ok) throw std::invalid_argument("scene: " + path + ": " + what);
}

void add_file(const io::ParticleData& d, double density, std::vector<ParticleSpec>& out) {
  for (std::size_t i = 0; i < d.size(); ++i)
    out.push_back({d.position[i], d.radius[i], d.density.empty() ? density : d.density[i],
                   d.velocity.empty() ? Vec3{} : d.velocity[i],
                   d.spin.empty() ? Vec3{} : d.spin[i]});
}

// Simple cubic lattice of cells `spacing` wide filling [lo, hi]; one sphere per cell, its
// radius drawn uniformly in radius (1 +- radius_spread), its centre moved uniformly by up to
// jitter x (free space around it) along each axis, so no two spheres overlap at the start.
void add_lattice(const YAML::Node& n, const std::string& path, double density,
                 std::vector<ParticleSpec>& out) {
  check_keys(n, path,
             {"lo", "hi", "radius", "spacing", "jitter", "radius_spread", "seed", "velocity",
              "density_kg_m3"});
  require(n["lo"] && n["hi"] && n["radius"], path, "needs lo, hi and radius");
  const Vec3 lo = get_vec3(n["lo"], path + ".lo"), hi = get_vec3(n["hi"], path + ".hi");
  const double r = get_double(n["radius"], path + ".radius");
  double spread = 0, jitter = 0, spacing = 0;
  read(n, path, "radius_spread", spread);
  read(n, path, "jitter", jitter);
  read(n, path, "density_kg_m3", density);
  Vec3 velocity;
  read(n, path, "velocity", velocity);
  require(r > 0, path + ".radius", "must be > 0 (m)");
  require(spread >= 0 && spread < 1, path + ".radius_spread", "must be in [0, 1)");
  require(jitter >= 0 && jitter <= 1, path + ".jitter", "must be in [0, 1]");
  const double r_max = r * (1 + spread);
  spacing = 2.02 * r_max;
  read(n, path, "spacing", spacing);
  require(spacing >= 2 * r_max, path + ".spacing",
          "must be >= the largest diameter 2 radius (1 + radius_spread) = " +
              std::to_string(2 * r_max) + " m");
  long long seed = 1;
  if (n["seed"]) seed = get_int(n["seed"], path + ".seed");
  const int nx = static_cast<int>(std::floor((hi.x - lo.x) / spacing));
  const int ny = static_cast<int>(std::floor((hi.y - lo.y) / spacing));
  const int nz = static_cast<int>(std::floor((hi.z - lo.z) / spacing));
  require(nx > 0 && ny > 0 && nz > 0, path,
          "the box [lo, hi] holds no lattice cell of size spacing");
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double ri = r * (1 + spread * u(rng));
        const double free = 0.5 * spacing - ri;
        const Vec3 c{lo.x + (i + 0.5) * spacing + jitter * free * u(rng),
                     lo.y + (j + 0.5) * spacing + jitter * free * u(rng),
                     lo.z + (k + 0.5) * spacing + jitter * free * u(rng)};
        out.push_back({c, ri, density, velocity, {}});
      }
}

}  // namespace

std::vector<ParticleSpec> parse_particles(const YAML::Node& node, const std::string& path,
                                          const std::string& base_dir) {
  std::vector<ParticleSpec> out;
  if (!node) return out;
  check_keys(node, path, {"density_kg_m3", "list", "csv", "lammps_data", "lattice"});
  double density = 2650;
  read(node, path, "density_kg_m3", density);
  require(density > 0, path + ".density_kg_m3", "must be > 0");
  if (const YAML::Node list = node["list"]) {
    require(list.IsSequence(), path + ".list", "expected a list of particles");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string p = path + ".list[" + std::to_string(i) + "]";
      check_keys(list[i], p, {"position", "radius", "velocity", "spin", "density_kg_m3"});
      require(list[i]["position"] && list[i]["radius"], p, "needs position and radius");
      ParticleSpec s{get_vec3(list[i]["position"], p + ".position"),
                     get_double(list[i]["radius"], p + ".radius"),
                     density,
                     {},
                     {}};
      read(list[i], p, "velocity", s.velocity);
      read(list[i], p, "spin", s.spin);
      read(list[i], p, "density_kg_m3", s.density);
      require(s.radius > 0, p + ".radius", "must be > 0 (m)");
      require(s.density > 0, p + ".density_kg_m3", "must be > 0");
      out.push_back(s);
    }
  }
  try {
    if (node["csv"])
      add_file(io::read_particles_csv(resolve(base_dir, get_string(node["csv"], path + ".csv"))),
               density, out);
    if (node["lammps_data"])
      add_file(io::read_lammps_data(
                   resolve(base_dir, get_string(node["lammps_data"], path + ".lammps_data"))),
               density, out);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument("scene: " + path + ": " + e.what());
  }
  if (node["lattice"]) add_lattice(node["lattice"], path + ".lattice", density, out);
  return out;
}

}  // namespace furrow::dem::scene
