#pragma once
// Helpers for the scenario physics tests: a sink that records samples, and test-fidelity specs.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "furrow/scenarios/presets.h"
#include "furrow/scenarios/scenario.h"

namespace furrow::scenarios::testing {

struct RecordingSink : ProgressSink {
  std::vector<HistorySample> history;
  double last_progress = 0;
  int cancel_after_samples = -1;
  void progress(double f) override { last_progress = f; }
  void samples(std::span<const HistorySample> s) override {
    history.insert(history.end(), s.begin(), s.end());
  }
  bool cancelled() override {
    return cancel_after_samples >= 0 && static_cast<int>(history.size()) >= cancel_after_samples;
  }
};

// A cache directory shared by the tests of one binary (beds are reused across runs).
inline std::filesystem::path cache_dir(const std::string& name) {
  const char* b = std::getenv("FURROW_BUILD_DIR");
  std::filesystem::path p =
      b ? std::filesystem::path(b) / "test-beds" / name
        : std::filesystem::temp_directory_path() / ("furrow-test-beds-" + name);
  std::filesystem::create_directories(p);
  return p;
}

inline ScenarioSpec disc_spec(double gang_deg, double depth_m) {
  ScenarioSpec s;
  s.fidelity = "test";
  s.bed.soil = sandy_loam();
  apply_fidelity(s.fidelity, ToolKind::kDisc, s.bed);
  s.bed.soil = sandy_loam(s.bed.soil.particle_diameter_m);
  s.tool.kind = ToolKind::kDisc;
  s.point.gang_angle_deg = gang_deg;
  s.point.depth_m = depth_m;
  s.history_every = 10;
  // PFC's default safety factor (PHYSICS.md section 5) on the engine's conservative estimate
  // (stiffness sums with the dashpot factor): fewer steps for the tests.
  s.timestep_safety = 0.8;
  return s;
}

// Coulomb limit torque on the cylinder swept by a vane (radius a_s, height h_m, side plus the
// bottom end; the top flush with the free surface) under the hydrostatic vertical stress
// gamma z and a lateral stress K gamma z, friction coefficient mu (vane_test.cpp derives it):
//   T = mu gamma (K pi a_s^2 H^2 + 2 pi a_s^3 H / 3)
inline double vane_coulomb_torque(double mu, double k, double a_s, double gamma,
                                  double h_m = 0.05) {
  const double pi = std::numbers::pi;
  return mu * gamma * (k * pi * a_s * a_s * h_m * h_m + 2 * pi * a_s * a_s * a_s * h_m / 3);
}

}  // namespace furrow::scenarios::testing
