// The scheduler (server/scheduler.h): leases, heartbeats, completions, failures, expiry and the
// advancement of studies, on the Store's database under the Store's lock. Every public call is
// one transaction, as it was when this code was part of the Store.
#include "scheduler.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "analysis.h"
#include "run_key.h"

namespace furrow::server {

using furrow::v1::Run;
using furrow::v1::Study;

Scheduler::Scheduler(Store& store)
    : store_(store), options_(store.options_), mu_(store.mu_), db_(store.db_) {
  std::lock_guard lock(mu_);
  store_.scheduler_ = this;
}

Scheduler::~Scheduler() {
  std::lock_guard lock(mu_);
  store_.scheduler_ = nullptr;
}

void Scheduler::set_loop_hook(LoopHook hook) {
  std::lock_guard lock(mu_);
  loop_hook_ = std::move(hook);
}

void Scheduler::fail_loop_study(const std::string& study_id, const std::string& section_json) {
  std::lock_guard lock(mu_);
  Transaction tx(db_);
  end_loop(study_id, true, section_json, "");
  tx.commit();
}

bool Scheduler::poke(const std::string& study_id) {
  std::lock_guard lock(mu_);
  Transaction tx(db_);
  const bool finished = finish_study_if_done(study_id);
  tx.commit();
  return finished;
}

std::optional<LeaseGrant> Scheduler::lease(const std::string& worker,
                                           const std::vector<std::string>& caps) {
  std::lock_guard lock(mu_);
  Transaction tx(db_);
  // Capabilities filter by tool kind (WorkerService.Lease refuses an empty list; the store's own
  // callers may pass none for "anything").
  std::string sql = "SELECT run_id, study_id, spec, attempts FROM runs WHERE state = RUN_STATE_QUEUED";
  if (!caps.empty()) {
    sql += " AND tool_kind IN (";
    for (size_t i = 0; i < caps.size(); ++i) sql += i ? ",?" : "?";
    sql += ")";
  }
  sql += " ORDER BY priority DESC, queue_seq ASC LIMIT 1";
  Stmt s(db_, sql);
  for (size_t i = 0; i < caps.size(); ++i) s.bind(static_cast<int>(i + 1), caps[i]);
  if (!s.step()) return std::nullopt;
  LeaseGrant g;
  g.run_id = s.text(0);
  g.study_id = s.text(1);
  g.spec.ParseFromString(s.blob(2));
  g.attempt = s.i64(3) + 1;
  g.token = random_id("ls-", 32);
  const std::int64_t now = now_ms();
  g.deadline_ms = now + options_.lease_ms;
  Stmt u(db_,
         "UPDATE runs SET state = RUN_STATE_LEASED, attempts = ?, worker = ?, progress = 0, error = '', "
         "updated_unix_ms = ? WHERE run_id = ?");
  u.bind(1, g.attempt).bind(2, worker).bind(3, now).bind(4, g.run_id);
  u.run();
  Stmt a(db_,
         "INSERT INTO attempts (run_id, attempt, worker, started_unix_ms) VALUES (?, ?, ?, ?)");
  a.bind(1, g.run_id).bind(2, g.attempt).bind(3, worker).bind(4, now);
  a.run();
  Stmt l(db_,
         "INSERT INTO leases (lease_token, run_id, attempt, worker, deadline_unix_ms) "
         "VALUES (?, ?, ?, ?, ?)");
  l.bind(1, g.token).bind(2, g.run_id).bind(3, g.attempt).bind(4, worker).bind(5, g.deadline_ms);
  l.run();
  touch_study_running(g.study_id);
  tx.commit();
  return g;
}

void Scheduler::touch_study_running(const std::string& study_id) {
  Stmt s(db_, "UPDATE studies SET state = STUDY_STATE_RUNNING WHERE study_id = ? AND "
              "state = STUDY_STATE_QUEUED");
  s.bind(1, study_id);
  s.run();
}

void Scheduler::delete_lease(const std::string& token) {
  Stmt d(db_, "DELETE FROM leases WHERE lease_token = ?");
  d.bind(1, token);
  d.run();
}

LeaseStatus Scheduler::lookup(const std::string& token) {
  LeaseStatus st;
  Stmt s(db_,
         "SELECT l.run_id, l.attempt, l.deadline_unix_ms, r.state, r.study_id, a.next_sequence "
         "FROM leases l JOIN runs r ON r.run_id = l.run_id "
         "JOIN attempts a ON a.run_id = l.run_id AND a.attempt = l.attempt "
         "WHERE l.lease_token = ?");
  s.bind(1, token);
  if (!s.step()) {
    st.code = LeaseStatus::kStale;
    st.message = "stale lease: the lease is unknown, expired or finished";
    return st;
  }
  st.run_id = s.text(0);
  st.attempt = s.i64(1);
  st.deadline_ms = s.i64(2);
  st.study_id = s.text(4);
  st.next_sequence = s.i64(5);
  if (s.i64(3) == furrow::v1::RUN_STATE_CANCELLED) {
    st.code = LeaseStatus::kCancelled;
    st.message = "the run was cancelled";
    return st;
  }
  if (st.deadline_ms < now_ms()) {
    // Expired but not yet reaped: reap it now so the answer is the same as after reaping.
    expire_one(st.run_id, st.attempt, "lease expired (no heartbeat before the deadline)");
    st.code = LeaseStatus::kStale;
    st.message = "stale lease: the lease expired";
  }
  return st;
}

LeaseStatus Scheduler::check(const std::string& token) {
  std::lock_guard lock(mu_);
  Transaction tx(db_);
  LeaseStatus st = lookup(token);
  if (st.code == LeaseStatus::kCancelled) {
    delete_lease(token);
  }
  tx.commit();
  return st;
}

LeaseStatus Scheduler::renew(const std::string& token, std::optional<double> progress) {
  std::lock_guard lock(mu_);
  Transaction tx(db_);
  LeaseStatus st = lookup(token);
  if (st.code == LeaseStatus::kOk) {
    st.deadline_ms = now_ms() + options_.lease_ms;
    Stmt u(db_, "UPDATE leases SET deadline_unix_ms = ? WHERE lease_token = ?");
    u.bind(1, st.deadline_ms).bind(2, token);
    u.run();
    if (progress) {
      Stmt p(db_, "UPDATE runs SET progress = ?, updated_unix_ms = ? WHERE run_id = ?");
      p.bind(1, std::clamp(*progress, 0.0, 1.0)).bind(2, now_ms()).bind(3, st.run_id);
      p.run();
    }
  } else if (st.code == LeaseStatus::kCancelled) {
    delete_lease(token);
  }
  tx.commit();
  return st;
}

LeaseStatus Scheduler::add_chunk(const std::string& token, const furrow::v1::HistoryChunk& chunk) {
  std::lock_guard lock(mu_);
  Transaction tx(db_);
  LeaseStatus st = lookup(token);
  if (st.code != LeaseStatus::kOk) {
    tx.commit();
    return st;
  }
  if ((!chunk.run_id().empty() && chunk.run_id() != st.run_id) ||
      (chunk.attempt() != 0 && chunk.attempt() != st.attempt)) {
    st.code = LeaseStatus::kBadChunk;
    st.message = "chunk names run " + chunk.run_id() + " attempt " +
                 std::to_string(chunk.attempt()) + ", but the lease is for " + st.run_id +
                 " attempt " + std::to_string(st.attempt);
    return st;
  }
  if (chunk.sequence() < st.next_sequence) {
    return st;  // a resend after a reconnect: already stored, nothing to do
  }
  if (chunk.sequence() > st.next_sequence) {
    st.code = LeaseStatus::kBadChunk;
    st.message = "history chunk " + std::to_string(chunk.sequence()) + " arrived, expected " +
                 std::to_string(st.next_sequence) + " (gap)";
    return st;
  }
  Stmt ins(db_,
           "INSERT INTO history_samples (run_id, attempt, step, time_s, tool_travel_m, draft_n, "
           "vertical_n, lateral_n, torque_nm, spin_rad_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  for (const auto& h : chunk.samples()) {
    ins.reset();
    ins.bind(1, st.run_id).bind(2, st.attempt).bind(3, h.step()).bind(4, h.time_s());
    ins.bind(5, h.tool_travel_m()).bind(6, h.draft_n()).bind(7, h.vertical_n());
    ins.bind(8, h.lateral_n()).bind(9, h.torque_nm()).bind(10, h.spin_rad_s());
    ins.run();
  }
  st.next_sequence = chunk.sequence() + 1;
  st.deadline_ms = now_ms() + options_.lease_ms;  // a chunk is a sign of life too
  Stmt u(db_, "UPDATE attempts SET next_sequence = ? WHERE run_id = ? AND attempt = ?");
  u.bind(1, st.next_sequence).bind(2, st.run_id).bind(3, st.attempt);
  u.run();
  Stmt l(db_, "UPDATE leases SET deadline_unix_ms = ? WHERE lease_token = ?");
  l.bind(1, st.deadline_ms).bind(2, token);
  l.run();
  tx.commit();
  return st;
}

// A worker's summary must be what its streamed history gives. Every mean the runners report
// (draft, vertical and lateral force, torque) is the plain mean of the attempt's history samples
// in the steady window the summary names (window_first_step .. window_last_step): the server
// recomputes each from the stored samples, in step order, and refuses a completion whose mean
// differs by more than rounding, one that sent no history, or one with a non-zero mean and no
// window. A zero mean is not checked: it is what a runner reports for a quantity it does not
// measure (the vane's draft). Empty when the summary is consistent.
std::string Scheduler::summary_contradicts_history(const std::string& run_id, std::int64_t attempt,
                                                   const furrow::v1::RunSummary& m) {
  Stmt count(db_, "SELECT COUNT(*) FROM history_samples WHERE run_id = ? AND attempt = ?");
  count.bind(1, run_id).bind(2, attempt);
  if (!count.step() || count.i64(0) == 0) return "it sent no history samples";
  const std::pair<const char*, double> means[] = {{"draft_n", m.draft_n().mean()},
                                                  {"vertical_n", m.vertical_n().mean()},
                                                  {"lateral_n", m.lateral_n().mean()},
                                                  {"torque_nm", m.torque_nm().mean()}};
  bool any = false;
  for (const auto& [name, mean] : means) {
    if (!std::isfinite(mean)) return std::string("summary ") + name + " mean is not finite";
    any = any || mean != 0;
  }
  if (!any) return "";
  const std::int64_t first = m.window_first_step(), last = m.window_last_step();
  if (last < first || (first == 0 && last == 0)) {
    return "the summary does not name the steady window its means are over "
           "(window_first_step .. window_last_step)";
  }
  Stmt q(db_,
         "SELECT draft_n, vertical_n, lateral_n, torque_nm FROM history_samples WHERE run_id = ? "
         "AND attempt = ? AND step BETWEEN ? AND ? ORDER BY step");
  q.bind(1, run_id).bind(2, attempt).bind(3, first).bind(4, last);
  double sum[4] = {0, 0, 0, 0}, scale[4] = {1, 1, 1, 1};
  std::int64_t n = 0;
  while (q.step()) {
    ++n;
    for (int k = 0; k < 4; ++k) {
      sum[k] += q.f64(k);
      scale[k] = std::max(scale[k], std::abs(q.f64(k)));
    }
  }
  if (n == 0) {
    return "no history samples in the summary's steady window, steps " + std::to_string(first) +
           " .. " + std::to_string(last);
  }
  for (int k = 0; k < 4; ++k) {
    const auto [name, mean] = means[k];
    const double recomputed = sum[k] / static_cast<double>(n);
    if (mean != 0 && std::abs(mean - recomputed) > 1e-9 * scale[k]) {  // rounding of a mean
      std::ostringstream os;
      os.precision(10);
      os << "summary " << name << " mean " << mean << " is not the mean of the " << n
         << " history samples in its steady window (steps " << first << " .. " << last
         << "): " << recomputed;
      return os.str();
    }
  }
  return "";
}

// A succeeded run's key names the model version that produced it (its summary's), which is the
// one a later run must be simulated by to reuse it: the version expected at insertion
// (StoreOptions::model_version) may not be the worker's (docs/service.md, "Run reuse").
std::string Scheduler::result_key(const std::string& run_id, const std::string& model_version) {
  Stmt s(db_, "SELECT spec FROM runs WHERE run_id = ?");
  s.bind(1, run_id);
  furrow::v1::RunSpec spec;
  if (!s.step() || !spec.ParseFromString(s.blob(0))) {
    throw DbError("run " + run_id + ": its stored spec cannot be read");
  }
  return run_key(spec, model_version);
}

std::vector<std::string> Scheduler::complete_queued_twins(const std::string& run_id,
                                                          const std::string& study_id,
                                                          const std::string& key,
                                                          const std::string& model_version,
                                                          std::int64_t attempt) {
  if (!options_.reuse_runs || model_version != options_.model_version) return {};
  std::vector<std::pair<std::string, std::string>> twins;  // run, study
  {
    Stmt src(db_, "SELECT spec FROM runs WHERE run_id = ?");
    src.bind(1, run_id);
    furrow::v1::RunSpec spec;
    if (!src.step() || !spec.ParseFromString(src.blob(0))) return {};
    const std::string wanted = canonical_run_bytes(spec);
    Stmt s(db_, "SELECT run_id, study_id, spec FROM runs WHERE run_key = ? AND "
                "state = RUN_STATE_QUEUED ORDER BY queue_seq");
    s.bind(1, key);
    while (s.step()) {
      furrow::v1::RunSpec other;
      // The hash narrowed the search; the canonical bytes decide.
      if (other.ParseFromString(s.blob(2)) && canonical_run_bytes(other) == wanted)
        twins.emplace_back(s.text(0), s.text(1));
    }
  }
  if (twins.empty()) return {};
  const Store::ReuseSource source{run_id, run_id, attempt};
  std::vector<std::string> ids;
  for (const auto& [twin, study] : twins) {
    // A twin requeued after a lost lease may hold an earlier attempt's partial history.
    Stmt d(db_, "DELETE FROM history_samples WHERE run_id = ?");
    d.bind(1, twin);
    d.run();
    Stmt u(db_,
           "UPDATE runs SET state = RUN_STATE_SUCCEEDED, progress = 1, error = '', worker = '', "
           "reused_from = ?, updated_unix_ms = ? WHERE run_id = ?");
    u.bind(1, run_id).bind(2, now_ms()).bind(3, twin);
    u.run();
    store_.copy_result(source, twin);
    ids.push_back(twin);
  }
  spdlog::info("run {}: {} queued runs of the same physics completed from its result", run_id,
               ids.size());
  // Their studies may be done now (or, for a loop, their batch); the caller finishes run_id's.
  std::set<std::string> studies;
  for (const auto& [twin, study] : twins)
    if (study != study_id) studies.insert(study);
  for (const auto& study : studies) finish_study_if_done(study);
  return ids;
}

LeaseStatus Scheduler::complete(const std::string& token, const furrow::v1::RunSummary& m,
                                std::int64_t chunks) {
  std::lock_guard lock(mu_);
  Transaction tx(db_);
  LeaseStatus st = lookup(token);
  if (st.code != LeaseStatus::kOk) {
    if (st.code == LeaseStatus::kCancelled) {
      delete_lease(token);
    }
    tx.commit();
    return st;
  }
  if (chunks != st.next_sequence) {
    st.code = LeaseStatus::kBadChunk;
    st.message = "completion says " + std::to_string(chunks) + " history chunks, the server has " +
                 std::to_string(st.next_sequence);
    return st;
  }
  if (const std::string why = summary_contradicts_history(st.run_id, st.attempt, m); !why.empty()) {
    st.code = LeaseStatus::kBadSummary;
    st.message = "completion of " + st.run_id + " attempt " + std::to_string(st.attempt) +
                 " refused: " + why;
    return st;
  }
  const std::int64_t now = now_ms();
  // Only the succeeded attempt's history is kept: earlier attempts' partial histories go.
  Stmt del(db_, "DELETE FROM history_samples WHERE run_id = ? AND attempt <> ?");
  del.bind(1, st.run_id).bind(2, st.attempt);
  del.run();
  Stmt ins(db_,
           "INSERT OR REPLACE INTO summaries (run_id, attempt, summary, draft_n, draft_n_se, "
           "vertical_n, vertical_n_se, lateral_n, lateral_n_se, torque_nm, throw_left_m, "
           "throw_right_m, throw_total_m, throw_height_m, disturbed_area_m2, peak_torque_nm, "
           "residual_torque_nm, particles, steps, timestep_s, bed_seconds, run_seconds, "
           "model_version, fidelity, seed, bed_hash, created_unix_ms) VALUES "
           "(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  ins.bind(1, st.run_id).bind(2, st.attempt).bind_blob(3, m.SerializeAsString());
  ins.bind(4, m.draft_n().mean()).bind(5, m.draft_n().standard_error());
  ins.bind(6, m.vertical_n().mean()).bind(7, m.vertical_n().standard_error());
  ins.bind(8, m.lateral_n().mean()).bind(9, m.lateral_n().standard_error());
  ins.bind(10, m.torque_nm().mean()).bind(11, m.throw_left_m()).bind(12, m.throw_right_m());
  ins.bind(13, m.throw_total_m()).bind(14, m.throw_height_m()).bind(15, m.disturbed_area_m2());
  ins.bind(16, m.peak_torque_nm()).bind(17, m.residual_torque_nm()).bind(18, m.particles());
  ins.bind(19, m.steps()).bind(20, m.timestep_s()).bind(21, m.bed_seconds());
  ins.bind(22, m.run_seconds()).bind(23, m.model_version()).bind(24, m.fidelity());
  ins.bind(25, static_cast<std::int64_t>(m.seed())).bind(26, m.bed_hash()).bind(27, now);
  ins.run();
  const std::string key = result_key(st.run_id, m.model_version());
  Stmt r(db_,
         "UPDATE runs SET state = RUN_STATE_SUCCEEDED, progress = 1, error = '', updated_unix_ms = ?, "
         "run_key = ? WHERE run_id = ?");
  r.bind(1, now).bind(2, key).bind(3, st.run_id);
  r.run();
  Stmt a(db_,
         "UPDATE attempts SET outcome = 'succeeded', ended_unix_ms = ? WHERE run_id = ? AND "
         "attempt = ?");
  a.bind(1, now).bind(2, st.run_id).bind(3, st.attempt);
  a.run();
  delete_lease(token);
  st.twins_completed =
      complete_queued_twins(st.run_id, st.study_id, key, m.model_version(), st.attempt);
  st.study_finished = finish_study_if_done(st.study_id);
  tx.commit();
  return st;
}

LeaseStatus Scheduler::fail(const std::string& token, const std::string& error, bool retryable) {
  std::lock_guard lock(mu_);
  Transaction tx(db_);
  LeaseStatus st = lookup(token);
  if (st.code != LeaseStatus::kOk) {
    if (st.code == LeaseStatus::kCancelled) {
      delete_lease(token);
    }
    tx.commit();
    return st;
  }
  Stmt a(db_,
         "UPDATE attempts SET outcome = ?, error = ?, ended_unix_ms = ? WHERE run_id = ? AND "
         "attempt = ?");
  a.bind(1, retryable ? "handed back" : "failed").bind(2, error).bind(3, now_ms());
  a.bind(4, st.run_id).bind(5, st.attempt);
  a.run();
  delete_lease(token);
  if (retryable) {
    requeue_or_fail(st.run_id, error, true);
  } else {
    Stmt r(db_, "UPDATE runs SET state = RUN_STATE_FAILED, error = ?, updated_unix_ms = ? WHERE "
                "run_id = ?");
    r.bind(1, error).bind(2, now_ms()).bind(3, st.run_id);
    r.run();
  }
  st.study_finished = finish_study_if_done(st.study_id);
  tx.commit();
  return st;
}

void Scheduler::requeue_or_fail(const std::string& run_id, const std::string& reason,
                                bool handback) {
  // A hand-back (SIGTERM) is the worker being polite, not the run being bad: it does not count
  // towards max_attempts. Lost leases do.
  if (handback) {
    Stmt h(db_, "UPDATE runs SET handbacks = handbacks + 1 WHERE run_id = ?");
    h.bind(1, run_id);
    h.run();
  }
  Stmt s(db_, "SELECT attempts - handbacks, handbacks FROM runs WHERE run_id = ?");
  s.bind(1, run_id);
  const bool found = s.step();
  const std::int64_t lost = found ? s.i64(0) : 0, handbacks = found ? s.i64(1) : 0;
  const bool too_many_lost = lost >= options_.max_attempts;
  const bool too_many_handbacks = handbacks >= options_.max_handbacks;
  if (too_many_lost || too_many_handbacks) {
    Stmt r(db_, "UPDATE runs SET state = RUN_STATE_FAILED, error = ?, updated_unix_ms = ? WHERE "
                "run_id = ?");
    r.bind(1, reason + "; gave up after " +
                  (too_many_lost ? std::to_string(lost) + " lost attempts"
                                 : std::to_string(handbacks) +
                                       " hand-backs (the server's --max-handbacks)"));
    r.bind(2, now_ms()).bind(3, run_id);
    r.run();
  } else {
    Stmt r(db_,
           "UPDATE runs SET state = RUN_STATE_QUEUED, progress = 0, worker = '', error = ?, updated_unix_ms = ? "
           "WHERE run_id = ?");
    r.bind(1, "requeued: " + reason).bind(2, now_ms()).bind(3, run_id);
    r.run();
  }
}

void Scheduler::expire_one(const std::string& run_id, std::int64_t attempt,
                           const std::string& reason) {
  Stmt d(db_, "DELETE FROM leases WHERE run_id = ? AND attempt = ?");
  d.bind(1, run_id).bind(2, attempt);
  d.run();
  Stmt a(db_,
         "UPDATE attempts SET outcome = 'lease expired', error = ?, ended_unix_ms = ? "
         "WHERE run_id = ? AND attempt = ?");
  a.bind(1, reason).bind(2, now_ms()).bind(3, run_id).bind(4, attempt);
  a.run();
  Stmt r(db_, "SELECT state, study_id FROM runs WHERE run_id = ?");
  r.bind(1, run_id);
  if (r.step() && r.i64(0) == furrow::v1::RUN_STATE_LEASED) {
    const std::string study_id = r.text(1);
    requeue_or_fail(run_id, reason, false);
    finish_study_if_done(study_id);
  }
}

std::vector<std::string> Scheduler::expire_leases() {
  std::lock_guard lock(mu_);
  Transaction tx(db_);
  std::vector<std::pair<std::string, std::int64_t>> expired;
  {
    Stmt s(db_, "SELECT run_id, attempt FROM leases WHERE deadline_unix_ms < ?");
    s.bind(1, now_ms());
    while (s.step()) expired.emplace_back(s.text(0), s.i64(1));
  }
  std::vector<std::string> ids;
  for (const auto& [run_id, attempt] : expired) {
    expire_one(run_id, attempt, "lease expired (no heartbeat before the deadline)");
    ids.push_back(run_id);
  }
  tx.commit();
  return ids;
}

void Scheduler::grace_leases() {
  std::lock_guard lock(mu_);
  Transaction tx(db_);
  Stmt s(db_, "UPDATE leases SET deadline_unix_ms = MAX(deadline_unix_ms, ?)");
  s.bind(1, now_ms() + options_.lease_ms);
  s.run();
  tx.commit();
}

bool Scheduler::finish_study_if_done(const std::string& study_id) {
  if (loop_hook_) {
    Stmt k(db_, "SELECT kind FROM studies WHERE study_id = ?");
    k.bind(1, study_id);
    if (k.step() && k.text(0) == "loop") return advance_loop(study_id);
  }
  Stmt s(db_,
         "SELECT state, (SELECT COUNT(*) FROM runs WHERE study_id = ? AND state IN (RUN_STATE_QUEUED, "
         "RUN_STATE_LEASED)), (SELECT COUNT(*) FROM runs WHERE study_id = ? AND "
         "state = RUN_STATE_FAILED) "
         "FROM studies WHERE study_id = ?");
  s.bind(1, study_id).bind(2, study_id).bind(3, study_id);
  if (!s.step()) return false;
  const auto state = s.i64(0);
  if (s.i64(1) > 0) return false;
  if (state != furrow::v1::STUDY_STATE_QUEUED && state != furrow::v1::STUDY_STATE_RUNNING) {
    return false;  // already finished or cancelled
  }
  const bool failed = s.i64(2) > 0;
  bool found = false;
  Study st = store_.study_locked(study_id, &found);
  std::vector<Run> all = store_.runs_locked(study_id, true);
  std::optional<furrow::v1::Dataset> ds;
  const std::string ds_id = st.spec().kind() == furrow::v1::STUDY_KIND_LOOP
                                ? st.spec().loop().dataset_id()
                                : st.spec().validation_dataset_id();
  if (!ds_id.empty()) {
    Stmt d(db_, "SELECT body FROM datasets WHERE dataset_id = ?");
    d.bind(1, ds_id);
    if (d.step()) ds.emplace().ParseFromString(d.blob(0));
  }
  const std::string analysis = analyse(st.spec(), all, ds ? &*ds : nullptr);
  Stmt u(
      db_,
      "UPDATE studies SET state = ?, finished_unix_ms = ?, analysis_json = ? WHERE study_id = ?");
  u.bind(1, failed ? furrow::v1::STUDY_STATE_FAILED : furrow::v1::STUDY_STATE_SUCCEEDED);
  u.bind(2, now_ms()).bind(3, analysis).bind(4, study_id);
  u.run();
  Stmt rep(db_,
           "INSERT OR REPLACE INTO reports (study_id, kind, body, created_unix_ms) "
           "VALUES (?, 'analysis', ?, ?)");
  rep.bind(1, study_id).bind(2, analysis).bind(3, now_ms());
  rep.run();
  return true;
}

// A loop study's runs finish batch by batch: when none is pending (or one failed for good), the
// orchestration's hook submits the batch to the planner and answers with the next batch, the
// report, or the failure, all written in the caller's transaction. A next batch whose runs were
// all reused from the store (docs/service.md, "Run reuse") is complete as it is inserted, so
// the planner is fed again at once: round after round until a batch needs a worker or the loop
// ends.
bool Scheduler::advance_loop(const std::string& study_id) {
  for (;;) {
    const LoopStep step = loop_step(study_id);
    if (step != LoopStep::kQueuedBatch) return step == LoopStep::kEnded;
  }
}

Scheduler::LoopStep Scheduler::loop_step(const std::string& study_id) {
  Stmt s(db_,
         "SELECT state, (SELECT COUNT(*) FROM runs WHERE study_id = ? AND state IN (RUN_STATE_QUEUED, "
         "RUN_STATE_LEASED)), (SELECT COUNT(*) FROM runs WHERE study_id = ? AND "
         "state = RUN_STATE_FAILED), seq, priority "
         "FROM studies WHERE study_id = ?");
  s.bind(1, study_id).bind(2, study_id).bind(3, study_id);
  if (!s.step()) return LoopStep::kWaiting;
  const auto state = s.i64(0);
  if (state != furrow::v1::STUDY_STATE_QUEUED && state != furrow::v1::STUDY_STATE_RUNNING) {
    return LoopStep::kWaiting;
  }
  const bool failed = s.i64(2) > 0;
  if (s.i64(1) > 0 && !failed) return LoopStep::kWaiting;  // the batch is still running
  const std::int64_t seq = s.i64(3);
  const int priority = static_cast<int>(s.i64(4));
  bool found = false;
  const Study st = store_.study_locked(study_id, &found);
  std::vector<Run> all = store_.runs_locked(study_id, true);
  LoopAdvance next;
  try {
    next = loop_hook_(st, all);
  } catch (const std::exception& e) {
    next.kind = LoopAdvance::kFail;
    next.section_json = nlohmann::json{{"status", "failed"}, {"reason", e.what()}}.dump();
  }
  switch (next.kind) {
    case LoopAdvance::kWait:
      return LoopStep::kWaiting;
    case LoopAdvance::kRuns: {
      std::vector<furrow::v1::RunSpec> none;
      store_.insert_runs(study_id, seq, priority, static_cast<int>(all.size()), none, &next.runs);
      Stmt u(db_, "UPDATE studies SET runs_total = ?, loop_stage = ? WHERE study_id = ?");
      u.bind(1, static_cast<int>(all.size() + next.runs.size())).bind(2, next.stage);
      u.bind(3, study_id);
      u.run();
      return LoopStep::kQueuedBatch;
    }
    case LoopAdvance::kDone:
      end_loop(study_id, false, next.section_json, next.markdown);
      return LoopStep::kEnded;
    case LoopAdvance::kFail:
      end_loop(study_id, true, next.section_json, "");
      return LoopStep::kEnded;
  }
  return LoopStep::kWaiting;
}

void Scheduler::end_loop(const std::string& study_id, bool failed, const std::string& section_json,
                         const std::string& markdown) {
  const std::int64_t now = now_ms();
  // A failed loop cannot go on: whatever is still queued or leased is cancelled (workers on a
  // leased run learn it on their next report).
  Stmt c(db_,
         "UPDATE runs SET state = RUN_STATE_CANCELLED, error = 'the loop study failed', "
         "updated_unix_ms = ? WHERE study_id = ? AND state IN (RUN_STATE_QUEUED, RUN_STATE_LEASED)");
  c.bind(1, now).bind(2, study_id);
  c.run();
  bool found = false;
  Study st = store_.study_locked(study_id, &found);
  if (!found) return;
  std::vector<Run> all = store_.runs_locked(study_id, true);
  nlohmann::json a = nlohmann::json::parse(analyse(st.spec(), all, nullptr));
  a["loop"] = nlohmann::json::parse(section_json);
  const std::string analysis = a.dump();
  Stmt u(db_,
         "UPDATE studies SET state = ?, finished_unix_ms = ?, analysis_json = ?, loop_stage = ?, "
         "runs_total = ? WHERE study_id = ?");
  u.bind(1, failed ? furrow::v1::STUDY_STATE_FAILED : furrow::v1::STUDY_STATE_SUCCEEDED);
  u.bind(2, now).bind(3, analysis).bind(4, failed ? "failed" : "done");
  u.bind(5, static_cast<int>(all.size())).bind(6, study_id);
  u.run();
  Stmt rep(db_,
           "INSERT OR REPLACE INTO reports (study_id, kind, body, created_unix_ms) "
           "VALUES (?, ?, ?, ?)");
  rep.bind(1, study_id).bind(2, "analysis").bind(3, analysis).bind(4, now);
  rep.run();
  if (!markdown.empty()) {
    rep.reset();
    rep.bind(1, study_id).bind(2, "loop_markdown").bind(3, markdown).bind(4, now);
    rep.run();
    rep.reset();
    rep.bind(1, study_id).bind(2, "loop_json").bind(3, a["loop"]["report"].dump(2)).bind(4, now);
    rep.run();
  }
}

}  // namespace furrow::server
