#pragma once
// The loop studies' planners (docs/service.md "Loop studies"): one loop::LoopPlanner per active
// loop study, fed batch by batch through the Scheduler's loop hook. The planner is deterministic,
// so after a restart each active planner is rebuilt by replaying the stored results batch by batch
// (a mismatch in request ids or run specs fails the study loudly rather than guessing).
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "furrow/loop/planner.h"
#include "scheduler.h"
#include "store.h"

namespace furrow::server {

class LoopOrchestrator {
 public:
  // Registers itself as the scheduler's loop hook.
  LoopOrchestrator(Store& store, Scheduler& scheduler);
  ~LoopOrchestrator();
  LoopOrchestrator(const LoopOrchestrator&) = delete;
  LoopOrchestrator& operator=(const LoopOrchestrator&) = delete;

  // A new loop study: checks the spec against the dataset (throws furrow::spec::InvalidSpec
  // naming the field), stores the study with the planner's first batch, registers the planner.
  Store::Submitted submit(const furrow::v1::StudySpec& spec, const furrow::v1::Dataset& dataset,
                          const std::string& idempotency_key, const std::string& owner);

  // After a restart: rebuilds the planner of every active loop study by replay. Returns the
  // number of planners rebuilt; a study whose replay does not match is failed with the reason.
  int recover();

  // Drops a cancelled study's planner (nothing more will be submitted to it).
  void forget(const std::string& study_id);

  // The hook (public for tests): see LoopHook in scheduler.h.
  LoopAdvance advance(const furrow::v1::Study& study, const std::vector<furrow::v1::Run>& runs);

 private:
  struct Active;
  Store& store_;
  Scheduler& scheduler_;
  std::mutex mu_;
  std::map<std::string, std::unique_ptr<Active>> active_;
};

// The RunSpecs and tags of one planner batch.
std::vector<LoopRun> loop_runs_for(const furrow::v1::StudySpec& spec,
                                   const furrow::v1::Dataset& dataset,
                                   const std::vector<loop::SimRequest>& batch, int batch_index);

}  // namespace furrow::server
