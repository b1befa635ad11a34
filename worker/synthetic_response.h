#pragma once
// The synthetic runner's response (worker/synthetic_runner.cpp): a TEST DOUBLE, NOT physics.
// Header-only so a test can compute exactly (bit for bit) what a synthetic worker will report,
// e.g. to drive a loop planner in-process and compare with a loop study run through the service.
//
// Levels (made up, smooth in every axis) at depth d [m], gang g and tilt t [deg], speed v [m/s]:
//   L = 2000 d (1 + 0.02 g)(1 + 0.1 v)(1 + 0.005 t); draft L, |vertical| 0.4 L, lateral 0.01 g L,
//   throw_total 0.001 L.
// Each model effect (ModelOptions.effects) changes them in closed form, neutral = no change,
// each with its own fingerprint (as in tests/loop/synthetic_model.h), with D = d / 0.0375 m,
// G = |g| / 10, s = gradient x (d - 0.0375 m):
//   rolling_resistance mu:  draft x (1 + 2 mu D), vertical x (1 + 1.2 mu D), throw x (1 - 0.8 mu)
//   tool_friction f:        draft x (1 + 0.15 (f-1)), vertical x (1 + 0.6 (f-1)(1 + 0.5 G)),
//                           lateral x (1 + 0.4 (f-1))
//   tool_adhesion c [Pa]:   draft + c A, vertical + 0.3 c A, A = d x 0.03 m
//   free_rolling_disc tau:  disc only: draft - 0.15 L G/(1+G) + tau/0.1525,
//                           vertical - 0.04 L G/(1+G) + 0.5 tau/0.1525
//   strength_depth_gradient: forces x (1 + s), throw x (1 + 0.3 s)
//   rate_damping k:         draft x (1 + 0.4 k v), throw x (1 - 0.3 k v)
// The history is level x ramp x (1 + 0.05 u), u uniform in [-1, 1) from (seed, step, channel)
// only, so runs on the same seed share their noise (common random numbers) and the summary's
// means (over the steady second half) carry a seed-dependent error of about 0.3 %.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "furrow/scenarios/scenario.h"

namespace furrow::worker::synthetic {

struct Input {
  bool disc = true;
  double gang_deg = 0, tilt_deg = 0, depth_m = 0, speed_m_s = 0;  // 0 depth/speed: defaults
  scenarios::Effects effects;
  std::uint64_t seed = 1;
};

struct Levels {
  double draft = 0, vertical = 0, lateral = 0, throw_total = 0, speed = 1;
};

inline Levels levels(const Input& in) {
  Levels l;
  const double speed = in.speed_m_s > 0 ? in.speed_m_s : 1;
  const double depth = in.depth_m > 0 ? in.depth_m : 0.05;
  const double level =
      2000 * depth * (1 + 0.02 * in.gang_deg) * (1 + 0.1 * speed) * (1 + 0.005 * in.tilt_deg);
  const auto& e = in.effects;
  const double D = depth / 0.0375, G = std::abs(in.gang_deg) / 10;
  const double mu = e.rolling_resistance, f = e.tool_friction_factor - 1;
  const double s = e.strength_depth_gradient_per_m * (depth - 0.0375);
  const double k = e.rate_damping_per_m_s;
  const double area = depth * 0.03;
  double draft = level * (1 + 2 * mu * D) * (1 + 0.15 * f) * (1 + s) * (1 + 0.4 * k * speed);
  double vertical = 0.4 * level * (1 + 1.2 * mu * D) * (1 + 0.6 * f * (1 + 0.5 * G)) * (1 + s);
  draft += e.tool_adhesion_pa * area;
  vertical += 0.3 * e.tool_adhesion_pa * area;
  if (in.disc && e.free_rolling_disc) {
    const double tr = e.bearing_torque_nm / 0.1525;
    draft += -0.15 * level * G / (1 + G) + tr;
    vertical += -0.04 * level * G / (1 + G) + 0.5 * tr;
  }
  l.draft = draft;
  l.vertical = vertical;
  l.lateral = 0.01 * in.gang_deg * level * (1 + 0.4 * f) * (1 + s);
  l.throw_total = 0.001 * level * (1 - 0.8 * mu) * (1 - 0.3 * k * speed) * (1 + 0.3 * s);
  l.speed = speed;
  return l;
}

inline std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

inline double noise(std::uint64_t seed, std::int64_t step, int channel) {
  const auto h = splitmix((seed * 0x100000001b3ull) ^ (static_cast<std::uint64_t>(step) * 8 +
                                                       static_cast<std::uint64_t>(channel)));
  return static_cast<double>(h >> 11) / static_cast<double>(1ull << 53) * 2 - 1;  // [-1, 1)
}

struct Sample {
  double draft = 0, vertical = 0, lateral = 0;  // vertical signed (+z), so negative here
};

inline Sample sample(const Levels& l, std::uint64_t seed, std::int64_t step, int total) {
  const double ramp = std::min(1.0, 4.0 * static_cast<double>(step) / total);
  return {l.draft * ramp * (1 + 0.05 * noise(seed, step, 0)),
          -l.vertical * ramp * (1 + 0.05 * noise(seed, step, 1)),
          l.lateral * ramp * (1 + 0.05 * noise(seed, step, 2))};
}

// Whether a step's sample belongs to the steady half the summary averages.
inline bool steady(std::int64_t step, int total) { return step * 2 >= total; }

// The summary's means, exactly as the runner computes them (same operations, same order).
struct Means {
  double draft = 0, vertical = 0, lateral = 0, throw_total = 0;
};
inline double mean_of(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  return v.empty() ? 0 : m / static_cast<double>(v.size());
}
inline Means means(const Input& in, int steps, int every) {
  const Levels l = levels(in);
  const int total = std::max(steps, every);
  std::vector<double> d, v, la;
  for (std::int64_t step = 0; step < total; step += every) {
    if (!steady(step, total)) continue;
    const Sample s = sample(l, in.seed, step, total);
    d.push_back(s.draft);
    v.push_back(s.vertical);
    la.push_back(s.lateral);
  }
  return {mean_of(d), mean_of(v), mean_of(la), l.throw_total};
}

}  // namespace furrow::worker::synthetic
