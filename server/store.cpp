#include "store.h"

#include <algorithm>
#include <chrono>
#include <random>

#include <spdlog/spdlog.h>

#include "analysis.h"
#include "furrow/dem/version.h"
#include "furrow/spec/expand.h"
#include "run_key.h"
#include "scheduler.h"
#include "schema.h"

namespace furrow::server {

using furrow::v1::Run;
using furrow::v1::Study;

std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string random_id(const char* prefix, int hex_digits) {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  static const char* kHex = "0123456789abcdef";
  std::string id = prefix;
  for (int i = 0; i < hex_digits; ++i) id += kHex[rng() & 15];
  return id;
}

Store::Store(const std::string& path, StoreOptions options)
    : options_(std::move(options)), db_(path) {
  if (options_.model_version.empty()) options_.model_version = furrow::dem::model_version();
  migrate(db_);
  std::lock_guard lock(mu_);
  backfill_run_keys();
}

Store::Submitted Store::submit(const furrow::v1::StudySpec& spec,
                               const std::vector<furrow::v1::RunSpec>& runs,
                               const std::string& key, const std::string& owner) {
  std::lock_guard lock(mu_);
  return insert_study(spec, runs, nullptr, key, owner, "");
}

void Store::audit(const std::string& actor, const std::string& action,
                  const std::string& object_id, const std::string& detail) {
  Stmt s(db_, "INSERT INTO audit (unix_ms, actor, action, object_id, detail) VALUES (?, ?, ?, ?, ?)");
  s.bind(1, now_ms()).bind(2, actor).bind(3, action).bind(4, object_id).bind(5, detail);
  s.run();
}

// One transaction: the idempotency lookup, the study row and its runs. `loop` (when given)
// replaces `runs` and tags every run with its loop request; `stage` is the loop planner's stage.
Store::Submitted Store::insert_study(const furrow::v1::StudySpec& spec,
                                     const std::vector<furrow::v1::RunSpec>& runs,
                                     const std::vector<LoopRun>* loop, const std::string& key,
                                     const std::string& owner, const std::string& stage) {
  Transaction tx(db_);
  // The key is the owner's: stored behind the owner's name and a unit separator (a token name
  // is one word of the token file), as is for the unnamed owner of open mode.
  const std::string scoped_key = owner.empty() || key.empty() ? key : owner + "\x1f" + key;
  if (!key.empty()) {
    Stmt s(db_, "SELECT study_id FROM studies WHERE idempotency_key = ?");
    s.bind(1, scoped_key);
    if (s.step()) return {s.text(0), true};
  }
  std::int64_t seq = 1;
  {
    Stmt s(db_, "SELECT COALESCE(MAX(seq), 0) + 1 FROM studies");
    if (s.step()) seq = s.i64(0);
  }
  const std::string study_id = random_id("st-", 12);
  const std::int64_t now = now_ms();
  const size_t run_count = loop ? loop->size() : runs.size();
  Stmt ins(db_,
           "INSERT INTO studies (study_id, seq, name, kind, fidelity, seed, priority, state, "
           "idempotency_key, spec, runs_total, created_unix_ms, loop_stage, owner) "
           "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  ins.bind(1, study_id).bind(2, seq).bind(3, spec.name());
  std::string kind = furrow::v1::StudyKind_Name(spec.kind());
  kind = kind.substr(std::string("STUDY_KIND_").size());
  for (auto& c : kind) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  ins.bind(4, kind).bind(5, furrow::spec::fidelity_name(spec.fidelity()));
  ins.bind(6, static_cast<std::int64_t>(spec.seed())).bind(7, spec.priority());
  ins.bind(8, furrow::v1::STUDY_STATE_QUEUED);
  if (key.empty()) {
    ins.bind_null(9);
  } else {
    ins.bind(9, scoped_key);
  }
  ins.bind_blob(10, spec.SerializeAsString()).bind(11, static_cast<int>(run_count)).bind(12, now);
  ins.bind(13, stage).bind(14, owner);
  ins.run();
  audit(owner, "submit", study_id, spec.name());
  insert_runs(study_id, seq, spec.priority(), 0, runs, loop);
  // A study with nothing to simulate (no runs, or every run reused from the store) is done at
  // once: the scheduler finishes it in this transaction (a loop study waits for its planner:
  // LoopOrchestrator::submit pokes it once registered).
  if (scheduler_) scheduler_->finish_study_if_done(study_id);
  tx.commit();
  return {study_id, false};
}

int Store::insert_runs(const std::string& study_id, std::int64_t seq, int priority,
                       int first_index, const std::vector<furrow::v1::RunSpec>& runs,
                       const std::vector<LoopRun>* loop) {
  const std::int64_t now = now_ms();
  Stmt r(db_,
         "INSERT INTO runs (run_id, study_id, idx, label, tool, tool_kind, fidelity, seed, "
         "gang_angle_deg, tilt_angle_deg, depth_m, speed_m_s, spec, priority, queue_seq, state, "
         "updated_unix_ms, loop_request_id, loop_purpose, loop_batch, run_key, reused_from, "
         "progress) "
         "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  const size_t n = loop ? loop->size() : runs.size();
  int reused = 0;
  for (size_t k = 0; k < n; ++k) {
    const auto& rs = loop ? (*loop)[k].spec : runs[k];
    const std::int64_t i = first_index + static_cast<std::int64_t>(k);
    const std::string run_id = study_id + "-r" + std::to_string(i);
    // The key is stored whether or not reuse is on, so a later server can reuse this result.
    const std::string key = run_key(rs, options_.model_version);
    const std::optional<ReuseSource> source =
        options_.reuse_runs ? reusable(rs, key) : std::nullopt;
    r.reset();
    r.bind(1, run_id).bind(2, study_id).bind(3, i);
    r.bind(4, rs.label()).bind(5, furrow::spec::tool_name(rs.tool()));
    r.bind(6, furrow::spec::tool_kind(rs.tool()));
    r.bind(7, furrow::spec::fidelity_name(rs.fidelity()));
    r.bind(8, static_cast<std::int64_t>(rs.seed()));
    r.bind(9, rs.point().gang_angle_deg()).bind(10, rs.point().tilt_angle_deg());
    r.bind(11, rs.point().depth_m()).bind(12, rs.point().speed_m_s());
    r.bind_blob(13, rs.SerializeAsString()).bind(14, priority);
    // FIFO within a priority: by study, then by index within the study.
    r.bind(15, seq * 100000 + i);
    r.bind(16, source ? furrow::v1::RUN_STATE_SUCCEEDED : furrow::v1::RUN_STATE_QUEUED);
    r.bind(17, now);
    if (loop) {
      r.bind(18, static_cast<std::int64_t>((*loop)[k].request_id)).bind(19, (*loop)[k].purpose);
      r.bind(20, (*loop)[k].batch);
    } else {
      r.bind_null(18).bind(19, "").bind_null(20);
    }
    r.bind(21, key);
    if (source) {
      r.bind(22, source->simulated_run_id).bind(23, 1.0);
    } else {
      r.bind_null(22).bind(23, 0.0);
    }
    r.run();
    // After the run's row: the summary and history rows reference it.
    if (source) {
      copy_result(*source, run_id);
      ++reused;
    }
  }
  if (reused > 0) {
    spdlog::info("study {}: {} of {} new runs reused from the store, not simulated", study_id,
                 reused, n);
  }
  return reused;
}

Store::Submitted Store::submit_loop(const furrow::v1::StudySpec& spec,
                                    const std::vector<LoopRun>& runs, const std::string& key,
                                    const std::string& stage, const std::string& owner) {
  std::lock_guard lock(mu_);
  return insert_study(spec, {}, &runs, key, owner, stage);
}

std::vector<std::string> Store::active_loop_studies() {
  std::lock_guard lock(mu_);
  Stmt s(db_, "SELECT study_id FROM studies WHERE kind = 'loop' AND state IN (STUDY_STATE_QUEUED, "
         "STUDY_STATE_RUNNING) ORDER BY seq");
  std::vector<std::string> ids;
  while (s.step()) ids.push_back(s.text(0));
  return ids;
}

Study Store::study_locked(const std::string& id, bool* found) {
  Study st;
  Stmt s(
      db_,
      "SELECT study_id, spec, state, created_unix_ms, runs_total, analysis_json, loop_stage, "
      "(SELECT COUNT(*) FROM runs r WHERE r.study_id = studies.study_id AND r.state IN (RUN_STATE_SUCCEEDED, "
      "RUN_STATE_FAILED, RUN_STATE_CANCELLED)), "
      "(SELECT COUNT(*) FROM runs r WHERE r.study_id = studies.study_id AND r.state = RUN_STATE_FAILED), owner, "
      "(SELECT COUNT(*) FROM runs r WHERE r.study_id = studies.study_id AND r.reused_from IS NOT NULL) "
      "FROM studies WHERE study_id = ?");
  s.bind(1, id);
  *found = s.step();
  if (!*found) return st;
  st.set_study_id(s.text(0));
  st.mutable_spec()->ParseFromString(s.blob(1));
  st.set_state(static_cast<furrow::v1::StudyState>(s.i64(2)));
  st.set_created_unix_ms(s.i64(3));
  st.set_runs_total(static_cast<int>(s.i64(4)));
  st.set_analysis_json(s.text(5));
  st.set_loop_stage(s.text(6));
  st.set_runs_done(static_cast<int>(s.i64(7)));
  st.set_runs_failed(static_cast<int>(s.i64(8)));
  st.set_owner(s.text(9));
  st.set_runs_reused(static_cast<int>(s.i64(10)));
  return st;
}

std::optional<Study> Store::study(const std::string& id) {
  std::lock_guard lock(mu_);
  bool found = false;
  Study st = study_locked(id, &found);
  if (!found) return std::nullopt;
  return st;
}

furrow::v1::ListStudiesResponse Store::list(const furrow::v1::ListStudiesRequest& q,
                                            const Caller& caller) {
  std::lock_guard lock(mu_);
  const int page = q.page_size() > 0 ? std::min(q.page_size(), 1000) : 50;
  // The page token is the seq of the last study returned; newest first.
  std::int64_t before = q.page_token().empty() ? INT64_MAX : std::stoll(q.page_token());
  Stmt s(db_,
         "SELECT study_id, seq FROM studies WHERE seq < ? AND (? = 0 OR state = ?) "
         "AND instr(name, ?) > 0 AND (? = 1 OR owner = ?) ORDER BY seq DESC LIMIT ?");
  s.bind(1, before).bind(2, q.state()).bind(3, q.state()).bind(4, q.name_contains());
  s.bind(5, caller.sees_all ? 1 : 0).bind(6, caller.name).bind(7, page + 1);
  std::vector<std::pair<std::string, std::int64_t>> ids;
  while (s.step()) ids.emplace_back(s.text(0), s.i64(1));
  furrow::v1::ListStudiesResponse out;
  for (size_t i = 0; i < ids.size() && static_cast<int>(i) < page; ++i) {
    bool found = false;
    Study st = study_locked(ids[i].first, &found);
    st.clear_analysis_json();  // GetStudy carries it; lists stay small
    *out.add_studies() = std::move(st);
  }
  if (static_cast<int>(ids.size()) > page) {
    out.set_next_page_token(std::to_string(ids[static_cast<size_t>(page - 1)].second));
  }
  return out;
}

namespace {
constexpr const char* kRunColumns =
    "SELECT r.run_id, r.study_id, r.idx, r.spec, r.state, r.attempts, r.progress, r.error, "
    "r.worker, m.summary, r.loop_request_id, r.loop_purpose, r.loop_batch, "
    "a.started_unix_ms, a.ended_unix_ms, r.reused_from "
    "FROM runs r LEFT JOIN summaries m ON m.run_id = r.run_id "
    // the latest attempt (attempts are numbered from 1 per run)
    "LEFT JOIN attempts a ON a.run_id = r.run_id AND a.attempt = "
    "(SELECT MAX(attempt) FROM attempts WHERE run_id = r.run_id) ";

Run run_from(const Stmt& s, bool with_spec) {
  Run r;
  r.set_run_id(s.text(0));
  r.set_study_id(s.text(1));
  r.set_index(static_cast<int>(s.i64(2)));
  if (with_spec) r.mutable_spec()->ParseFromString(s.blob(3));
  r.set_state(static_cast<furrow::v1::RunState>(s.i64(4)));
  r.set_attempts(static_cast<int>(s.i64(5)));
  r.set_progress(s.f64(6));
  r.set_error(s.text(7));
  r.set_worker(s.text(8));
  if (!s.is_null(9)) r.mutable_summary()->ParseFromString(s.blob(9));
  if (!s.is_null(10)) r.set_loop_request_id(static_cast<std::uint64_t>(s.i64(10)));
  r.set_loop_purpose(s.text(11));
  if (!s.is_null(12)) r.set_loop_batch(static_cast<int>(s.i64(12)));
  if (!s.is_null(13)) r.set_started_unix_ms(s.i64(13));
  if (!s.is_null(14)) r.set_finished_unix_ms(s.i64(14));
  if (!s.is_null(15)) r.set_reused_from(s.text(15));
  return r;
}
}  // namespace

std::vector<Run> Store::runs(const std::string& study_id, bool with_spec) {
  std::lock_guard lock(mu_);
  return runs_locked(study_id, with_spec);
}

std::vector<Run> Store::runs_locked(const std::string& study_id, bool with_spec) {
  Stmt s(db_, std::string(kRunColumns) + "WHERE r.study_id = ? ORDER BY r.idx");
  s.bind(1, study_id);
  std::vector<Run> out;
  while (s.step()) out.push_back(run_from(s, with_spec));
  return out;
}

std::optional<Run> Store::run(const std::string& run_id) {
  std::lock_guard lock(mu_);
  Stmt s(db_, std::string(kRunColumns) + "WHERE r.run_id = ?");
  s.bind(1, run_id);
  if (!s.step()) return std::nullopt;
  return run_from(s, true);
}

std::vector<Store::LeasedRun> Store::leased_runs() {
  std::lock_guard lock(mu_);
  Stmt s(db_,
         "SELECT run_id, study_id, worker, updated_unix_ms FROM runs WHERE state = RUN_STATE_LEASED "
         "ORDER BY worker, run_id");
  std::vector<LeasedRun> out;
  while (s.step()) out.push_back({s.text(0), s.text(1), s.text(2), s.i64(3)});
  return out;
}

int Store::cancel(const std::string& study_id, const std::string& actor) {
  std::lock_guard lock(mu_);
  Transaction tx(db_);
  Stmt s(db_,
         "UPDATE runs SET state = RUN_STATE_CANCELLED, error = 'cancelled by the user', "
         "updated_unix_ms = ? WHERE study_id = ? AND state IN (RUN_STATE_QUEUED, RUN_STATE_LEASED)");
  s.bind(1, now_ms()).bind(2, study_id);
  s.run();
  const int n = static_cast<int>(db_.changes());
  // Leases of cancelled runs stay until the worker's next report, which is then told to stop.
  Stmt st(
      db_,
      "UPDATE studies SET state = STUDY_STATE_CANCELLED, finished_unix_ms = ? WHERE study_id = ? AND "
      "state IN (STUDY_STATE_QUEUED, STUDY_STATE_RUNNING)");
  st.bind(1, now_ms()).bind(2, study_id);
  st.run();
  audit(actor, "cancel", study_id, std::to_string(n) + " runs cancelled");
  tx.commit();
  return n;
}

std::vector<furrow::v1::HistorySample> Store::history(const std::string& run_id,
                                                      std::int64_t* attempt) {
  std::lock_guard lock(mu_);
  // The summary's attempt when the run succeeded (a run reused from the store has no attempts:
  // its copied history is stored as attempt 0), else the latest attempt's partial history.
  std::int64_t a = -1;
  {
    Stmt m(db_, "SELECT attempt FROM summaries WHERE run_id = ?");
    m.bind(1, run_id);
    if (m.step()) a = m.i64(0);
  }
  if (a < 0) {
    Stmt s(db_,
           "SELECT attempt FROM attempts WHERE run_id = ? "
           "ORDER BY (outcome = 'succeeded') DESC, attempt DESC LIMIT 1");
    s.bind(1, run_id);
    if (s.step()) a = s.i64(0);
  }
  *attempt = a;
  std::vector<furrow::v1::HistorySample> out;
  Stmt s(db_,
         "SELECT step, time_s, tool_travel_m, draft_n, vertical_n, lateral_n, torque_nm, "
         "spin_rad_s FROM history_samples WHERE run_id = ? AND attempt = ? ORDER BY step");
  s.bind(1, run_id).bind(2, a);
  while (s.step()) {
    auto& h = out.emplace_back();
    h.set_step(s.i64(0));
    h.set_time_s(s.f64(1));
    h.set_tool_travel_m(s.f64(2));
    h.set_draft_n(s.f64(3));
    h.set_vertical_n(s.f64(4));
    h.set_lateral_n(s.f64(5));
    h.set_torque_nm(s.f64(6));
    h.set_spin_rad_s(s.f64(7));
  }
  return out;
}

std::string Store::add_dataset(furrow::v1::Dataset d, const std::string& owner) {
  std::lock_guard lock(mu_);
  Transaction tx(db_);
  d.set_dataset_id(random_id("ds-", 12));
  d.set_created_unix_ms(now_ms());
  d.set_owner(owner);
  Stmt s(db_,
         "INSERT INTO datasets (dataset_id, name, description, rows, body, created_unix_ms, "
         "owner) VALUES (?, ?, ?, ?, ?, ?, ?)");
  s.bind(1, d.dataset_id()).bind(2, d.name()).bind(3, d.description()).bind(4, d.rows_size());
  s.bind_blob(5, d.SerializeAsString()).bind(6, d.created_unix_ms()).bind(7, owner);
  s.run();
  audit(owner, "add_dataset", d.dataset_id(), d.name());
  tx.commit();
  return d.dataset_id();
}

std::vector<furrow::v1::Dataset> Store::datasets(const Caller& caller) {
  std::lock_guard lock(mu_);
  Stmt s(db_, "SELECT body FROM datasets WHERE ? = 1 OR owner = ? ORDER BY created_unix_ms");
  s.bind(1, caller.sees_all ? 1 : 0).bind(2, caller.name);
  std::vector<furrow::v1::Dataset> out;
  while (s.step()) {
    auto& d = out.emplace_back();
    d.ParseFromString(s.blob(0));
    d.clear_rows();
  }
  return out;
}

std::optional<furrow::v1::Dataset> Store::dataset(const std::string& id) {
  std::lock_guard lock(mu_);
  Stmt s(db_, "SELECT body FROM datasets WHERE dataset_id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  furrow::v1::Dataset d;
  d.ParseFromString(s.blob(0));
  return d;
}

}  // namespace furrow::server
