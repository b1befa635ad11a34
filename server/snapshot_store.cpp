// VTK snapshots of run attempts (schema migration kV3Artefacts): stored on a lease by the
// Scheduler, served by the Store (a reused run's through the run it was reused from).
#include "scheduler.h"
#include "store.h"

namespace furrow::server {

LeaseStatus Scheduler::put_snapshot(const std::string& token, const std::string& format,
                                    const std::string& data) {
  std::lock_guard lock(mu_);
  Transaction tx(db_);
  LeaseStatus st = lookup(token);
  if (st.code == LeaseStatus::kOk) {
    Stmt s(db_,
           "INSERT OR REPLACE INTO snapshots (run_id, attempt, format, bytes, data, "
           "created_unix_ms) VALUES (?, ?, ?, ?, ?, ?)");
    s.bind(1, st.run_id)
        .bind(2, st.attempt)
        .bind(3, format)
        .bind(4, static_cast<std::int64_t>(data.size()))
        .bind_blob(5, data)
        .bind(6, now_ms());
    s.run();
  }
  tx.commit();  // lookup may have reaped an expired lease: keep that too
  return st;
}

std::optional<Store::StoredSnapshot> Store::snapshot(const std::string& run_id) {
  std::lock_guard lock(mu_);
  // A run reused from the store (docs/service.md, "Run reuse") has no attempt of its own: its
  // snapshot is the simulated run's, served through runs.reused_from rather than copied.
  Stmt s(db_,
         "SELECT s.format, s.data, s.attempt FROM snapshots s JOIN attempts a "
         "ON a.run_id = s.run_id AND a.attempt = s.attempt "
         "WHERE s.run_id = COALESCE((SELECT reused_from FROM runs WHERE run_id = ?), ?) "
         "AND a.outcome = 'succeeded'");
  s.bind(1, run_id).bind(2, run_id);
  if (!s.step()) return std::nullopt;
  return StoredSnapshot{s.text(0), s.blob(1), s.i64(2)};
}

}  // namespace furrow::server
