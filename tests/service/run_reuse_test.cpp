// The run cache through the service (docs/service.md, "Run reuse"): a real furrow-server and
// synthetic furrow-worker processes on loopback. The synthetic runner stamps its results with
// the model version "synthetic-test-double", so the server is told to reuse results of that
// version (--reuse-model-version); without it nothing synthetic is reused (the model version
// rule, tested below too).
#include <google/protobuf/util/json_util.h>
#include <sqlite3.h>

#include <nlohmann/json.hpp>

#include "harness.h"
#include "standalone_embed.h"

namespace {

using namespace furrow::test;
namespace v1 = furrow::v1;
using nlohmann::json;

const std::string kReuseSynthetic = "--reuse-model-version=synthetic-test-double";

struct Client {
  std::unique_ptr<v1::StudyService::Stub> studies;
  std::unique_ptr<v1::WorkerService::Stub> workers;
  explicit Client(const Server& s)
      : studies(v1::StudyService::NewStub(s.channel())),
        workers(v1::WorkerService::NewStub(s.channel())) {}

  std::string submit(const v1::StudySpec& spec) {
    v1::SubmitStudyRequest req;
    *req.mutable_spec() = spec;
    v1::SubmitStudyResponse resp;
    grpc::ClientContext ctx;
    with_token(ctx, "");
    const auto st = studies->SubmitStudy(&ctx, req, &resp);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return resp.study_id();
  }
  v1::Study study(const std::string& id) {
    v1::GetStudyRequest req;
    req.set_study_id(id);
    v1::Study st;
    grpc::ClientContext ctx;
    with_token(ctx, "");
    EXPECT_TRUE(studies->GetStudy(&ctx, req, &st).ok());
    return st;
  }
  std::vector<v1::Run> runs(const std::string& id) {
    v1::GetResultsRequest req;
    req.set_study_id(id);
    v1::GetResultsResponse resp;
    grpc::ClientContext ctx;
    with_token(ctx, "");
    EXPECT_TRUE(studies->GetResults(&ctx, req, &resp).ok());
    return {resp.runs().begin(), resp.runs().end()};
  }
  // The run's force history as the server streams it, serialized sample by sample.
  std::vector<std::string> history(const std::string& run_id) {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::GetHistoryRequest req;
    req.set_run_id(run_id);
    auto reader = studies->GetHistory(&ctx, req);
    v1::HistoryChunk chunk;
    std::vector<std::string> out;
    while (reader->Read(&chunk))
      for (const auto& s : chunk.samples()) out.push_back(s.SerializeAsString());
    EXPECT_TRUE(reader->Finish().ok()) << run_id;
    return out;
  }
  std::string snapshot(const std::string& run_id) {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::GetSnapshotRequest req;
    req.set_run_id(run_id);
    auto reader = studies->GetSnapshot(&ctx, req);
    v1::SnapshotChunk c;
    std::string data;
    while (reader->Read(&c)) data += c.data();
    EXPECT_TRUE(reader->Finish().ok()) << run_id;
    return data;
  }
};

std::vector<std::string> worker(const Server& s, const std::string& name) {
  return synthetic_worker(s.address(), name, 0.05);
}

// A sweep at `gang` angles (small_sweep's soil, tool, point and seed).
v1::StudySpec sweep_at(const std::vector<double>& gang, const std::string& name) {
  v1::StudySpec s = small_sweep(0);
  s.set_name(name);
  for (double g : gang) s.mutable_grid()->add_gang_angle_deg(g);
  return s;
}

std::string cli(const Server& s) {
  return (build_dir() / "client" / "furrow").string() + " --server=" + s.address();
}

TEST(ServiceRunReuse, IdenticalRunsOfAFinishedStudyAreReusedAtOnceAndOnlyNewOnesAreLeased) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=5", kReuseSynthetic});
  Client c(server);
  v1::StudySpec a_spec = sweep_at({0, 5, 10}, "study A");
  a_spec.mutable_measure()->set_snapshots(true);  // an artefact to serve for the reused runs
  const std::string a = c.submit(a_spec);
  {
    Process w(worker(server, "w1"), dir.path() / "w1.log");
    ASSERT_EQ(wait_study(*c.studies, a, 60).state(), v1::STUDY_STATE_SUCCEEDED);
  }  // no worker from here on
  const auto a_runs = c.runs(a);
  ASSERT_EQ(a_runs.size(), 3u);
  for (const auto& r : a_runs) {
    EXPECT_TRUE(r.reused_from().empty()) << r.run_id();
    EXPECT_TRUE(r.summary().has_snapshot()) << r.run_id();
  }

