#pragma once
// A SYNTHETIC ANALYTIC SIMULATOR for testing the loop's statistics: NOT furrow's DEM and NOT
// physics evidence. It is a closed-form response model of a disc and a hoe opener whose outputs
// depend smoothly on the operating point, with every registry effect giving a known, distinct
// fingerprint (which outputs move, and how the shift grows with depth, gang angle, speed or tool):
//   rolling_resistance mu: draft x (1 + 2 mu D), vertical x (1 + 1.2 mu D), throw x (1 - 0.8 mu)
//   tool_friction f:       vertical + 0.6 (f-1) V0 (1 + 0.5 G + 0.3 T), lateral + 0.4 (f-1) |L0|,
//                          draft + 0.15 (f-1) D0
//   tool_adhesion c [Pa]:  draft + c A, vertical + 0.3 c A, A = depth x 0.03 m (contact area)
//                          (optionally growing with the gang angle: adhesion_gang_growth)
//   free_rolling_disc tau: disc only: draft - 0.15 D0 G/(1+G) + tau/R, vertical - 0.1 V0 G/(1+G)
//                          + 0.5 tau/R, throw x (1 - 0.05 G)   (R = 0.1525 m)
//   strength_depth_gradient g: forces x (1 + g (depth - 0.0375 m)), throw x (1 + 0.3 g (...))
//   rate_damping k:        draft x (1 + 0.4 k v), throw x (1 - 0.3 k v), height x (1 - 0.4 k v)
// with D = depth/0.0375 m, G = gang/10 deg, T = tilt/10 deg, v = speed in m/s. Model noise:
// every output gets a relative Gaussian error of `noise_rel` drawn from (seed, operating point,
// output) only (so common random numbers cancel it exactly in a finite difference) plus
// `noise_rel_param` drawn also from the effect settings (so they do not cancel perfectly, as in a
// DEM where a parameter change moves particles differently). `bed_response_sd` scales each bed's
// whole response to the effects by its own gain 1 + bed_response_sd x N(0,1) drawn from the seed
// (bed_gain(seed)): a bed whose packing responds more or less strongly than the mean bed, the
// chaotic mini DEM's behaviour (its common-random-number noise ratio 0.3 - 0.5).
// An optional "hidden" effect outside the registry (coarser particles): throw x 1.35, throw height
// x 1.3, draft x (1 + 0.25 x 0.0375 m / depth).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <string>

#include "furrow/loop/dataset.h"
#include "furrow/loop/outputs.h"
#include "furrow/loop/sim_request.h"

namespace furrow::loop::testing {

struct SyntheticModel {
  double noise_rel = 0.03;
  double noise_rel_param = 0.005;
  double bed_response_sd = 0;
  bool hidden_coarse_particles = false;
  // Tool adhesion whose fingerprint changes with its value (the runoff tests): the draft offset
  // c A grows with the gang angle by a factor 1 + adhesion_gang_growth x (c / 10 kPa) x G, so a
  // chord over the probes, extrapolated to another c, has the wrong shape (a linearised fit
  // misjudges the effect's chi-square; the DEM's nonlinear responses do the same). 0: the
  // registry's plain offset.
  double adhesion_gang_growth = 0;

  double bed_gain(std::uint64_t seed) const {
    return 1 + bed_response_sd * gaussian(mix(seed ^ 0x62656467ULL));
  }

