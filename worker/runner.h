#pragma once
// How furrow-worker runs one RunSpec. Two implementations:
//   scenario  (default) the DEM: worker/run_spec_convert + furrow::scenarios::run
//   synthetic a TEST DOUBLE for the service tests: a deterministic made-up force history, no
//             physics, every result marked fidelity "synthetic". Never the default.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "furrow/v1/results.pb.h"
#include "furrow/v1/spec.pb.h"

namespace furrow::worker {

class RunSink {
 public:
  virtual ~RunSink() = default;
  virtual void progress(double fraction) = 0;
  virtual void samples(std::vector<furrow::v1::HistorySample> samples) = 0;  // in step order
  virtual bool cancelled() = 0;
  // The run's final particle state (format "vtp"), when its MeasureSpec.snapshots is set; called
  // at most once, after the last samples. The worker uploads it before Complete.
  virtual void snapshot(std::string format, std::string data) {
    (void)format;
    (void)data;
  }
};

// Thrown out of Runner::run when RunSink::cancelled() turned true.
struct RunCancelled {};

class Runner {
 public:
  virtual ~Runner() = default;
  // Throws std::invalid_argument for a spec the runner cannot run (not retryable), RunCancelled,
  // or another std::exception for a failed run.
  virtual furrow::v1::RunSummary run(const furrow::v1::RunSpec& spec, RunSink& sink) = 0;
};

struct SyntheticOptions {
  int steps = 2000;      // steps per run (a sample every measure.history_every_n_steps)
  double seconds = 1.0;  // wall time a run takes, spread over its steps
};
std::unique_ptr<Runner> make_synthetic_runner(SyntheticOptions options);

struct ScenarioOptions {
  std::filesystem::path bed_cache_dir;
  int threads = 0;
};
std::unique_ptr<Runner> make_scenario_runner(ScenarioOptions options);

}  // namespace furrow::worker
