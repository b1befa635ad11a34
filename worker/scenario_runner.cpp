// The default runner: the DEM scenarios, through the proto <-> scenario conversion in
// worker/run_spec_convert.{h,cpp}.
#include <stdexcept>

#include "furrow/scenarios/scenario.h"
#include "furrow/spec/run_to_scenario.h"
#include "run_spec_convert.h"
#include "runner.h"

namespace furrow::worker {
namespace {

class Adapter final : public furrow::scenarios::ProgressSink {
 public:
  explicit Adapter(RunSink& sink) : sink_(sink) {}
  void progress(double f) override { sink_.progress(f); }
  void samples(std::span<const furrow::scenarios::HistorySample> in) override {
    std::vector<furrow::v1::HistorySample> out;
    out.reserve(in.size());
    for (const auto& s : in) {
      auto& h = out.emplace_back();
      h.set_step(s.step);
      h.set_time_s(s.time_s);
      h.set_tool_travel_m(s.travel_m);
      h.set_draft_n(s.draft_n);
      h.set_vertical_n(s.vertical_n);
      h.set_lateral_n(s.lateral_n);
      h.set_torque_nm(s.torque_nm);
      h.set_spin_rad_s(s.spin_rad_s);
    }
    sink_.samples(std::move(out));
  }
  bool cancelled() override { return sink_.cancelled(); }

 private:
  RunSink& sink_;
};

class ScenarioRunner final : public Runner {
 public:
  explicit ScenarioRunner(ScenarioOptions o) : o_(std::move(o)) {}
  furrow::v1::RunSummary run(const furrow::v1::RunSpec& spec, RunSink& sink) override {
    const furrow::scenarios::ScenarioSpec scenario = furrow::spec::to_scenario(spec);
    Adapter adapter(sink);
    furrow::scenarios::RunOptions options;
    options.bed_cache_dir = o_.bed_cache_dir;
    options.threads = o_.threads;
    try {
      furrow::scenarios::ScenarioResult result = furrow::scenarios::run(scenario, adapter, options);
      if (!result.snapshot_vtp.empty()) sink.snapshot("vtp", std::move(result.snapshot_vtp));
      return to_summary(result, scenario, spec.seed());
    } catch (const furrow::scenarios::Cancelled&) {
      throw RunCancelled{};
    }
  }

 private:
  ScenarioOptions o_;
};

}  // namespace

std::unique_ptr<Runner> make_scenario_runner(ScenarioOptions o) {
  return std::make_unique<ScenarioRunner>(std::move(o));
}

}  // namespace furrow::worker
