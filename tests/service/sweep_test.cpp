// A small sweep on two local workers (started by the server with --workers 2, synthetic runner):
// every run completes, results and histories are queryable over gRPC, in the dashboard views
// and through the CLI.
#include <sqlite3.h>

#include <set>

#include "harness.h"
#include "standalone_embed.h"

namespace {

using namespace furrow::test;
namespace v1 = furrow::v1;

// The synthetic runner samples every history_every_n_steps = 10 of its 2000 steps.
constexpr int kSamplesPerRun = 2000 / 10;

TEST(ServiceSweep, TwoWorkersCompleteEveryRunAndResultsAreQueryable) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=2", "--workers=2", "--worker-arg=--runner=synthetic",
                             "--worker-arg=--synthetic-seconds=0.5", "--worker-arg=--wait-ms=500"});
  auto stub = v1::StudyService::NewStub(server.channel());

  v1::SubmitStudyRequest req;
  *req.mutable_spec() = small_sweep(6);
  req.set_idempotency_key("sweep-1");
  v1::SubmitStudyResponse resp;
  {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    ASSERT_TRUE(stub->SubmitStudy(&ctx, req, &resp).ok());
  }
  {
    // The same idempotency key returns the same study and stores nothing new.
    v1::SubmitStudyResponse again;
    grpc::ClientContext ctx;
    with_token(ctx, "");
    ASSERT_TRUE(stub->SubmitStudy(&ctx, req, &again).ok());
    EXPECT_EQ(again.study_id(), resp.study_id());
    EXPECT_TRUE(again.existing());
  }

  // Watch the study to its end: the stream's last event is the finished study.
  {
    grpc::ClientContext ctx;
    v1::WatchStudyRequest w;
    w.set_study_id(resp.study_id());
    w.set_include_samples(true);
    auto reader = stub->WatchStudy(&ctx, w);
    v1::StudyEvent e;
    v1::Study last;
    int sample_events = 0;
    while (reader->Read(&e)) {
      if (e.has_study()) last = e.study();
      if (e.has_samples()) ++sample_events;
    }
    EXPECT_TRUE(reader->Finish().ok());
    EXPECT_EQ(last.state(), v1::STUDY_STATE_SUCCEEDED);
    EXPECT_GT(sample_events, 0);
  }

  v1::GetResultsResponse res;
  {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::GetResultsRequest r;
    r.set_study_id(resp.study_id());
    ASSERT_TRUE(stub->GetResults(&ctx, r, &res).ok());
  }
  ASSERT_EQ(res.runs_size(), 6);
  std::set<std::string> workers;
  for (const auto& run : res.runs()) {
    EXPECT_EQ(run.state(), v1::RUN_STATE_SUCCEEDED) << run.error();
    EXPECT_EQ(run.summary().fidelity(), "synthetic");
    EXPECT_EQ(run.summary().seed(), 11u);
    EXPECT_EQ(run.summary().model_version(), "synthetic-test-double");
    workers.insert(run.worker());
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::GetHistoryRequest h;
    h.set_run_id(run.run_id());
    auto reader = stub->GetHistory(&ctx, h);
    v1::HistoryChunk chunk;
    std::vector<std::int64_t> steps;
    while (reader->Read(&chunk)) {
      for (const auto& s : chunk.samples()) steps.push_back(s.step());
    }
    ASSERT_TRUE(reader->Finish().ok());
    ASSERT_EQ(steps.size(), static_cast<size_t>(kSamplesPerRun));
    for (int i = 0; i < kSamplesPerRun; ++i) EXPECT_EQ(steps[static_cast<size_t>(i)], 10 * i);
  }
  EXPECT_EQ(workers.size(), 2u) << "both local workers should have taken runs";
  // The analysis has a linear and a quadratic trend of draft against the gang angle.
  EXPECT_NE(res.study().analysis_json().find("\"axis\":\"gang_angle_deg\""), std::string::npos);
  EXPECT_NE(res.study().analysis_json().find("\"quadratic\""), std::string::npos);

  // Dashboard views: one row per run, one per study.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(server.db().c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(
      db, "SELECT COUNT(*), SUM(state = 'succeeded'), COUNT(DISTINCT fidelity) FROM run_results",
      -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), 6);
  EXPECT_EQ(sqlite3_column_int(st, 1), 6);
  sqlite3_finalize(st);
  sqlite3_prepare_v2(db, "SELECT state, runs_succeeded FROM study_overview", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "succeeded");
  EXPECT_EQ(sqlite3_column_int(st, 1), 6);
  sqlite3_finalize(st);
  sqlite3_close(db);

  // The CLI: results as CSV (header + one line per run, each with fidelity, seed and model),
  // a run's history as CSV, status, list.
  const std::string cli =
      (build_dir() / "client" / "furrow").string() + " --server=" + server.address();
  auto [rc, csv] = run_command(cli + " results " + resp.study_id() + " --format=csv");
  EXPECT_EQ(rc, 0) << csv;
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("run_id,label,tool,gang_angle_deg", 0), 0u) << line;
  EXPECT_NE(line.find("fidelity,seed,model_version"), std::string::npos);
  int n = 0;
  while (std::getline(lines, line)) {
    ++n;
    EXPECT_NE(line.find(",succeeded,"), std::string::npos) << line;
    EXPECT_NE(line.find(",synthetic,11,synthetic-test-double"), std::string::npos) << line;
  }
  EXPECT_EQ(n, 6);
  auto [hrc, hist] = run_command(cli + " history " + res.runs(2).run_id());
  EXPECT_EQ(hrc, 0);
  EXPECT_EQ(std::count(hist.begin(), hist.end(), '\n'), kSamplesPerRun + 1);
  EXPECT_EQ(hist.rfind("step,time_s,tool_travel_m,draft_n", 0), 0u);
  auto [erc, exported] =
      run_command(cli + " export " + res.runs(2).run_id() + " -o " + (dir.path() / "x").string());
  EXPECT_EQ(erc, 0) << exported;
  EXPECT_EQ(slurp(dir.path() / "x" / "history.csv"), hist);
  EXPECT_NE(slurp(dir.path() / "x" / "run.json").find("\"fidelity\": \"synthetic\""),
            std::string::npos);
  // Both of the server's own workers, idle once the study is done (ListWorkers).
  auto [wrc, listed] = run_command(cli + " workers");
  EXPECT_EQ(wrc, 0) << listed;
  for (const char* name : {"local-0", "local-1"}) EXPECT_NE(listed.find(name), std::string::npos) << listed;
  EXPECT_EQ(std::count(listed.begin(), listed.end(), '\n'), 3) << listed;  // header + 2
  EXPECT_NE(listed.find("idle"), std::string::npos) << listed;
  auto [src, status] = run_command(cli + " status " + resp.study_id());
  EXPECT_EQ(src, 0);
  EXPECT_NE(status.find("6/6 done, 0 failed"), std::string::npos) << status;
  auto [jrc, json] = run_command(cli + " results " + resp.study_id() + " --format=json");
  EXPECT_EQ(jrc, 0);
  EXPECT_NE(json.find("\"model_version\": \"synthetic-test-double\""), std::string::npos);
  auto [rrc, rep] =
      run_command(cli + " report " + resp.study_id() + " -o " + (dir.path() / "r.html").string());
  EXPECT_EQ(rrc, 0) << rep;
  // The dashboard's study page as one file (its plots are checked in a browser: tests/dashboard):
  // it opens offline, so it loads nothing, and carries every run as the server stored it.
  const std::string html = slurp(dir.path() / "r.html");
  EXPECT_EQ(html.find("<script src="), std::string::npos);
  EXPECT_EQ(html.find("<link rel=\"stylesheet\" href="), std::string::npos);
  const auto embed = standalone_embed(html);
  ASSERT_TRUE(embed.is_object()) << "the report has no embedded answers";
  const auto& runs = embed.at("answers").at("/api/studies/" + resp.study_id()).at("runs");
  ASSERT_EQ(runs.size(), 6u);
  for (const auto& r : runs)
    EXPECT_EQ(r.at("summary").at("model_version"), "synthetic-test-double") << r.at("run_id");

  // An unreachable server: one line on stderr, non-zero exit.
  auto [urc, un] =
      run_command((build_dir() / "client" / "furrow").string() + " --server=127.0.0.1:1 list");
  EXPECT_NE(urc, 0);
  EXPECT_EQ(std::count(un.begin(), un.end(), '\n'), 1) << un;

  // SIGTERM: the server stops its workers and exits cleanly.
  const int wstatus = server.process().stop(SIGTERM);
  EXPECT_TRUE(WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0) << wstatus;
}

}  // namespace