  // B: two of A's points (in another order, another study name and priority) and a new one.
  v1::StudySpec b_spec = a_spec;
  b_spec.set_name("study B");
  b_spec.set_priority(7);
  b_spec.mutable_grid()->clear_gang_angle_deg();
  for (double g : {10.0, 20.0, 0.0}) b_spec.mutable_grid()->add_gang_angle_deg(g);
  const std::string b = c.submit(b_spec);
  const auto b_study = c.study(b);
  EXPECT_EQ(b_study.runs_reused(), 2);
  EXPECT_EQ(b_study.runs_done(), 2);
  EXPECT_EQ(b_study.state(), v1::STUDY_STATE_QUEUED);
  auto b_runs = c.runs(b);
  ASSERT_EQ(b_runs.size(), 3u);
  const std::map<int, const v1::Run*> source = {{0, &a_runs[2]}, {2, &a_runs[0]}};
  for (const auto& [i, src] : source) {
    const v1::Run& r = b_runs[static_cast<size_t>(i)];
    EXPECT_EQ(r.state(), v1::RUN_STATE_SUCCEEDED) << r.run_id();
    EXPECT_EQ(r.reused_from(), src->run_id()) << r.run_id();
    EXPECT_EQ(r.attempts(), 0) << r.run_id();
    EXPECT_EQ(r.progress(), 1.0) << r.run_id();
    EXPECT_EQ(r.spec().point().gang_angle_deg(), src->spec().point().gang_angle_deg());
    // Byte-identical results: the summary, the force history, the snapshot.
    EXPECT_EQ(r.summary().SerializeAsString(), src->summary().SerializeAsString()) << r.run_id();
    const auto h = c.history(r.run_id());
    EXPECT_FALSE(h.empty());
    EXPECT_EQ(h, c.history(src->run_id())) << r.run_id();
    const std::string snap = c.snapshot(r.run_id());
    EXPECT_FALSE(snap.empty());
    EXPECT_TRUE(snap == c.snapshot(src->run_id())) << r.run_id();
  }
  EXPECT_EQ(b_runs[1].state(), v1::RUN_STATE_QUEUED);
  EXPECT_TRUE(b_runs[1].reused_from().empty());

  // Only the new run is handed out; no lease is ever made for the reused ones.
  const auto lease = lease_one(*c.workers, "probe");
  ASSERT_TRUE(lease.has_run());
  EXPECT_EQ(lease.run_id(), b_runs[1].run_id());
  EXPECT_FALSE(lease_one(*c.workers, "probe").has_run());
  {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::FailRequest req;
    req.set_lease_token(lease.lease_token());
    req.set_error("handed back by the test");
    req.set_retryable(true);
    v1::Ack ack;
    ASSERT_TRUE(c.workers->Fail(&ctx, req, &ack).ok());
  }
  {
    Process w(worker(server, "w2"), dir.path() / "w2.log");
    ASSERT_EQ(wait_study(*c.studies, b, 60).state(), v1::STUDY_STATE_SUCCEEDED);
  }
  b_runs = c.runs(b);
  EXPECT_TRUE(b_runs[1].reused_from().empty());
  EXPECT_EQ(b_runs[1].worker().rfind("w2", 0), 0u) << b_runs[1].worker();
  const auto b_done = c.study(b);
  EXPECT_EQ(b_done.runs_reused(), 2);
  EXPECT_EQ(json::parse(b_done.analysis_json())["runs_reused"], 2);

