// furrow_bench_engine: particle-steps per second on the BENCH.md problem (unbonded linear
// spring-dashpot bed with friction, static and with a moving vertical plate), 1 and 2 threads,
// and on the same packing as the study's bonded sandy loam (soil `sandy_loam`).
//   furrow_bench_engine [small|big|huge] [static|plate] [timed_steps] [settle_steps] [threads: 1|2|12]
//                       [warmup_steps, default 200]
//                       [soil: bench|sandy_loam|bench_rolling, default bench]
//                       [sleep: awake|sleep, default awake]
// sandy_loam: Table 1 of the study with the choices of worker/scenarios/setup/presets.cpp (the bench
// links the engine only, so they are restated in sandy_loam_params below): the settled bench
// packing, parallel bonds installed at every touching pair, the timestep from the engine's
// estimate (the bonds are the stiffest springs), the same skin.
// The bed is a jittered simple-cubic lattice (pitch 5.5 mm) settled under gravity with the bench
// contact model until the mean kinetic energy per particle < 1e-4 m g d or settle_steps,
// whichever comes first. The settled bed is cached in furrow_bench_bed_<size>.txt (working
// directory) and reused by later runs. `huge` is the big bed tiled 2 x 2 (~910,000 particles).
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "furrow/dem/simulation.h"

using namespace furrow::dem;

namespace {

constexpr double kR = 0.0025, kRho = 2650, kKn = 5000, kKt = 1428.57, kGn = 5435, kGt = 2717.5;

ModelParams bench_params() {
  const double m = kRho * 4.0 / 3 * std::numbers::pi * kR * kR * kR, me = m / 2;
  ModelParams p;
  p.ball_ball.effective_modulus_pa = 2 * kKn / (std::numbers::pi * kR);  // kn = pi R E*/2
  p.ball_ball.stiffness_ratio = kKn / kKt;
  p.ball_ball.friction = 0.5;
  p.ball_ball.normal_damping_ratio = kGn * std::sqrt(me / kKn) / 2;  // c = m_eff gamma
  p.ball_ball.shear_damping_ratio = kGt * std::sqrt(me / kKt) / 2;
  p.ball_wall = p.ball_ball;
  p.ball_wall.effective_modulus_pa = kKn / (std::numbers::pi * kR);  // kn = pi R E*
  p.ball_wall.normal_damping_ratio = kGn * std::sqrt(m / kKn) / 2;   // m_eff = m at walls
  p.ball_wall.shear_damping_ratio = kGt * std::sqrt(m / kKt) / 2;
  p.fixed_timestep_s = 1e-5;
  p.skin_fraction = 0.5;  // 1.25 mm
  p.track_energy = false;
  return p;
}

// Table 1 (sandy loam): E* = 2.5e5 Pa, mu = 0.5, bond E-bar* = 2.5e7 Pa, bond strength 2e4 Pa
// (tensile and cohesion), local damping 0.5, dp_nratio 1.0; kratio 1, pb_rmul 1, pb_mcf 1,
// pb_fa 0, dp_sratio 0, dp_mode 0 and walls with the particle E* and mu are presets.cpp's choices.
ModelParams sandy_loam_params() {
  ModelParams p;
  p.ball_ball.effective_modulus_pa = 2.5e5;
  p.ball_ball.stiffness_ratio = 1;
  p.ball_ball.friction = 0.5;
  p.ball_ball.normal_damping_ratio = 1.0;
  p.ball_ball.shear_damping_ratio = 0;
  p.ball_ball.dashpot_mode = 0;
  p.ball_wall = p.ball_ball;
  p.bond.effective_modulus_pa = 2.5e7;
  p.bond.stiffness_ratio = 1;
  p.bond.radius_multiplier = 1;
  p.bond.tensile_strength_pa = 2e4;
  p.bond.cohesion_pa = 2e4;
  p.bond.friction_angle_deg = 0;
  p.bond.moment_factor = 1;
  p.local_damping = 0.5;
  p.skin_fraction = 0.5;  // as the bench soil's
  p.track_energy = false;
  return p;
}

void add_bin(Simulation& s, double lx, double ly, const ModelParams& p) {
  s.add_wall(make_box_interior({0, 0, 0}, {lx, ly, 0.3}, true), {}, {}, p.ball_wall);
}

// Process CPU time (s): on a shared, oversubscribed machine the one-thread CPU time is a steadier
// figure than the wall time; both are printed.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_utime.tv_usec * 1e-6 + u.ru_stime.tv_sec +
         u.ru_stime.tv_usec * 1e-6;
}