  static std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }
  static std::uint64_t bits(double v) {
    std::uint64_t b = 0;
    std::memcpy(&b, &v, sizeof b);
    return b;
  }
  static double gaussian(std::uint64_t key) {  // Box-Muller from two hashed uniforms
    const double u1 = (static_cast<double>(mix(key) >> 11) + 0.5) / 9007199254740992.0;
    const double u2 =
        (static_cast<double>(mix(key ^ 0x5bd1e995ULL) >> 11) + 0.5) / 9007199254740992.0;
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
  }
  static std::uint64_t point_key(const PointSpec& p, std::uint64_t seed) {
    std::uint64_t k = mix(seed);
    for (double v : {p.gang_deg, p.tilt_deg, p.depth_m, p.speed_m_s}) k = mix(k ^ bits(v));
    for (char c : p.tool) k = mix(k ^ static_cast<unsigned char>(c));
    return k;
  }
  static std::uint64_t effects_key(const scenarios::Effects& e) {
    std::uint64_t k = 0;
    for (double v : {e.rolling_resistance, e.tool_friction_factor, e.tool_adhesion_pa,
                     e.bearing_torque_nm, e.strength_depth_gradient_per_m, e.rate_damping_per_m_s})
      k = mix(k ^ bits(v));
    return mix(k ^ (e.free_rolling_disc ? 1 : 0));
  }

  // Noise-free response.
  Outputs expected(const PointSpec& p, const scenarios::Effects& e) const {
    const double D = p.depth_m / 0.0375, G = p.gang_deg / 10, T = p.tilt_deg / 10, v = p.speed_m_s;
    const bool disc = p.tool == "disc";
    double draft, vertical, lateral = 0, throw_total, height = 0;
    if (disc) {
      draft = 12 * std::pow(D, 1.6) * (0.5 + 0.5 * G + 0.1 * G * G) * (1 + 0.1 * (v / 2.22 - 1)) *
              (1 - 0.05 * T);
      vertical = 15 * D * (1 + 0.1 * G) * (1 - 0.1 * T);
      lateral = 10 * std::pow(D, 1.5) * (G - 0.3);
      throw_total = 0.15 * (1 + 0.2 * G) * std::sqrt(D) * std::pow(v / 2.22, 0.8) * (1 + 0.1 * T);
    } else {
      draft = 150 * std::pow(D, 1.5) * (1 + 0.15 * (v / 2.22 - 1));
      vertical = 50 * D;
      throw_total = 0.22 * std::sqrt(D) * std::pow(v / 2.22, 0.8);
      height = 0.11 * v / 2.22;
    }
    const double d0 = draft, v0 = vertical, l0 = lateral;
    // rolling resistance
    const double mu = e.rolling_resistance;
    draft *= 1 + 2 * mu * D;
    vertical *= 1 + 1.2 * mu * D;
    throw_total *= 1 - 0.8 * mu;
    // tool friction
    const double f = e.tool_friction_factor - 1;
    vertical += 0.6 * f * v0 * (1 + 0.5 * G + 0.3 * T);
    lateral += 0.4 * f * std::abs(l0);
    draft += 0.15 * f * d0;
    // adhesion
    const double area = p.depth_m * 0.03;
    draft += e.tool_adhesion_pa * area * (1 + adhesion_gang_growth * e.tool_adhesion_pa / 1e4 * G);
    vertical += 0.3 * e.tool_adhesion_pa * area;
    // free-rolling disc
    if (disc && e.free_rolling_disc) {
      const double tr = e.bearing_torque_nm / 0.1525;
      draft += -0.15 * d0 * G / (1 + G) + tr;
      vertical += -0.1 * v0 * G / (1 + G) + 0.5 * tr;
      throw_total *= 1 - 0.05 * G;
    }
    // strength gradient
    const double s = e.strength_depth_gradient_per_m * (p.depth_m - 0.0375);
    draft *= 1 + s;
    vertical *= 1 + s;
    lateral *= 1 + s;
    throw_total *= 1 + 0.3 * s;
    // rate damping
    const double k = e.rate_damping_per_m_s;
    draft *= 1 + 0.4 * k * v;
    throw_total *= 1 - 0.3 * k * v;
    height *= 1 - 0.4 * k * v;
    if (hidden_coarse_particles) {
      throw_total *= 1.35;
      height *= 1.3;
      draft *= 1 + 0.25 * 0.0375 / p.depth_m;
    }
    Outputs out;
    out[Output::kDraft] = draft;
    out[Output::kVertical] = vertical;
    out[Output::kThrowTotal] = throw_total;
    if (disc) out[Output::kLateral] = lateral;
    if (!disc) out[Output::kThrowHeight] = height;
    return out;
  }

