#include "schema.h"

#include <string>

namespace furrow::server {
namespace {

// Enum columns hold the proto's numbers (RunState, StudyState); the views spell them out.
// Specs and summaries are stored whole as serialized protos (the source of truth) and the
// numbers dashboards need are copied into plain columns next to them.
constexpr const char* kV1 = R"sql(
CREATE TABLE studies (
  study_id TEXT PRIMARY KEY,
  seq INTEGER NOT NULL UNIQUE,
  name TEXT NOT NULL,
  kind TEXT NOT NULL,
  fidelity TEXT NOT NULL,
  seed INTEGER NOT NULL,
  priority INTEGER NOT NULL,
  state INTEGER NOT NULL,
  idempotency_key TEXT UNIQUE,
  spec BLOB NOT NULL,
  runs_total INTEGER NOT NULL,
  created_unix_ms INTEGER NOT NULL,
  finished_unix_ms INTEGER,
  analysis_json TEXT NOT NULL DEFAULT ''
);
CREATE TABLE runs (
  run_id TEXT PRIMARY KEY,
  study_id TEXT NOT NULL REFERENCES studies(study_id),
  idx INTEGER NOT NULL,
  label TEXT NOT NULL,
  tool TEXT NOT NULL,
  tool_kind TEXT NOT NULL,
  fidelity TEXT NOT NULL,
  seed INTEGER NOT NULL,
  gang_angle_deg REAL NOT NULL,
  tilt_angle_deg REAL NOT NULL,
  depth_m REAL NOT NULL,
  speed_m_s REAL NOT NULL,
  spec BLOB NOT NULL,
  priority INTEGER NOT NULL,
  queue_seq INTEGER NOT NULL,
  state INTEGER NOT NULL,
  attempts INTEGER NOT NULL DEFAULT 0,
  handbacks INTEGER NOT NULL DEFAULT 0,
  progress REAL NOT NULL DEFAULT 0,
  error TEXT NOT NULL DEFAULT '',
  worker TEXT NOT NULL DEFAULT '',
  updated_unix_ms INTEGER NOT NULL,
  UNIQUE (study_id, idx)
);
CREATE INDEX runs_queue ON runs(state, priority DESC, queue_seq);
CREATE TABLE attempts (
  run_id TEXT NOT NULL REFERENCES runs(run_id),
  attempt INTEGER NOT NULL,
  worker TEXT NOT NULL,
  started_unix_ms INTEGER NOT NULL,
  ended_unix_ms INTEGER,
  outcome TEXT NOT NULL DEFAULT 'running',
  error TEXT NOT NULL DEFAULT '',
  next_sequence INTEGER NOT NULL DEFAULT 0,
  PRIMARY KEY (run_id, attempt)
);
CREATE TABLE leases (
  lease_token TEXT PRIMARY KEY,
  run_id TEXT NOT NULL UNIQUE REFERENCES runs(run_id),
  attempt INTEGER NOT NULL,
  worker TEXT NOT NULL,
  deadline_unix_ms INTEGER NOT NULL
);
CREATE TABLE history_samples (
  run_id TEXT NOT NULL,
  attempt INTEGER NOT NULL,
  step INTEGER NOT NULL,
  time_s REAL NOT NULL,
  tool_travel_m REAL NOT NULL,
  draft_n REAL NOT NULL,
  vertical_n REAL NOT NULL,
  lateral_n REAL NOT NULL,
  torque_nm REAL NOT NULL,
  spin_rad_s REAL NOT NULL,
  PRIMARY KEY (run_id, attempt, step)
) WITHOUT ROWID;
CREATE TABLE summaries (
  run_id TEXT PRIMARY KEY REFERENCES runs(run_id),
  attempt INTEGER NOT NULL,
  summary BLOB NOT NULL,
  draft_n REAL, draft_n_se REAL,
  vertical_n REAL, vertical_n_se REAL,
  lateral_n REAL, lateral_n_se REAL,
  torque_nm REAL,
  throw_left_m REAL, throw_right_m REAL, throw_total_m REAL, throw_height_m REAL,
  disturbed_area_m2 REAL, peak_torque_nm REAL, residual_torque_nm REAL,
  particles INTEGER, steps INTEGER, timestep_s REAL,
  bed_seconds REAL, run_seconds REAL,
  model_version TEXT, fidelity TEXT, seed INTEGER, bed_hash TEXT,
  created_unix_ms INTEGER NOT NULL
);
CREATE TABLE datasets (
  dataset_id TEXT PRIMARY KEY,
  name TEXT NOT NULL,
  description TEXT NOT NULL,
  rows INTEGER NOT NULL,
  body BLOB NOT NULL,
  created_unix_ms INTEGER NOT NULL
);
CREATE TABLE reports (
  study_id TEXT NOT NULL REFERENCES studies(study_id),
  kind TEXT NOT NULL,
  body TEXT NOT NULL,
  created_unix_ms INTEGER NOT NULL,
  PRIMARY KEY (study_id, kind)
);

-- Read-only views for dashboards (docs/dashboards.md). Column names are part of the contract.
CREATE VIEW run_results AS
SELECT r.run_id, r.study_id, s.name AS study_name, s.kind AS study_kind, r.idx AS run_index,
       r.label, r.tool, r.tool_kind, r.gang_angle_deg, r.tilt_angle_deg, r.depth_m, r.speed_m_s,
       r.fidelity, r.seed,
       CASE r.state WHEN RUN_STATE_QUEUED THEN 'queued' WHEN RUN_STATE_LEASED THEN 'leased'
                    WHEN RUN_STATE_SUCCEEDED THEN 'succeeded' WHEN RUN_STATE_FAILED THEN 'failed'
                    WHEN RUN_STATE_CANCELLED THEN 'cancelled' ELSE 'unknown' END AS state,
       r.attempts, r.error,
       m.model_version, m.draft_n, m.draft_n_se, m.vertical_n, m.vertical_n_se,
       m.lateral_n, m.lateral_n_se, m.torque_nm, m.throw_left_m, m.throw_right_m,
       m.throw_total_m, m.throw_height_m, m.disturbed_area_m2, m.peak_torque_nm,
       m.residual_torque_nm, m.particles, m.steps, m.timestep_s, m.run_seconds, m.bed_hash,
       r.updated_unix_ms
FROM runs r JOIN studies s ON s.study_id = r.study_id
LEFT JOIN summaries m ON m.run_id = r.run_id;

CREATE VIEW study_overview AS
SELECT s.study_id, s.name, s.kind, s.fidelity, s.seed, s.priority,
       CASE s.state WHEN STUDY_STATE_QUEUED THEN 'queued' WHEN STUDY_STATE_RUNNING THEN 'running'
                    WHEN STUDY_STATE_SUCCEEDED THEN 'succeeded' WHEN STUDY_STATE_FAILED THEN 'failed'
                    WHEN STUDY_STATE_CANCELLED THEN 'cancelled' ELSE 'unknown' END AS state,
       s.runs_total,
       (SELECT COUNT(*) FROM runs r WHERE r.study_id = s.study_id AND r.state = RUN_STATE_SUCCEEDED) AS runs_succeeded,
       (SELECT COUNT(*) FROM runs r WHERE r.study_id = s.study_id AND r.state = RUN_STATE_FAILED) AS runs_failed,
       (SELECT COUNT(*) FROM runs r WHERE r.study_id = s.study_id AND r.state IN (RUN_STATE_QUEUED, RUN_STATE_LEASED)) AS runs_pending,
       (SELECT AVG(m.draft_n) FROM summaries m JOIN runs r ON r.run_id = m.run_id
         WHERE r.study_id = s.study_id) AS mean_draft_n,
       s.created_unix_ms, s.finished_unix_ms, s.analysis_json
FROM studies s;
)sql";

// Loop studies (docs/service.md "Loop studies"): each run remembers the loop planner's request
// it answers (id, purpose, batch) so a restarted server can rebuild the planner by replaying the
// stored results batch by batch; the study shows the planner's stage. Purely additive.
constexpr const char* kV2LoopState = R"sql(
ALTER TABLE runs ADD COLUMN loop_request_id INTEGER;
ALTER TABLE runs ADD COLUMN loop_purpose TEXT NOT NULL DEFAULT '';
ALTER TABLE runs ADD COLUMN loop_batch INTEGER;
ALTER TABLE studies ADD COLUMN loop_stage TEXT NOT NULL DEFAULT '';
CREATE INDEX runs_loop_batch ON runs(study_id, loop_batch);
)sql";

