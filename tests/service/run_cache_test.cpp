// The run cache at the store (docs/service.md, "Run reuse"): what the key counts as the same
// simulation (server/run_key.h), and the schema migration to version 5 on a file written by the
// previous version: its rows stay, its runs get their keys, and its results are reused.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <functional>

#include "db.h"
#include "run_key.h"
#include "scheduler.h"
#include "schema.h"
#include "store.h"

namespace {

namespace v1 = furrow::v1;
using furrow::server::run_key;

constexpr const char* kVersion = "synthetic-test-double";

v1::RunSpec disc_run() {
  v1::RunSpec r;
  r.set_spec_version(1);
  r.mutable_soil()->set_preset("sandy_loam");
  r.mutable_tool()->mutable_disc();
  r.mutable_point()->set_gang_angle_deg(10);
  r.mutable_point()->set_depth_m(0.0375);
  r.mutable_point()->set_speed_m_s(2.22);
  r.set_fidelity(v1::FIDELITY_TEST);
  r.set_seed(11);
  r.mutable_measure()->set_history_every_n_steps(10);
  r.set_label("gang=10deg");
  return r;
}

TEST(RunKey, NamesDoNotChangeTheKeyPhysicsAndTheModelVersionDo) {
  const v1::RunSpec base = disc_run();
  const std::string key = run_key(base, kVersion);
  ASSERT_EQ(key.size(), 16u);
  EXPECT_EQ(run_key(base, kVersion), key);  // deterministic

  // What does not change the simulation.
  v1::RunSpec same = base;
  same.set_label("another study's label");
  EXPECT_EQ(run_key(same, kVersion), key) << "label";
  same = base;
  same.set_spec_version(0);  // validation's "current version"
  EXPECT_EQ(run_key(same, kVersion), key) << "spec_version 0";

  // Every physics field that differs gives another key.
  const std::vector<std::pair<std::string, std::function<void(v1::RunSpec&)>>> edits = {
      {"seed", [](v1::RunSpec& r) { r.set_seed(12); }},
      {"point.gang_angle_deg", [](v1::RunSpec& r) { r.mutable_point()->set_gang_angle_deg(10.5); }},
      {"point.depth_m", [](v1::RunSpec& r) { r.mutable_point()->set_depth_m(0.04); }},
      {"fidelity", [](v1::RunSpec& r) { r.set_fidelity(v1::FIDELITY_COARSE); }},
      {"soil.friction", [](v1::RunSpec& r) { r.mutable_soil()->set_friction(0.5); }},
      {"soil.preset", [](v1::RunSpec& r) { r.mutable_soil()->set_preset("sandy_loam_pfc"); }},
      {"tool.disc.diameter_m", [](v1::RunSpec& r) { r.mutable_tool()->mutable_disc()->set_diameter_m(0.3); }},
      {"model.timestep_safety_factor",
       [](v1::RunSpec& r) { r.mutable_model()->set_timestep_safety_factor(0.4); }},
      {"model.effects",
       [](v1::RunSpec& r) {
         auto* e = r.mutable_model()->add_effects();
         e->set_effect(v1::EFFECT_ROLLING_RESISTANCE);
         e->set_value(0.01);
       }},
      {"model.sleeping_soil", [](v1::RunSpec& r) { r.mutable_model()->set_sleeping_soil(true); }},
      // The stored history and artefacts are part of the result.
      {"measure.history_every_n_steps",
       [](v1::RunSpec& r) { r.mutable_measure()->set_history_every_n_steps(20); }},
      {"measure.snapshots", [](v1::RunSpec& r) { r.mutable_measure()->set_snapshots(true); }},
  };
  for (const auto& [field, edit] : edits) {
    v1::RunSpec other = base;
    edit(other);
    EXPECT_NE(run_key(other, kVersion), key) << field;
  }
  EXPECT_NE(run_key(base, "furrow-9.9.9"), key) << "model version";
}

TEST(RunKey, AMeshsNameIsNotItsGeometry) {
  v1::RunSpec a = disc_run();
  a.mutable_tool()->mutable_mesh()->set_stl("solid x\nendsolid x\n");
  a.mutable_tool()->mutable_mesh()->set_unit_m(0.001);
  a.mutable_tool()->mutable_mesh()->set_name("opener A");
  v1::RunSpec b = a;
  b.mutable_tool()->mutable_mesh()->set_name("opener B");
  EXPECT_EQ(run_key(a, kVersion), run_key(b, kVersion));
  b.mutable_tool()->mutable_mesh()->set_unit_m(1);
  EXPECT_NE(run_key(a, kVersion), run_key(b, kVersion));
}

// A temporary SQLite file, removed at the end.
struct TempFile {
  std::filesystem::path path;
  TempFile() {
    char tmpl[] = "/tmp/furrow-run-cache-XXXXXX";
    path = std::filesystem::path(mkdtemp(tmpl)) / "furrow.db";
  }
  ~TempFile() { std::filesystem::remove_all(path.parent_path()); }
};

std::int64_t scalar(furrow::server::Db& db, const std::string& sql) {
  furrow::server::Stmt s(db, sql);
  return s.step() ? s.i64(0) : -1;
}

// A store as the previous server version (schema 4) wrote it: one finished study with one
// succeeded run (summary, three history samples) and one queued study.
void write_version_4_store(const std::filesystem::path& path, const v1::RunSpec& spec,
                           const v1::RunSummary& summary) {
  furrow::server::Db db(path.string());
  furrow::server::migrate(db, 4);
  ASSERT_EQ(scalar(db, "PRAGMA user_version"), 4);
  db.exec(
      "INSERT INTO studies (study_id, seq, name, kind, fidelity, seed, priority, state, spec, "
      "runs_total, created_unix_ms, owner) VALUES ('st-old', 1, 'old', 'sweep', 'test', 11, 0, "
      "STUDY_STATE_SUCCEEDED, x'', 1, 1000, 'alice'), ('st-queued', 2, 'queued', 'sweep', 'test', "
      "11, 0, STUDY_STATE_QUEUED, x'', 1, 2000, 'alice')");
  furrow::server::Stmt r(db,
                         "INSERT INTO runs (run_id, study_id, idx, label, tool, tool_kind, "
                         "fidelity, seed, gang_angle_deg, tilt_angle_deg, depth_m, speed_m_s, "
                         "spec, priority, queue_seq, state, attempts, updated_unix_ms) VALUES "
                         "(?, ?, 0, ?, 'disc', 'disc', 'test', 11, 10, 0, 0.0375, 2.22, ?, 0, "
                         "?, ?, ?, 1500)");
  r.bind(1, "st-old-r0").bind(2, "st-old").bind(3, spec.label()).bind_blob(4, spec.SerializeAsString());
  r.bind(5, 100000).bind(6, v1::RUN_STATE_SUCCEEDED).bind(7, 1);
  r.run();
  v1::RunSpec queued = spec;
  queued.set_seed(99);
  r.reset();
  r.bind(1, "st-queued-r0").bind(2, "st-queued").bind(3, spec.label());
  r.bind_blob(4, queued.SerializeAsString()).bind(5, 200000).bind(6, v1::RUN_STATE_QUEUED).bind(7, 0);
  r.run();
  db.exec(
      "INSERT INTO attempts (run_id, attempt, worker, started_unix_ms, ended_unix_ms, outcome) "
      "VALUES ('st-old-r0', 1, 'w1', 1100, 1400, 'succeeded')");
  furrow::server::Stmt m(db,
                         "INSERT INTO summaries (run_id, attempt, summary, draft_n, model_version, "
                         "fidelity, seed, created_unix_ms) VALUES ('st-old-r0', 1, ?, ?, ?, "
                         "'synthetic', 11, 1400)");
  m.bind_blob(1, summary.SerializeAsString()).bind(2, summary.draft_n().mean());
  m.bind(3, summary.model_version());
  m.run();
  db.exec(
      "INSERT INTO history_samples (run_id, attempt, step, time_s, tool_travel_m, draft_n, "
      "vertical_n, lateral_n, torque_nm, spin_rad_s) VALUES "
      "('st-old-r0', 1, 0, 0.0, 0.0, 10, 1, 2, 0, 0), ('st-old-r0', 1, 10, 0.1, 0.2, 12, 1, 2, 0, 0), "
      "('st-old-r0', 1, 20, 0.2, 0.4, 14, 1, 2, 0, 0)");
}

TEST(RunCacheMigration, AVersion4StoreKeepsItsRowsGetsKeysAndItsResultsAreReused) {
  TempFile file;
  const v1::RunSpec spec = disc_run();
  v1::RunSummary summary;
  summary.mutable_draft_n()->set_mean(12);
  summary.set_model_version(kVersion);
  summary.set_fidelity("synthetic");
  summary.set_seed(11);
  summary.set_notes("made by schema version 4");
  write_version_4_store(file.path, spec, summary);

  furrow::server::StoreOptions options;
  options.model_version = kVersion;
  furrow::server::Store store(file.path.string(), options);
  furrow::server::Scheduler scheduler(store);
  {
    furrow::server::Db db(file.path.string());
    EXPECT_EQ(scalar(db, "PRAGMA user_version"), furrow::server::kSchemaVersion);
    EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM studies"), 2);
    EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM runs"), 2);
    EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM history_samples"), 3);
    EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM runs WHERE run_key IS NULL"), 0)
        << "every stored run is keyed at start";
    EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM runs WHERE reused_from IS NOT NULL"), 0);
    furrow::server::Stmt k(db, "SELECT run_key FROM runs WHERE run_id = 'st-old-r0'");
    ASSERT_TRUE(k.step());
    EXPECT_EQ(k.text(0), run_key(spec, kVersion));
    // The dashboards' view has the new column and the old rows.
    EXPECT_EQ(scalar(db, "SELECT COUNT(*) FROM run_results WHERE state = 'succeeded' AND "
                         "reused_from IS NULL"),
              1);
  }
  // The old run reads as before.
  const auto old = store.run("st-old-r0");
  ASSERT_TRUE(old.has_value());
  EXPECT_EQ(old->summary().SerializeAsString(), summary.SerializeAsString());
  EXPECT_EQ(old->attempts(), 1);
  EXPECT_TRUE(old->reused_from().empty());
  std::int64_t attempt = -1;
  const auto old_history = store.history("st-old-r0", &attempt);
  EXPECT_EQ(attempt, 1);
  ASSERT_EQ(old_history.size(), 3u);

  // A new study asking for the same simulation under another label is completed from it in the
  // submit: succeeded at once, nothing queued; the queued old run (another seed) is no source.
  v1::StudySpec study;
  study.set_name("new");
  study.set_kind(v1::STUDY_KIND_SWEEP);
  v1::RunSpec again = spec;
  again.set_label("relabelled");
  v1::RunSpec other_seed = spec;
  other_seed.set_seed(99);
  const auto submitted = store.submit(study, {again, other_seed}, "", "bob");
  const auto st = store.study(submitted.study_id);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->runs_reused(), 1);
  EXPECT_EQ(st->runs_done(), 1);
  EXPECT_EQ(st->state(), v1::STUDY_STATE_QUEUED);  // the second run needs a worker
  const auto runs = store.runs(submitted.study_id);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].state(), v1::RUN_STATE_SUCCEEDED);
  EXPECT_EQ(runs[0].reused_from(), "st-old-r0");
  EXPECT_EQ(runs[0].spec().label(), "relabelled");  // its own spec, the source's result
  EXPECT_EQ(runs[0].summary().SerializeAsString(), summary.SerializeAsString());
  EXPECT_EQ(runs[0].attempts(), 0);
  EXPECT_EQ(runs[1].state(), v1::RUN_STATE_QUEUED);
  EXPECT_TRUE(runs[1].reused_from().empty());
  const auto history = store.history(runs[0].run_id(), &attempt);
  ASSERT_EQ(history.size(), old_history.size());
  for (size_t i = 0; i < history.size(); ++i) {
    EXPECT_EQ(history[i].SerializeAsString(), old_history[i].SerializeAsString()) << i;
  }
  // Only the queued runs are leased: the old queued study's, then the new study's second.
  std::vector<std::string> leased;
  while (const auto lease = scheduler.lease("w", {})) leased.push_back(lease->run_id);
  EXPECT_EQ(leased, (std::vector<std::string>{"st-queued-r0", runs[1].run_id()}));
}