  // One "run": the expected response with bed-seed noise.
  Outputs simulate(const PointSpec& p, const scenarios::Effects& e, std::uint64_t seed) const {
    Outputs out = expected(p, e);
    if (bed_response_sd != 0) {
      const Outputs neutral = expected(p, {});
      const double g = bed_gain(seed);
      for (std::size_t i = 0; i < kOutputCount; ++i)
        if (out.values[i])
          *out.values[i] = *neutral.values[i] + g * (*out.values[i] - *neutral.values[i]);
    }
    const std::uint64_t pk = point_key(p, seed), ek = effects_key(e);
    for (std::size_t i = 0; i < kOutputCount; ++i) {
      auto& v = out.values[i];
      if (!v) continue;
      const double n = noise_rel * gaussian(pk ^ (i * 0x100000001b3ULL)) +
                       noise_rel_param * gaussian(mix(pk ^ ek) ^ (i * 0x100000001b3ULL));
      *v *= 1 + n;
    }
    return out;
  }
  // A fidelity whose own bias mimics an effect (the confirmation tests): at `biased_fidelity`
  // every force scales by 1 + b (depth / 0.0375 m - 1) and the throw by 1 + 0.3 b (...), with
  // b = fidelity_depth_bias: exactly the strength-depth gradient's fingerprint (above) at
  // g = -b / 0.0375 m, the worst case for a loop; every other fidelity is the unbiased model.
  std::string biased_fidelity;
  double fidelity_depth_bias = 0;

  // A cheaper fidelity whose whole response is scaled (the screen-fidelity tests): at
  // `scaled_fidelity` every force is multiplied by cheap_force_gain x (1 + cheap_gain_depth_slope
  // (depth / 0.0375 m - 1)), baseline and effects alike (a relative response the same as at the
  // other fidelities, up to the depth slope), and every output gets cheap_extra_noise more
  // relative noise drawn from (seed, point, output, effects): a coarser bed's larger forces and
  // chaos.
  std::string scaled_fidelity;
  double cheap_force_gain = 1, cheap_gain_depth_slope = 0, cheap_extra_noise = 0;
  double cheap_gain(const PointSpec& p) const {
    return cheap_force_gain * (1 + cheap_gain_depth_slope * (p.depth_m / 0.0375 - 1));
  }

  Outputs operator()(const SimRequest& r) const {
    Outputs out = simulate(r.point, r.effects, r.seed);
    if (!scaled_fidelity.empty() && r.fidelity == scaled_fidelity) {
      const std::uint64_t k = mix(point_key(r.point, r.seed) ^ effects_key(r.effects) ^ 0x6368ULL);
      for (std::size_t i = 0; i < kOutputCount; ++i) {
        auto& v = out.values[i];
        if (!v) continue;
        const bool force = i == static_cast<std::size_t>(Output::kDraft) ||
                           i == static_cast<std::size_t>(Output::kVertical) ||
                           i == static_cast<std::size_t>(Output::kLateral);
        if (force) *v *= cheap_gain(r.point);
        *v *= 1 + cheap_extra_noise * gaussian(k ^ (i * 0x100000001b3ULL));
      }
      return out;
    }
    if (biased_fidelity.empty() || r.fidelity != biased_fidelity) return out;
    const double x = fidelity_depth_bias * (r.point.depth_m / 0.0375 - 1);
    for (Output o : {Output::kDraft, Output::kVertical, Output::kLateral})
      if (auto& v = out[o]) *v *= 1 + x;
    if (auto& v = out[Output::kThrowTotal]) *v *= 1 + 0.3 * x;
    return out;
  }
};

}  // namespace furrow::loop::testing