// Artefacts: one VTK snapshot per run attempt (MeasureSpec.snapshots), uploaded by the worker
// on its lease before Complete; StudyService.GetSnapshot serves the succeeded attempt's.
constexpr const char* kV3Artefacts = R"sql(
CREATE TABLE snapshots (
  run_id TEXT NOT NULL REFERENCES runs(run_id),
  attempt INTEGER NOT NULL,
  format TEXT NOT NULL,
  bytes INTEGER NOT NULL,
  data BLOB NOT NULL,
  created_unix_ms INTEGER NOT NULL,
  PRIMARY KEY (run_id, attempt)
);
)sql";

// Ownership and audit (docs/service.md, "Tokens, roles and ownership"): the token name that
// submitted each study and added each dataset ('' in open mode and for rows stored before this
// version: those are the admin's), and one audit row per change a person made.
constexpr const char* kV4Ownership = R"sql(
ALTER TABLE studies ADD COLUMN owner TEXT NOT NULL DEFAULT '';
ALTER TABLE datasets ADD COLUMN owner TEXT NOT NULL DEFAULT '';
CREATE INDEX studies_owner ON studies(owner, seq);
CREATE TABLE audit (
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  unix_ms INTEGER NOT NULL,
  actor TEXT NOT NULL,
  action TEXT NOT NULL,
  object_id TEXT NOT NULL,
  detail TEXT NOT NULL DEFAULT ''
);
DROP VIEW study_overview;
CREATE VIEW study_overview AS
SELECT s.study_id, s.name, s.kind, s.owner, s.fidelity, s.seed, s.priority,
       CASE s.state WHEN STUDY_STATE_QUEUED THEN 'queued' WHEN STUDY_STATE_RUNNING THEN 'running'
                    WHEN STUDY_STATE_SUCCEEDED THEN 'succeeded' WHEN STUDY_STATE_FAILED THEN 'failed'
                    WHEN STUDY_STATE_CANCELLED THEN 'cancelled' ELSE 'unknown' END AS state,
       s.runs_total,
       (SELECT COUNT(*) FROM runs r WHERE r.study_id = s.study_id AND r.state = RUN_STATE_SUCCEEDED) AS runs_succeeded,
       (SELECT COUNT(*) FROM runs r WHERE r.study_id = s.study_id AND r.state = RUN_STATE_FAILED) AS runs_failed,
       (SELECT COUNT(*) FROM runs r WHERE r.study_id = s.study_id AND r.state IN (RUN_STATE_QUEUED, RUN_STATE_LEASED)) AS runs_pending,
       (SELECT AVG(m.draft_n) FROM summaries m JOIN runs r ON r.run_id = m.run_id
         WHERE r.study_id = s.study_id) AS mean_draft_n,
       s.created_unix_ms, s.finished_unix_ms, s.analysis_json
