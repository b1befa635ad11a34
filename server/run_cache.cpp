// The content-addressed run cache (docs/service.md, "Run reuse"): a run inserted with the same
// physics as a succeeded run of the same model version is completed from that run's stored
// result, in the inserting transaction, so it is never leased. Store members, with the Store's
// mutex held and inside its transaction.
#include <spdlog/spdlog.h>

#include "run_key.h"
#include "store.h"

namespace furrow::server {

std::optional<Store::ReuseSource> Store::reusable(const furrow::v1::RunSpec& spec,
                                                  const std::string& key) {
  // The simulated run first (an earlier reuse of it holds the same bytes), then the oldest. A
  // few candidates at most: equal keys with unequal specs would be a hash collision.
  Stmt s(db_,
         "SELECT r.run_id, r.spec, COALESCE(r.reused_from, r.run_id), m.attempt "
         "FROM runs r JOIN summaries m ON m.run_id = r.run_id "
         "WHERE r.run_key = ? AND r.state = RUN_STATE_SUCCEEDED AND m.model_version = ? "
         "ORDER BY r.reused_from IS NOT NULL, r.queue_seq LIMIT 8");
  s.bind(1, key).bind(2, options_.model_version);
  std::string wanted;  // computed on the first candidate only: a mesh spec can be large
  while (s.step()) {
    if (wanted.empty()) wanted = canonical_run_bytes(spec);
    furrow::v1::RunSpec stored;
    if (!stored.ParseFromString(s.blob(1))) continue;
    // The hash narrowed the search; the canonical bytes decide.
    if (canonical_run_bytes(stored) != wanted) continue;
    return ReuseSource{s.text(2), s.text(0), s.i64(3)};
  }
  return std::nullopt;
}

void Store::copy_result(const ReuseSource& from, const std::string& run_id) {
  // The summary row as stored (blob, columns and created_unix_ms: when the result was made).
  Stmt m(db_,
         "INSERT INTO summaries (run_id, attempt, summary, draft_n, draft_n_se, vertical_n, "
         "vertical_n_se, lateral_n, lateral_n_se, torque_nm, throw_left_m, throw_right_m, "
         "throw_total_m, throw_height_m, disturbed_area_m2, peak_torque_nm, residual_torque_nm, "
         "particles, steps, timestep_s, bed_seconds, run_seconds, model_version, fidelity, seed, "
         "bed_hash, created_unix_ms) "
         "SELECT ?, 0, summary, draft_n, draft_n_se, vertical_n, vertical_n_se, lateral_n, "
         "lateral_n_se, torque_nm, throw_left_m, throw_right_m, throw_total_m, throw_height_m, "
         "disturbed_area_m2, peak_torque_nm, residual_torque_nm, particles, steps, timestep_s, "
         "bed_seconds, run_seconds, model_version, fidelity, seed, bed_hash, created_unix_ms "
         "FROM summaries WHERE run_id = ?");
  m.bind(1, run_id).bind(2, from.copy_run_id);
  m.run();
  if (db_.changes() != 1) {
    throw DbError("run cache: no summary row for " + from.copy_run_id + " to copy to " + run_id);
  }
  // The force history of the attempt that made the summary. Snapshots are not copied (they can
  // be megabytes): Store::snapshot serves the simulated run's through runs.reused_from.
  Stmt h(db_,
         "INSERT INTO history_samples (run_id, attempt, step, time_s, tool_travel_m, draft_n, "
         "vertical_n, lateral_n, torque_nm, spin_rad_s) "
         "SELECT ?, 0, step, time_s, tool_travel_m, draft_n, vertical_n, lateral_n, torque_nm, "
         "spin_rad_s FROM history_samples WHERE run_id = ? AND attempt = ?");
  h.bind(1, run_id).bind(2, from.copy_run_id).bind(3, from.attempt);
  h.run();
}

void Store::backfill_run_keys() {
  // A succeeded run is keyed by the model version that produced it (its summary's), any other by
  // the version that will run it: the key a run inserted now would have got.
  std::vector<std::pair<std::string, std::string>> keys;
  {
    Stmt s(db_,
           "SELECT r.run_id, r.spec, m.model_version FROM runs r "
           "LEFT JOIN summaries m ON m.run_id = r.run_id WHERE r.run_key IS NULL");
    while (s.step()) {
      furrow::v1::RunSpec spec;
      if (!spec.ParseFromString(s.blob(1))) continue;  // never reused: it keeps no key
      const std::string version = s.is_null(2) ? options_.model_version : s.text(2);
      keys.emplace_back(s.text(0), run_key(spec, version));
    }
  }
  if (keys.empty()) return;
  Transaction tx(db_);
  Stmt u(db_, "UPDATE runs SET run_key = ? WHERE run_id = ?");
  for (const auto& [run_id, key] : keys) {
    u.reset();
    u.bind(1, key).bind(2, run_id);
    u.run();
  }
  tx.commit();
  spdlog::info("run cache: keyed {} runs stored before it", keys.size());
}

}  // namespace furrow::server
