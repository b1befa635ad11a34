#include "loop_orchestrator.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "furrow/spec/dataset.h"
#include "furrow/spec/validate.h"
#include "loop_convert.h"

namespace furrow::server {

namespace v1 = furrow::v1;
using nlohmann::json;

struct LoopOrchestrator::Active {
  loop::LoopPlanner planner;
  v1::StudySpec spec;
  v1::Dataset dataset;
  int batch = 0;  // the batch now in the queue
};

std::vector<LoopRun> loop_runs_for(const v1::StudySpec& spec, const v1::Dataset& dataset,
                                   const std::vector<loop::SimRequest>& batch, int batch_index) {
  std::vector<LoopRun> out;
  out.reserve(batch.size());
  for (const auto& r : batch) {
    LoopRun lr;
    lr.spec = run_spec_for(spec, dataset, r);
    lr.request_id = r.id;
    lr.purpose = std::string(loop::purpose_name(r.purpose));
    lr.batch = batch_index;
    out.push_back(std::move(lr));
  }
  return out;
}

namespace {

std::string failure(const std::string& reason) {
  return json{{"status", "failed"}, {"reason", reason}}.dump();
}

// How the loop's evidence was obtained: runs simulated by a worker, and runs completed from the
// store's results of earlier identical runs (docs/service.md, "Run reuse"). The planner cannot
// tell them apart (the results are the same bytes), so the report says it.
struct Provenance {
  int simulated = 0, reused = 0;
};
Provenance provenance(const std::vector<v1::Run>& runs) {
  Provenance p;
  for (const auto& r : runs) {
    if (r.state() != v1::RUN_STATE_SUCCEEDED) continue;
    (r.reused_from().empty() ? p.simulated : p.reused) += 1;
  }
  return p;
}

std::string provenance_line(const Provenance& p) {
  return "simulations run: " + std::to_string(p.simulated) +
         ", reused from the store: " + std::to_string(p.reused);
}

}  // namespace

LoopOrchestrator::LoopOrchestrator(Store& store, Scheduler& scheduler)
    : store_(store), scheduler_(scheduler) {
  scheduler_.set_loop_hook(
      [this](const v1::Study& st, const std::vector<v1::Run>& runs) { return advance(st, runs); });
}

LoopOrchestrator::~LoopOrchestrator() { scheduler_.set_loop_hook({}); }

Store::Submitted LoopOrchestrator::submit(const v1::StudySpec& spec, const v1::Dataset& dataset,
                                          const std::string& key, const std::string& owner) {
  const loop::Dataset data = furrow::spec::to_loop(dataset);
  const loop::LoopOptions options = loop_options(spec);
  auto active = std::unique_ptr<Active>(
      new Active{[&] {
                   try {
                     return loop::LoopPlanner(data, options);
                   } catch (const std::invalid_argument& e) {
                     throw furrow::spec::InvalidSpec("loop", std::string("loop: ") + e.what());
                   }
                 }(),
                 spec, dataset, 0});
  const auto first = active->planner.next_batch();
  const auto runs = loop_runs_for(spec, dataset, first, 0);
  for (size_t i = 0; i < runs.size(); ++i) {
    furrow::spec::validate_run(runs[i].spec, "runs[" + std::to_string(i) + "]");
  }
  const std::string stage = active->planner.stage();
  auto done = store_.submit_loop(spec, runs, key, stage, owner);
  if (done.existing) return done;
  {
    std::lock_guard lock(mu_);
    active_[done.study_id] = std::move(active);
  }
  // A fast worker may have finished the whole first batch before the planner was registered.
  scheduler_.poke(done.study_id);
  return done;
}

LoopAdvance LoopOrchestrator::advance(const v1::Study& study, const std::vector<v1::Run>& runs) {
  std::lock_guard lock(mu_);
  LoopAdvance out;
  auto it = active_.find(study.study_id());
  if (it == active_.end()) {
    out.kind = LoopAdvance::kWait;  // being registered (submit) or replayed (restart)
    return out;
  }
  Active& a = *it->second;
  auto fail = [&](const std::string& reason) {
    spdlog::error("loop study {} failed: {}", study.study_id(), reason);
    out.kind = LoopAdvance::kFail;
    out.section_json = failure(reason);
    active_.erase(it);
    return out;
  };
  for (const auto& r : runs) {
    if (r.state() == v1::RUN_STATE_FAILED) {
      return fail("run " + r.run_id() + " (" + r.loop_purpose() + ", loop request " +
                  std::to_string(r.loop_request_id()) + ") failed: " + r.error());
    }
  }
  std::vector<loop::SimResult> results;
  for (const auto& r : runs) {
    if (r.loop_batch() != a.batch) continue;
    if (r.state() != v1::RUN_STATE_SUCCEEDED) {
      return fail("run " + r.run_id() + " of the current batch ended in state " +
                  v1::RunState_Name(r.state()));
    }
    results.push_back({r.loop_request_id(), outputs_from_summary(r.summary())});
  }
  try {
    a.planner.submit_results(results);
    if (a.planner.done()) {
      const auto& report = a.planner.report();
      const Provenance runs_from = provenance(runs);
      out.kind = LoopAdvance::kDone;
      out.markdown = loop::to_markdown(report) + "\n## Through the service\n\n" +
                     provenance_line(runs_from) + " (docs/service.md, \"Run reuse\").\n";
      out.stage = "done";
      out.section_json = json{
          {"status", "done"},
          {"dataset_id", a.spec.loop().dataset_id()},
          {"batches", a.batch + 1},
          {"simulations_run", runs_from.simulated},
          {"reused_from_store", runs_from.reused},
          {"report", json::parse(loop::to_json(report))},
          {"markdown",
           out.markdown}}.dump();
      spdlog::info("loop study {} done after {} batches ({}): {}", study.study_id(), a.batch + 1,
                   provenance_line(runs_from), loop::verdict_name(report.verdict));
      active_.erase(it);
      return out;
    }
    const auto batch = a.planner.next_batch();
    if (batch.empty()) return fail("the loop planner is not done but asked for no simulations");
    ++a.batch;
    out.kind = LoopAdvance::kRuns;
    out.runs = loop_runs_for(a.spec, a.dataset, batch, a.batch);
    out.stage = a.planner.stage();
    spdlog::info("loop study {}: batch {} ({}, {} runs)", study.study_id(), a.batch, out.stage,
                 out.runs.size());
    return out;
  } catch (const std::exception& e) {
    return fail(std::string("loop planner: ") + e.what());
  }
}

void LoopOrchestrator::forget(const std::string& study_id) {
  std::lock_guard lock(mu_);
  active_.erase(study_id);
}

int LoopOrchestrator::recover() {
  int rebuilt = 0;
  for (const auto& id : store_.active_loop_studies()) {
    const auto study = store_.study(id);
    if (!study) continue;
    const auto runs = store_.runs(id, true);
    const auto& spec = study->spec();
    auto fail = [&](const std::string& reason) {
      spdlog::error("loop study {}: replay after restart failed, study failed: {}", id, reason);
      scheduler_.fail_loop_study(id, failure("replay after restart: " + reason));
    };
    const auto dataset = store_.dataset(spec.loop().dataset_id());
    if (!dataset) {
      fail("dataset '" + spec.loop().dataset_id() + "' is gone");
      continue;
    }
    try {
      auto active = std::unique_ptr<Active>(new Active{
          loop::LoopPlanner(furrow::spec::to_loop(*dataset), loop_options(spec)), spec, *dataset, 0});
      int max_batch = 0;
      for (const auto& r : runs) max_batch = std::max(max_batch, r.loop_batch());
      std::string mismatch;
      for (int b = 0; b <= max_batch && mismatch.empty(); ++b) {
        const auto requests = active->planner.next_batch();
        auto expected = loop_runs_for(spec, *dataset, requests, b);
        std::vector<const v1::Run*> stored;
        for (const auto& r : runs)
          if (r.loop_batch() == b) stored.push_back(&r);
        std::sort(stored.begin(), stored.end(), [](const auto* x, const auto* y) {
          return x->loop_request_id() < y->loop_request_id();
        });
        std::sort(expected.begin(), expected.end(),
                  [](const auto& x, const auto& y) { return x.request_id < y.request_id; });
        if (stored.size() != expected.size()) {
          mismatch = "batch " + std::to_string(b) + ": the store holds " +
                     std::to_string(stored.size()) + " runs, the planner asks for " +
                     std::to_string(expected.size());
          break;
        }
        std::vector<loop::SimResult> results;
        for (size_t i = 0; i < stored.size(); ++i) {
          const auto& s = *stored[i];
          const auto& e = expected[i];
          if (s.loop_request_id() != e.request_id || s.loop_purpose() != e.purpose ||
              s.spec().SerializeAsString() != e.spec.SerializeAsString()) {
            mismatch = "batch " + std::to_string(b) + ": stored run " + s.run_id() + " (request " +
                       std::to_string(s.loop_request_id()) + ", " + s.loop_purpose() +
                       ") differs from the planner's request " + std::to_string(e.request_id) +
                       " (" + e.purpose + ")";
            break;
          }
          if (b < max_batch) {
            if (s.state() != v1::RUN_STATE_SUCCEEDED) {
              mismatch = "run " + s.run_id() + " of the finished batch " + std::to_string(b) +
                         " is not succeeded";
              break;
            }
            results.push_back({s.loop_request_id(), outputs_from_summary(s.summary())});
          }
        }
        if (mismatch.empty() && b < max_batch) active->planner.submit_results(results);
      }
      if (!mismatch.empty()) {
        fail(mismatch);
        continue;
      }
      active->batch = max_batch;
      {
        std::lock_guard lock(mu_);
        active_[id] = std::move(active);
      }
      ++rebuilt;
      spdlog::info("loop study {}: planner rebuilt by replaying {} batches", id, max_batch);
      scheduler_.poke(id);
    } catch (const std::exception& e) {
      fail(e.what());
    }
  }
  return rebuilt;
}

}  // namespace furrow::server
