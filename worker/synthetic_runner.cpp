// The synthetic runner: a test double for the service tests (queue, leases, streaming, crash and
// restart), so they do not depend on the physics. Its force history is a smooth made-up function
// of the operating point plus deterministic pseudo-noise from the seed: the same spec gives the
// same numbers on any worker, which is what the service tests need. It is NOT a model of soil;
// its results say fidelity "synthetic" and model_version "synthetic-test-double". The response,
// including its documented closed-form dependence on each model effect (so a loop study can run
// through the service against it), is in synthetic_response.h.
#include <chrono>
#include <cmath>
#include <thread>

#include "furrow/spec/run_to_scenario.h"
#include "run_spec_convert.h"
#include "runner.h"
#include "synthetic_pictures.h"
#include "synthetic_response.h"

namespace furrow::worker {
namespace {

furrow::v1::Stat block_stat(const std::vector<double>& v) {
  furrow::v1::Stat s;
  if (v.empty()) return s;
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double var = 0;
  for (double x : v) var += (x - mean) * (x - mean);
  s.set_mean(mean);
  s.set_sd(v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0);
  constexpr int kBlocks = 10;
  const size_t per = v.size() / kBlocks;
  if (per > 0) {
    std::vector<double> b(kBlocks, 0);
    for (int k = 0; k < kBlocks; ++k) {
      for (size_t i = 0; i < per; ++i)
        b[static_cast<size_t>(k)] += v[static_cast<size_t>(k) * per + i];
      b[static_cast<size_t>(k)] /= static_cast<double>(per);
    }
    double bv = 0;
    for (double x : b) bv += (x - mean) * (x - mean);
    s.set_standard_error(std::sqrt(bv / (kBlocks - 1) / kBlocks));
    s.set_blocks(kBlocks);
  }
  return s;
}

class SyntheticRunner final : public Runner {
 public:
  explicit SyntheticRunner(SyntheticOptions o) : o_(o) {}

  furrow::v1::RunSummary run(const furrow::v1::RunSpec& spec, RunSink& sink) override {
    const auto start = std::chrono::steady_clock::now();
    const int every =
        spec.measure().history_every_n_steps() > 0 ? spec.measure().history_every_n_steps() : 10;
    const auto& p = spec.point();
    synthetic::Input in;
    in.disc = spec.tool().has_disc();
    in.gang_deg = p.gang_angle_deg();
    in.tilt_deg = p.tilt_angle_deg();
    in.depth_m = p.depth_m();
    in.speed_m_s = p.speed_m_s();
    in.seed = spec.seed();
    if (spec.model().effects_size() > 0) in.effects = furrow::spec::to_scenario(spec).effects;
    const synthetic::Levels level = synthetic::levels(in);
    const double speed = level.speed;
    constexpr double kDt = 1e-5;  // nominal step, s
    std::vector<furrow::v1::HistorySample> batch;
    std::vector<double> draft, vertical, lateral;
    std::int64_t first_steady = 0, last_steady = 0;
    const int total = std::max(o_.steps, every);
    const auto per_sample = std::chrono::duration<double>(o_.seconds * every / total);
    auto next = start;
    for (std::int64_t step = 0; step < total; step += every) {
      if (sink.cancelled()) throw RunCancelled{};
      const double t = static_cast<double>(step) * kDt;
      const synthetic::Sample v = synthetic::sample(level, spec.seed(), step, total);
      furrow::v1::HistorySample h;
      h.set_step(step);
      h.set_time_s(t);
      h.set_tool_travel_m(speed * t);
      h.set_draft_n(v.draft);
      h.set_vertical_n(v.vertical);
      h.set_lateral_n(v.lateral);
      if (synthetic::steady(step, total)) {
        if (draft.empty()) first_steady = step;
        last_steady = step;
        draft.push_back(h.draft_n());
        vertical.push_back(h.vertical_n());
        lateral.push_back(h.lateral_n());
      }
      batch.push_back(h);
      if (batch.size() >= 20) {
        sink.samples(std::move(batch));
        batch.clear();
        sink.progress(static_cast<double>(step) / total);
      }
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(per_sample);
      std::this_thread::sleep_until(next);
    }
    if (!batch.empty()) sink.samples(std::move(batch));
    sink.progress(1.0);
    furrow::v1::RunSummary s;
    *s.mutable_draft_n() = block_stat(draft);
    *s.mutable_vertical_n() = block_stat(vertical);
    *s.mutable_lateral_n() = block_stat(lateral);
    s.set_window_first_step(first_steady);
    s.set_window_last_step(last_steady);
    s.set_throw_total_m(level.throw_total);
    s.set_steps(total);
    s.set_timestep_s(kDt);
    s.set_run_seconds(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    s.set_model_version("synthetic-test-double");
    s.set_fidelity("synthetic");
    s.set_seed(spec.seed());
    s.set_bed_hash("synthetic");
    s.set_notes("synthetic runner: a deterministic test double for the service tests, not physics");
    SyntheticArtefacts art = synthetic_artefacts(spec, s);
    s.set_particles(art.particles);
    if (!art.snapshot_vtp.empty()) sink.snapshot("vtp", std::move(art.snapshot_vtp));
    return s;
  }

 private:
  SyntheticOptions o_;
};

}  // namespace

std::unique_ptr<Runner> make_synthetic_runner(SyntheticOptions o) {
  return std::make_unique<SyntheticRunner>(o);
}

}  // namespace furrow::worker
