#pragma once
// Runs a parsed scene: builds the Simulation, steps it, writes wall force histories (CSV, one
// file per wall) and particle snapshots (VTK .vtp files plus a .pvd collection).
#include <iosfwd>
#include <string>

#include "scene.h"

namespace furrow::dem::scene {

struct RunResult {
  std::size_t steps = 0;
  double time_s = 0;
  double timestep_s = 0;
  std::size_t snapshots = 0;
  std::size_t history_rows = 0;  // per wall
};

// Consumes the scene's walls (they move into the Simulation). Progress goes to `log`.
RunResult run_scene(Scene& scene, std::ostream& log);

}  // namespace furrow::dem::scene