  // What people read: furrow status and the study's report say how many were reused.
  const auto [src, status] = run_command(cli(server) + " status " + b);
  EXPECT_EQ(src, 0) << status;
  EXPECT_NE(status.find("3/3 done, 0 failed, 2 reused from the store"), std::string::npos)
      << status;
  EXPECT_NE(status.find("reused from " + a_runs[2].run_id()), std::string::npos) << status;
  const auto html_path = dir.path() / "b.html";
  const auto [hrc, hout] = run_command(cli(server) + " report " + b + " -o " + html_path.string());
  ASSERT_EQ(hrc, 0) << hout;
  const auto embed = standalone_embed(slurp(html_path));  // the page says "N reused from the store"
  ASSERT_TRUE(embed.is_object()) << "the report has no embedded answers";
  EXPECT_EQ(embed.at("answers").at("/api/studies/" + b).at("study").at("runs_reused"), 2);
  // The run exported through its reused id gives the source's history and snapshot.
  const auto out = dir.path() / "export";
  const auto [erc, eout] =
      run_command(cli(server) + " export " + b_runs[0].run_id() + " --dir " + out.string());
  ASSERT_EQ(erc, 0) << eout;
  EXPECT_TRUE(slurp(out / "snapshot.vtp") == c.snapshot(a_runs[2].run_id()));

  // The dashboards' view names the source too.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(server.db().c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM run_results WHERE reused_from IS NOT NULL", -1, &st,
                     nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), 2);
  sqlite3_finalize(st);
  sqlite3_close(db);
}

TEST(ServiceRunReuse, AStudyMadeOnlyOfStoredRunsFinishesWithoutAnyWorker) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=5", kReuseSynthetic});
  Client c(server);
  const std::string a = c.submit(sweep_at({0, 5, 10, 15}, "study A"));
  {
    Process w(worker(server, "w1"), dir.path() / "w1.log");
    ASSERT_EQ(wait_study(*c.studies, a, 60).state(), v1::STUDY_STATE_SUCCEEDED);
  }
  // Reused runs are sources too: a study of A's runs, then one of that study's.
  for (const char* name : {"again", "and again"}) {
    const std::string id = c.submit(sweep_at({0, 5, 10, 15}, name));
    const auto st = c.study(id);  // no worker runs: finished in the submit itself
    ASSERT_EQ(st.state(), v1::STUDY_STATE_SUCCEEDED) << name;
    EXPECT_EQ(st.runs_reused(), 4);
    EXPECT_EQ(st.runs_done(), 4);
    const json analysis = json::parse(st.analysis_json());
    const json a_analysis = json::parse(c.study(a).analysis_json());
    EXPECT_EQ(analysis["runs_reused"], 4);
    EXPECT_EQ(a_analysis["runs_reused"], 0);
    EXPECT_EQ(analysis["trends"], a_analysis["trends"]) << "the same results, the same fits";
    const auto runs = c.runs(id), a_runs = c.runs(a);
    for (size_t i = 0; i < runs.size(); ++i) {
      // Always the run that was simulated, not an earlier reuse of it.
      EXPECT_EQ(runs[i].reused_from(), a_runs[i].run_id());
      EXPECT_EQ(runs[i].summary().SerializeAsString(), a_runs[i].summary().SerializeAsString());
    }
  }
  // From the CLI: `furrow submit --wait` returns at once and says so.
  std::string json_spec;
  google::protobuf::util::JsonPrintOptions opts;
  opts.preserve_proto_field_names = true;
  ASSERT_TRUE(google::protobuf::util::MessageToJsonString(sweep_at({0, 5, 10, 15}, "from the CLI"),
                                                          &json_spec, opts)
                  .ok());
  const auto file = dir.path() / "again.json";
  std::ofstream(file) << json_spec;
  const auto [rc, out] = run_command(cli(server) + " submit --wait " + file.string());
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("succeeded: 4 runs, 0 failed, 4 reused from the store"), std::string::npos)
      << out;
}

