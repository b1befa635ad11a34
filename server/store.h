#pragma once
// The durable queue and result store: every state change is one SQLite transaction, so the file
// is consistent after kill -9 at any instant and a restarted server carries on from it.
// Thread-safe: one connection behind one mutex (SQLite serialises writers anyway).
// Storage only (studies, runs, datasets, history, snapshots, audit): leases, expiry and the
// advancement of studies are the Scheduler's (server/scheduler.h), which works on this Store's
// connection under this Store's mutex.
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "caller.h"
#include "db.h"
#include "furrow/v1/dataset_service.pb.h"
#include "furrow/v1/study_service.pb.h"
#include "furrow/v1/worker_service.pb.h"

namespace furrow::server {

std::int64_t now_ms();
std::string random_id(const char* prefix, int hex_digits);

struct StoreOptions {
  std::int64_t lease_ms = 30'000;  // lease length; every heartbeat renews it by this much
  int max_attempts = 3;            // leases a run may lose (expiry, crash) before it fails
  // Hand-backs (a worker's retryable Fail: SIGTERM, shutdown) a run may take before it fails
  // with the reason: polite, so not counted as lost attempts, but not endless either (issue 17:
  // one worker handed a run back 41 times).
  int max_handbacks = 20;
  // The run cache (docs/service.md, "Run reuse"): a run whose canonical spec is a succeeded
  // run's, and whose result carries `model_version`, is completed from that result when it is
  // inserted instead of being simulated again. false (furrow-server --no-run-reuse): every run
  // is simulated, for benchmarks and determinism checks; the keys are stored either way.
  bool reuse_runs = true;
  // The model version a stored result must carry to be reused; empty means this build's
  // (furrow::dem::model_version()). Workers of another build, or the service tests' synthetic
  // runner ("synthetic-test-double"), stamp their results with theirs.
  std::string model_version;
};

// One run of a loop study: the planner's request it answers (docs/service.md "Loop studies").
struct LoopRun {
  furrow::v1::RunSpec spec;
  std::uint64_t request_id = 0;
  std::string purpose;
  int batch = 0;
};

class Scheduler;

class Store {
 public:
  Store(const std::string& path, StoreOptions options);

  const StoreOptions& options() const { return options_; }

  // Studies. `runs` is the expansion of `spec`; all are written in one transaction.
  struct Submitted {
    std::string study_id;
    bool existing = false;
  };
  // `owner` is the submitting token's name ("" in open mode): recorded on the study, in the audit
  // table, and the scope of the idempotency key (two owners' equal keys are two studies).
  Submitted submit(const furrow::v1::StudySpec& spec, const std::vector<furrow::v1::RunSpec>& runs,
                   const std::string& idempotency_key, const std::string& owner);
  // A loop study: its first batch, with the planner's request ids and purposes.
  Submitted submit_loop(const furrow::v1::StudySpec& spec, const std::vector<LoopRun>& runs,
                        const std::string& idempotency_key, const std::string& stage,
                        const std::string& owner);
  // Loop studies still queued or running (for the restart replay).
  std::vector<std::string> active_loop_studies();
  std::optional<furrow::v1::Study> study(const std::string& study_id);
  // The studies `caller` may see (its own, or all), newest first.
  furrow::v1::ListStudiesResponse list(const furrow::v1::ListStudiesRequest& request,
                                       const Caller& caller);
  std::vector<furrow::v1::Run> runs(const std::string& study_id, bool with_spec = true);
  std::optional<furrow::v1::Run> run(const std::string& run_id);
  // Every leased run: which worker holds it, its study, and when its row last changed (a
  // progress report renews it).
  struct LeasedRun {
    std::string run_id, study_id, worker;
    std::int64_t updated_unix_ms = 0;
  };
  std::vector<LeasedRun> leased_runs();
  // Cancels every queued and leased run; returns how many. Leased runs learn it on their stream.
  // `actor` (the token's name) goes into the audit table.
  int cancel(const std::string& study_id, const std::string& actor);
  // The stored history of the run's succeeded attempt (else its latest), in step order.
  std::vector<furrow::v1::HistorySample> history(const std::string& run_id, std::int64_t* attempt);

  // Datasets.
  std::string add_dataset(furrow::v1::Dataset dataset, const std::string& owner);
  std::vector<furrow::v1::Dataset> datasets(const Caller& caller);
  std::optional<furrow::v1::Dataset> dataset(const std::string& dataset_id);

  // Snapshots (server/snapshot_store.cpp): stored for the lease's attempt by
  // Scheduler::put_snapshot; served for the run's succeeded attempt only.
  struct StoredSnapshot {
    std::string format, data;
    std::int64_t attempt = 0;
  };
  std::optional<StoredSnapshot> snapshot(const std::string& run_id);

 private:
  // The Scheduler works on db_ under mu_ and uses study_locked, runs_locked and insert_runs
  // (server/scheduler.h explains the design).
  friend class Scheduler;

  // With mu_ held, inside a transaction: one row of the audit table.
  void audit(const std::string& actor, const std::string& action, const std::string& object_id,
             const std::string& detail);
  // With mu_ held; opens its own transaction (submit and submit_loop).
  Submitted insert_study(const furrow::v1::StudySpec& spec,
                         const std::vector<furrow::v1::RunSpec>& runs,
                         const std::vector<LoopRun>* loop, const std::string& key,
                         const std::string& owner,
                         const std::string& stage);
  // All with mu_ held and inside a transaction. Returns how many of the runs were reused from
  // the store (inserted SUCCEEDED, server/run_cache.cpp) rather than queued.
  int insert_runs(const std::string& study_id, std::int64_t seq, int priority, int first_index,
                  const std::vector<furrow::v1::RunSpec>& runs, const std::vector<LoopRun>* loop);

  // The run cache (server/run_cache.cpp), with mu_ held and inside a transaction.
  // A succeeded run whose result `spec` may reuse (same key, same canonical spec, a summary of
  // options_.model_version): the run that was simulated, and the row to copy from.
  struct ReuseSource {
    std::string simulated_run_id;  // the run whose attempt produced the result
    std::string copy_run_id;       // the row found (the simulated run, or an earlier reuse of it)
    std::int64_t attempt = 0;      // copy_run_id's summary attempt (its history's)
  };
  std::optional<ReuseSource> reusable(const furrow::v1::RunSpec& spec, const std::string& key);
  // Copies the source's summary row and force history under `run_id` (attempt 0: a reused run
  // has no attempt of its own).
  void copy_result(const ReuseSource& from, const std::string& run_id);
  // At start: the key of every run stored before the run cache (schema version 5); with mu_ held.
  void backfill_run_keys();
  // With mu_ held.
  furrow::v1::Study study_locked(const std::string& study_id, bool* found);
  std::vector<furrow::v1::Run> runs_locked(const std::string& study_id, bool with_spec);

  StoreOptions options_;
  Scheduler* scheduler_ = nullptr;  // set by the Scheduler (guarded by mu_)
  std::mutex mu_;
  Db db_;
};

}  // namespace furrow::server