TEST(RunCacheMigration, AResultOfAnotherModelVersionOrWithReuseOffIsNotReused) {
  TempFile file;
  const v1::RunSpec spec = disc_run();
  v1::RunSummary summary;
  summary.set_model_version(kVersion);
  write_version_4_store(file.path, spec, summary);
  v1::StudySpec study;
  study.set_kind(v1::STUDY_KIND_SWEEP);
  {
    furrow::server::StoreOptions options;  // this build's model version, not the stored one
    furrow::server::Store store(file.path.string(), options);
    furrow::server::Scheduler scheduler(store);
    const auto id = store.submit(study, {spec}, "", "").study_id;
    EXPECT_EQ(store.study(id)->runs_reused(), 0);
    EXPECT_EQ(store.runs(id)[0].state(), v1::RUN_STATE_QUEUED);
  }
  {
    furrow::server::StoreOptions options;
    options.model_version = kVersion;
    options.reuse_runs = false;  // furrow-server --no-run-reuse
    furrow::server::Store store(file.path.string(), options);
    furrow::server::Scheduler scheduler(store);
    const auto id = store.submit(study, {spec}, "", "").study_id;
    EXPECT_EQ(store.study(id)->runs_reused(), 0);
    EXPECT_EQ(store.runs(id)[0].state(), v1::RUN_STATE_QUEUED);
  }
  {
    // The control: the same store with reuse on and the stored version reuses it.
    furrow::server::StoreOptions options;
    options.model_version = kVersion;
    furrow::server::Store store(file.path.string(), options);
    furrow::server::Scheduler scheduler(store);
    const auto id = store.submit(study, {spec}, "", "").study_id;
    EXPECT_EQ(store.study(id)->runs_reused(), 1);
    EXPECT_EQ(store.study(id)->state(), v1::STUDY_STATE_SUCCEEDED);
  }
}

}  // namespace