int count_rows(const std::filesystem::path& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr);
  const int n = sqlite3_step(st) == SQLITE_ROW ? sqlite3_column_int(st, 0) : -1;
  sqlite3_finalize(st);
  sqlite3_close(db);
  return n;
}

TEST(ServiceRunReuse, TwinStudiesQueuedTogetherAreSimulatedOnceAndTheirWatchersSeeTheEnd) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=5", kReuseSynthetic});
  Client c(server);
  const v1::StudySpec spec = sweep_at({0, 5, 10}, "twin");
  const std::string a = c.submit(spec);
  const std::string b = c.submit(spec);  // before anything ran: nothing to reuse yet
  EXPECT_EQ(c.study(b).runs_reused(), 0);
  // Watch the twin to its end: its runs are completed by A's completions, never leased.
  grpc::ClientContext ctx;
  v1::WatchStudyRequest w;
  w.set_study_id(b);
  auto reader = c.studies->WatchStudy(&ctx, w);
  v1::StudyEvent e;
  ASSERT_TRUE(reader->Read(&e));  // the first snapshot is there: the watch is registered
  {
    // One worker: A's runs come first in the queue, each completion completes B's twin.
    Process worker_process(worker(server, "w1"), dir.path() / "w1.log");
    ASSERT_EQ(wait_study(*c.studies, a, 60).state(), v1::STUDY_STATE_SUCCEEDED);
  }
  v1::Study last;
  while (reader->Read(&e))
    if (e.has_study()) last = e.study();
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_EQ(last.state(), v1::STUDY_STATE_SUCCEEDED);
  EXPECT_EQ(last.runs_reused(), 3);
  const auto a_runs = c.runs(a), b_runs = c.runs(b);
  ASSERT_EQ(b_runs.size(), 3u);
  for (size_t i = 0; i < b_runs.size(); ++i) {
    EXPECT_EQ(b_runs[i].reused_from(), a_runs[i].run_id());
    EXPECT_EQ(b_runs[i].attempts(), 0) << b_runs[i].run_id();
    EXPECT_EQ(b_runs[i].summary().SerializeAsString(), a_runs[i].summary().SerializeAsString());
    EXPECT_EQ(c.history(b_runs[i].run_id()), c.history(a_runs[i].run_id()));
  }
  EXPECT_EQ(count_rows(server.db(), "SELECT COUNT(*) FROM attempts"), 3) << "three simulations";
}

TEST(ServiceRunReuse, ASpecThatDiffersInAnyPhysicsFieldIsSimulated) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=5", kReuseSynthetic});
  Client c(server);
  const v1::StudySpec base = sweep_at({10}, "base");
  const std::string a = c.submit(base);
  {
    Process w(worker(server, "w1"), dir.path() / "w1.log");
    ASSERT_EQ(wait_study(*c.studies, a, 60).state(), v1::STUDY_STATE_SUCCEEDED);
  }
  const std::vector<std::pair<std::string, std::function<void(v1::StudySpec&)>>> variants = {
      {"seed", [](v1::StudySpec& s) { s.set_seed(12); }},
      {"a model option", [](v1::StudySpec& s) { s.mutable_model()->set_timestep_safety_factor(0.4); }},
      {"an effect",
       [](v1::StudySpec& s) {
         auto* e = s.mutable_model()->add_effects();
         e->set_effect(v1::EFFECT_ROLLING_RESISTANCE);
         e->set_value(0.01);
       }},
      {"a point coordinate",
       [](v1::StudySpec& s) { s.mutable_grid()->mutable_base()->set_depth_m(0.04); }},
      {"a soil parameter", [](v1::StudySpec& s) { s.mutable_soil()->set_friction(0.45); }},
      {"the history's sampling",
       [](v1::StudySpec& s) { s.mutable_measure()->set_history_every_n_steps(20); }},
  };
  for (const auto& [what, edit] : variants) {
    v1::StudySpec spec = base;
    spec.set_name("differs in " + what);
    edit(spec);
    const std::string id = c.submit(spec);
    const auto st = c.study(id);
    EXPECT_EQ(st.runs_reused(), 0) << what;
    EXPECT_EQ(st.state(), v1::STUDY_STATE_QUEUED) << what;
    const auto runs = c.runs(id);
    ASSERT_EQ(runs.size(), 1u);
    EXPECT_EQ(runs[0].state(), v1::RUN_STATE_QUEUED) << what;
  }
  // The control: the same physics under another name and priority is reused.
  v1::StudySpec same = base;
  same.set_name("the same physics");
  same.set_priority(-3);
  const auto st = c.study(c.submit(same));
  EXPECT_EQ(st.runs_reused(), 1);
  EXPECT_EQ(st.state(), v1::STUDY_STATE_SUCCEEDED);
}

