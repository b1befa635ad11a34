#pragma once
// The scheduler: leases, heartbeats, completions and failures, lease expiry, and the advancement
// of studies (finishing a study when its last run ends, feeding a loop study batch by batch
// through the loop hook). The Store stores, the Scheduler schedules.
//
// Design: the Scheduler works on the Store's database, under the Store's lock, in the same
// transactions as before the split (issue 18): every public call takes the Store's mutex and
// opens one Transaction on the Store's Db, exactly as the Store did. It is a friend of Store and
// binds references to the Store's Db, mutex and options at construction, so its statements read
// as they did in the Store; it also uses the Store's locked reads and writes (study_locked,
// runs_locked, insert_runs, and the run cache's copy_result). One call goes the other way: a
// study submitted with nothing to simulate (no runs, or every run reused from the store) is
// finished at once in the Store's submit transaction, so the Scheduler registers
// itself with its Store (Store::scheduler_) and the Store is a friend of the Scheduler for that
// call (finish_study_if_done) only. One Scheduler per Store, constructed right after it and
// destroyed before it; a Store with no Scheduler stores but never finishes a study.
// Thread-safe like the Store: everything runs behind the Store's one mutex.
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "db.h"
#include "furrow/v1/study_service.pb.h"
#include "furrow/v1/worker_service.pb.h"
#include "store.h"

namespace furrow::server {

struct LeaseGrant {
  std::string run_id, study_id, token;
  std::int64_t attempt = 0, deadline_ms = 0;
  furrow::v1::RunSpec spec;
};

// The answer to anything a worker sends on a lease.
struct LeaseStatus {
  enum Code { kOk, kStale, kCancelled, kBadChunk, kBadSummary } code = kOk;
  std::string message;  // why, for the worker's log
  std::string run_id, study_id;
  std::int64_t attempt = 0, deadline_ms = 0, next_sequence = 0;
  bool study_finished = false;  // this call finished the study (its analysis is stored)
  // Complete only: queued runs of the same physics completed from this run's result (the run
  // cache's twins, server/run_cache.cpp), for the watchers of their studies.
  std::vector<std::string> twins_completed;
};

// What the loop orchestration says when every run of a loop study's current batch has finished
// (or one has failed): queue the next batch, finish the study with the report, fail it, or wait
// (no planner registered yet: the submit or the restart replay is still setting it up).
struct LoopAdvance {
  enum Kind { kRuns, kDone, kFail, kWait } kind = kWait;
  std::vector<LoopRun> runs;  // kRuns: the next batch
  std::string stage;          // the planner's stage after this step
  std::string section_json;   // kDone / kFail: the analysis "loop" section
  std::string markdown;       // kDone: the report as Markdown
};
// Called with the store's lock held, inside the transaction that completed (or failed) the run,
// so the next batch is inserted in that same transaction. Must not call back into the Store or
// the Scheduler.
using LoopHook = std::function<LoopAdvance(const furrow::v1::Study& study,
                                           const std::vector<furrow::v1::Run>& runs)>;

class Scheduler {
 public:
  // Registers itself with `store` (see the design note above); `store` must outlive it.
  explicit Scheduler(Store& store);
  ~Scheduler();
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // Loop studies.
  void set_loop_hook(LoopHook hook);
  // Fails a loop study now (replay mismatch): cancels its pending runs, stores the reason.
  void fail_loop_study(const std::string& study_id, const std::string& section_json);
  // Re-checks a study (after its planner was registered): advances or finishes it if its current
  // batch is complete. Returns true when the study finished.
  bool poke(const std::string& study_id);

  // Worker protocol. `lease` takes the next queued run the worker can run: highest priority,
  // then first submitted.
  std::optional<LeaseGrant> lease(const std::string& worker,
                                  const std::vector<std::string>& capabilities);
  LeaseStatus check(const std::string& token);
  LeaseStatus renew(const std::string& token, std::optional<double> progress);
  LeaseStatus add_chunk(const std::string& token, const furrow::v1::HistoryChunk& chunk);
  LeaseStatus complete(const std::string& token, const furrow::v1::RunSummary& summary,
                       std::int64_t chunks);
  LeaseStatus fail(const std::string& token, const std::string& error, bool retryable);
  // Snapshots (server/snapshot_store.cpp): stored for the lease's attempt (replacing an earlier
  // upload of the same attempt); served for the run's succeeded attempt only (Store::snapshot).
  LeaseStatus put_snapshot(const std::string& token, const std::string& format,
                           const std::string& data);

  // Requeues (or fails, after max_attempts) every run whose lease deadline has passed; returns
  // the affected run ids.
  std::vector<std::string> expire_leases();
  // After a restart, workers need a moment to reconnect: push every deadline to now + lease.
  void grace_leases();

 private:
  friend class Store;  // Store::insert_study: finish_study_if_done for a study with nothing to run

  // Why a completion's summary cannot be what its stored history gives ("" = consistent).
  std::string summary_contradicts_history(const std::string& run_id, std::int64_t attempt,
                                          const furrow::v1::RunSummary& summary);
  // All with mu_ held and inside a transaction.
  LeaseStatus lookup(const std::string& token);
  // The run cache's key of the run's result, made by `model_version` (server/run_key.h).
  std::string result_key(const std::string& run_id, const std::string& model_version);
  // Completes from `run_id`'s fresh result every queued run of the same physics (a twin study
  // submitted while it ran), finishing or advancing their studies other than `study_id` (the
  // caller's); returns their ids.
  std::vector<std::string> complete_queued_twins(const std::string& run_id,
                                                 const std::string& study_id,
                                                 const std::string& key,
                                                 const std::string& model_version,
                                                 std::int64_t attempt);
  // Removes a lease row (the run is finished, failed, handed back or cancelled).
  void delete_lease(const std::string& token);
  void expire_one(const std::string& run_id, std::int64_t attempt, const std::string& reason);
  void requeue_or_fail(const std::string& run_id, const std::string& reason, bool handback);
  bool finish_study_if_done(const std::string& study_id);
  bool advance_loop(const std::string& study_id);
  // One round of advance_loop: the study waits (a batch running, no planner yet, not active),
  // got its next batch inserted, or ended (done or failed).
  enum class LoopStep { kWaiting, kQueuedBatch, kEnded };
  LoopStep loop_step(const std::string& study_id);
  void end_loop(const std::string& study_id, bool failed, const std::string& section_json,
                const std::string& markdown);
  void touch_study_running(const std::string& study_id);

  Store& store_;
  // The Store's own (the Store outlives the Scheduler).
  const StoreOptions& options_;
  std::mutex& mu_;
  Db& db_;
  LoopHook loop_hook_;  // guarded by mu_
};

}  // namespace furrow::server