double peak_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const std::string size = argc > 1 ? argv[1] : "small";
  const std::string kase = argc > 2 ? argv[2] : "plate";
  if (size != "small" && size != "big" && size != "huge") {
    std::fprintf(stderr, "size (argument 1) must be small, big or huge, got '%s'\n", size.c_str());
    return 2;
  }
  // huge: the big bed settled once, then tiled 2 x 2 (1.2 x 0.8 m, ~910,000 particles): the cost
  // growth from 35k to ~1M particles without settling a million (the seams relax in the warm-up).
  const bool huge = size == "huge", big = size == "big" || huge;
  const int tiles = huge ? 2 : 1;
  const std::size_t steps = argc > 3 ? std::strtoul(argv[3], nullptr, 10) : (big ? 1000 : 3000);
  const std::size_t settle_max = argc > 4 ? std::strtoul(argv[4], nullptr, 10) : 20000;
  const double lx0 = big ? 0.6 : 0.25, ly0 = big ? 0.4 : 0.15, pitch = 0.0055;
  const double lx = lx0 * tiles, ly = ly0 * tiles;
  // 29 lattice layers in both bins (BENCH.md): the study's bed, about 0.11 m deep once settled;
  // N = 109 x 72 x 29 = 227,592 in the big bin (0.6 x 0.4 m), as the peers' decks build it.
  const int nz = 29;
  const std::string soil = argc > 7 ? argv[7] : "bench";
  if (soil != "bench" && soil != "sandy_loam" && soil != "bench_rolling") {
    std::fprintf(stderr, "soil (argument 7) must be bench, sandy_loam or bench_rolling, got '%s'\n",
                 soil.c_str());
    return 2;
  }
  const bool bonded = soil == "sandy_loam";
  ModelParams p = bonded ? sandy_loam_params() : bench_params();
  // bench_rolling: the bench soil with rolling resistance (docs/models.md, type C), so that the
  // rolling history's carry through the rebuilds is in a state hash too (not a peer's problem)
  if (soil == "bench_rolling") p.rolling.coefficient = 0.1;
  // argument 8: sleeping soil (docs/models.md) with its derived thresholds; nothing sleeps before
  // its quiet time (two contact periods: ~1,600 steps of the bonded soil), so give the warm-up
  p.sleep.enabled = argc > 8 && std::string(argv[8]) == "sleep";

  // --- settle once ---
  std::vector<Vec3> bed;
  const std::string cache = std::string("furrow_bench_bed_") + (big ? "big" : "small") + ".txt";
  if (std::ifstream in(cache); in) {
    Vec3 x;
    while (in >> x.x >> x.y >> x.z) bed.push_back(x);
    std::printf("bed read from %s: N=%zu\n", cache.c_str(), bed.size());
  }
  if (bed.empty()) {
    ModelParams ps = bench_params();  // the packing is always settled with the bench soil
    Simulation s(ps);
    std::mt19937 gen(1);
    std::uniform_real_distribution<double> j(-0.0002, 0.0002);
    const int nx = static_cast<int>((lx0 - pitch) / pitch) + 1,
              ny = static_cast<int>((ly0 - pitch) / pitch) + 1;
    for (int k = 0; k < nz; ++k)
      for (int b = 0; b < ny; ++b)
        for (int a = 0; a < nx; ++a)
          s.add_particle(
              {pitch * (a + 0.5) + j(gen), pitch * (b + 0.5) + j(gen), pitch * (k + 0.5) + j(gen)},
              kR, kRho);
    add_bin(s, lx0, ly0, ps);
    const double m = s.mass(0), crit = 1e-4 * m * 9.81 * 2 * kR;
    std::size_t done = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (done < settle_max) {
      s.step(500);
      done += 500;
      if (s.mean_mechanical_energy() < crit && done >= 5000) break;
    }
    const double ts = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double ztop = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      bed.push_back(s.position(i));
      ztop = std::max(ztop, s.position(i).z);
    }
    std::ofstream out(cache);
    out.precision(17);
    for (const Vec3& x : bed) out << x.x << ' ' << x.y << ' ' << x.z << '\n';
    std::printf(
        "settled N=%zu in %zu steps (%.1f s), KE/particle=%.3g (criterion %.3g), top z=%.4f m\n",
        s.size(), done, ts, s.mean_mechanical_energy(), crit, ztop);
  }
  if (tiles > 1) {
    const std::size_t n = bed.size();
    for (int a = 0; a < tiles; ++a)
      for (int b = 0; b < tiles; ++b)
        if (a || b)
          for (std::size_t i = 0; i < n; ++i) bed.push_back(bed[i] + Vec3{a * lx0, b * ly0, 0});
    std::printf("bed tiled %d x %d: N=%zu in %.2f x %.2f m\n", tiles, tiles, bed.size(), lx, ly);
  }
  double surface = 0;
  {
    std::vector<double> z;
    for (const Vec3& x : bed) z.push_back(x.z);
    std::sort(z.begin(), z.end());
    surface = z[static_cast<std::size_t>(0.99 * z.size())] + kR;
  }

  std::printf("soil: %s\n", bonded ? "sandy_loam (study Table 1, bonded at every touching pair)"
                           : p.rolling.coefficient > 0
                               ? "bench_rolling (BENCH.md, unbonded, rolling resistance 0.1)"
                               : "bench (BENCH.md, unbonded)");
  std::printf("%-6s %-6s %7s %6s %8s %8s %8s %8s %9s %10s %9s %12s %8s\n", "bed", "case", "threads",
              "N", "steps", "dt", "cont/p", "rebuilds", "seconds", "Mpart-st/s", "cpu-s",
              "Mpart-st/cpu-s", "peakMB");
  const std::string tl = argc > 5 ? argv[5] : "12";
  const std::size_t warmup = argc > 6 ? std::strtoul(argv[6], nullptr, 10) : 200;
  for (char tc : tl) {
    const int threads = tc - '0';
    omp_set_num_threads(threads);
    Simulation s(p);
    for (const Vec3& x : bed) s.add_particle(x, kR, kRho);
    add_bin(s, lx, ly, p);
    if (kase == "plate") {
      const Vec3 half{0.0025, 0.05, 0.05};
      const Vec3 c{0.04, ly / 2, surface - 0.04 + half.z};
      s.remove_particles([&](const Vec3& x, double r) {
        return std::abs(x.x - c.x) < half.x + r && std::abs(x.y - c.y) < half.y + r &&
               std::abs(x.z - c.z) < half.z + r;
      });
      WallPose pose;
      pose.origin = c;
      WallMotion mo;
      mo.velocity = {2.22, 0, 0};
      s.add_wall(make_block(half), pose, mo, p.ball_wall);
    }
    const std::size_t bonds_installed = bonded ? s.install_bonds(0.0) : 0;
    s.step(warmup);
    const std::size_t r0 = s.stats().neighbour_rebuilds;
    const std::uint64_t asleep0 = s.stats().asleep_ball_steps;
    const double c0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    s.step(steps);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = cpu_seconds() - c0;
    const StepStats& st = s.stats();
    const double ps = static_cast<double>(s.size() * steps);
    std::printf("%-6s %-6s %7d %6zu %8zu %8.1e %8.2f %8zu %9.3f %10.3f %9.3f %12.3f %8.0f\n",
                size.c_str(), kase.c_str(), threads, s.size(), steps, s.timestep(),
                static_cast<double>(st.contacts) / static_cast<double>(s.size()),
                st.neighbour_rebuilds - r0, sec, ps / sec / 1e6, cpu, ps / cpu / 1e6, peak_mb());
    std::fflush(stdout);
    if (p.sleep.enabled)
      std::printf("       sleeping soil: %.3f of the timed ball-steps asleep\n",
                  static_cast<double>(st.asleep_ball_steps - asleep0) / ps);
    if (bonded) {
      const BondCounts b = s.bonds();
      std::printf("       bonds installed %zu, intact %zu, broken in tension %zu, in shear %zu\n",
                  bonds_installed, b.intact, b.broken_tension, b.broken_shear);
    }
    if (kase == "plate") {
      const WallLoad l = s.wall_load(1, s.wall_origin(1));
      std::printf("       plate force on wall (N): %.3f %.3f %.3f, contacts %d\n", l.force.x,
                  l.force.y, l.force.z, l.contacts);
    }
    // FNV-1a over the bits of every position: equal hashes = bit-identical runs (compare builds,
    // thread counts and instruction sets with it)
    std::uint64_t hash = 14695981039346656037ull;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const Vec3 x = s.position(i);
      for (double c : {x.x, x.y, x.z}) {
        std::uint64_t b;
        std::memcpy(&b, &c, sizeof b);
        for (int k = 0; k < 8; ++k) hash = (hash ^ ((b >> (8 * k)) & 0xff)) * 1099511628211ull;
      }
    }
    std::printf("       state hash (positions): %016llx\n", static_cast<unsigned long long>(hash));
  }
  return 0;
}