TEST(ServiceRunReuse, NothingIsReusedAcrossModelVersionsOrWithNoRunReuseAndTheKeysStillCount) {
  TempDir dir;
  const v1::StudySpec spec = sweep_at({0, 5}, "sweep");
  // This build's model version: the synthetic double's results are another model's.
  Server server(dir.path(), {"--lease-seconds=5"});
  const int port = server.port();
  Client c(server);
  const std::string first = c.submit(spec);
  {
    Process w(worker(server, "w1"), dir.path() / "w1.log");
    ASSERT_EQ(wait_study(*c.studies, first, 60).state(), v1::STUDY_STATE_SUCCEEDED);
  }
  {
    const auto st = c.study(c.submit(spec));
    EXPECT_EQ(st.runs_reused(), 0);
    EXPECT_EQ(st.state(), v1::STUDY_STATE_QUEUED);
  }
  const auto restart = [&](std::vector<std::string> args) {
    server.process().stop(SIGTERM);
    server.set_args(std::move(args));
    server.start(port);
  };
  {
    // The right version but --no-run-reuse: every run simulated.
    restart({"--lease-seconds=5", kReuseSynthetic, "--no-run-reuse"});
    // The start-up line (logged just after the port is printed) says how it runs.
    EXPECT_TRUE(wait_for(
        [&] { return server.process().log().find("run reuse off") != std::string::npos; }, 5));
    Client c2(server);
    const auto st = c2.study(c2.submit(spec));
    EXPECT_EQ(st.runs_reused(), 0);
    EXPECT_EQ(st.state(), v1::STUDY_STATE_QUEUED);
    for (const auto& r : c2.runs(st.study_id())) EXPECT_EQ(r.state(), v1::RUN_STATE_QUEUED);
  }
  {
    // Reuse on again: the runs stored before (keyed all along) are reused.
    restart({"--lease-seconds=5", kReuseSynthetic});
    EXPECT_TRUE(wait_for(
        [&] {
          return server.process().log().find("run reuse on for synthetic-test-double") !=
                 std::string::npos;
        },
        5));
    Client c3(server);
    const auto st = c3.study(c3.submit(spec));
    EXPECT_EQ(st.runs_reused(), 2);
    EXPECT_EQ(st.state(), v1::STUDY_STATE_SUCCEEDED);
    const auto runs = c3.runs(st.study_id());
    ASSERT_EQ(runs.size(), 2u);
    EXPECT_EQ(runs[0].reused_from(), first + "-r0");
    EXPECT_EQ(runs[1].reused_from(), first + "-r1");
  }
  // The flag is in the server's help.
  const auto [rc, help] =
      run_command((build_dir() / "server" / "furrow-server").string() + " --help");
  EXPECT_EQ(rc, 0);
  EXPECT_NE(help.find("--no-run-reuse"), std::string::npos);
  EXPECT_NE(help.find("--reuse-model-version"), std::string::npos);
}

}  // namespace
