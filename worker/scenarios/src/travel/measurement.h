#pragma once
// A measurement of a travelling tool's run (run_travel.cpp), in the manner of DEM-Engine's
// trackers and LAMMPS's computes: it sees every history sample and writes its values into the
// result when the travel ends. Adding one = one file here plus one line in registry.cpp
// (docs/ARCHITECTURE.md, "How to add a measurement").
#include <cstddef>
#include <memory>
#include <vector>

#include "furrow/dem/simulation.h"
#include "furrow/scenarios/measure.h"
#include "furrow/scenarios/placement.h"
#include "furrow/scenarios/scenario.h"

namespace furrow::scenarios::travel {

// What every measurement may read; fixed for the run.
struct TravelContext {
  const ScenarioSpec& spec;
  const Placement& place;  // at the start of the travel
  const TravelPlan& plan;
  const Snapshot& before;  // the bed as loaded, before the tool moved
  const std::vector<dem::Triangle>& outline;  // the tool's triangles, body frame (pictures)
  std::size_t wall;                           // the tool's wall in the simulation
  double station_spacing_m;                   // the study's spacing of the throw stations
  double solid_fraction;                      // the bed's
};

// One history sample, after its steps.
struct TravelSample {
  const HistorySample& history;
  double y_ref_m;      // the tool's reference point (its lowest point) along travel
  bool in_window;      // y_ref_m inside the steady window
  int index;           // samples taken before this one
};

class TravelMeasurement {
 public:
  virtual ~TravelMeasurement() = default;
  virtual void on_sample(const TravelContext&, const dem::Simulation&, const TravelSample&) {}
  // The travel has ended: the values go into `result` (fields, metrics, notes).
  virtual void finish(const TravelContext&, const dem::Simulation&, ScenarioResult& result) = 0;
};

// Every measurement of a travelling run, in the order their values are written.
std::vector<std::unique_ptr<TravelMeasurement>> travel_measurements(const TravelContext& context);

// The measurements, one file each.
std::unique_ptr<TravelMeasurement> make_window_forces();
std::unique_ptr<TravelMeasurement> make_disc_part_loads();
std::unique_ptr<TravelMeasurement> make_engine_bookkeeping();
std::unique_ptr<TravelMeasurement> make_throw_height_and_surcharge(const TravelContext& context);
std::unique_ptr<TravelMeasurement> make_running_section();
std::unique_ptr<TravelMeasurement> make_disturbance();

}  // namespace furrow::scenarios::travel