FROM studies s;
)sql";

// The run cache (docs/service.md, "Run reuse"): each run's key (server/run_key.h: the digest of
// its canonical spec and the model version), indexed with the state for the lookup at insertion,
// and for a run completed from the store the run that was simulated. Rows stored before this
// version get their key from Store's start-up backfill (the key needs the spec's protobuf, which
// SQL cannot read). The run_results view gains reused_from as its last column.
constexpr const char* kV5RunCache = R"sql(
ALTER TABLE runs ADD COLUMN run_key TEXT;
ALTER TABLE runs ADD COLUMN reused_from TEXT;
CREATE INDEX runs_run_key ON runs(run_key, state);
DROP VIEW run_results;
CREATE VIEW run_results AS
SELECT r.run_id, r.study_id, s.name AS study_name, s.kind AS study_kind, r.idx AS run_index,
       r.label, r.tool, r.tool_kind, r.gang_angle_deg, r.tilt_angle_deg, r.depth_m, r.speed_m_s,
       r.fidelity, r.seed,
       CASE r.state WHEN RUN_STATE_QUEUED THEN 'queued' WHEN RUN_STATE_LEASED THEN 'leased'
                    WHEN RUN_STATE_SUCCEEDED THEN 'succeeded' WHEN RUN_STATE_FAILED THEN 'failed'
                    WHEN RUN_STATE_CANCELLED THEN 'cancelled' ELSE 'unknown' END AS state,
       r.attempts, r.error,
       m.model_version, m.draft_n, m.draft_n_se, m.vertical_n, m.vertical_n_se,
       m.lateral_n, m.lateral_n_se, m.torque_nm, m.throw_left_m, m.throw_right_m,
       m.throw_total_m, m.throw_height_m, m.disturbed_area_m2, m.peak_torque_nm,
       m.residual_torque_nm, m.particles, m.steps, m.timestep_s, m.run_seconds, m.bed_hash,
       r.updated_unix_ms, r.reused_from
FROM runs r JOIN studies s ON s.study_id = r.study_id
LEFT JOIN summaries m ON m.run_id = r.run_id;
)sql";

const char* const kMigrations[] = {kV1, kV2LoopState, kV3Artefacts, kV4Ownership, kV5RunCache};
static_assert(sizeof(kMigrations) / sizeof(kMigrations[0]) == kSchemaVersion,
              "one migration per schema version");

}  // namespace

void migrate(Db& db, int to_version) {
  db.exec("PRAGMA journal_mode=WAL");
  // FULL: a committed transaction survives power loss too, not only a killed process.
  db.exec("PRAGMA synchronous=FULL");
  db.exec("PRAGMA foreign_keys=ON");
  int version = 0;
  {
    Stmt s(db, "PRAGMA user_version");
    if (s.step()) version = static_cast<int>(s.i64(0));
  }
  if (version > kSchemaVersion) {
    throw DbError("database schema version " + std::to_string(version) +
                  " is newer than this server's " + std::to_string(kSchemaVersion));
  }
  if (to_version < 1 || to_version > kSchemaVersion) {
    throw DbError("no schema version " + std::to_string(to_version));
  }
  for (int v = version; v < to_version; ++v) {
    Transaction tx(db);
    db.exec(kMigrations[v]);
    db.exec("PRAGMA user_version=" + std::to_string(v + 1));
    tx.commit();
  }
}

}  // namespace furrow::server
