// Crashes: kill -9 of a worker in mid-run, and kill -9 of the server in mid-study. Nothing is
// lost and nothing is stored twice: every run ends succeeded with exactly one attempt's history.
#include <sqlite3.h>

#include "harness.h"

namespace {

using namespace furrow::test;
namespace v1 = furrow::v1;

constexpr int kSamplesPerRun = 2000 / 10;  // synthetic runner: 2000 steps, a sample every 10

// (samples, distinct attempts, distinct steps) stored for one run.
struct Stored {
  int samples = 0, attempts = 0, steps = 0;
};
Stored stored(const std::filesystem::path& db_path, const std::string& run_id) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db,
                     "SELECT COUNT(*), COUNT(DISTINCT attempt), COUNT(DISTINCT step) "
                     "FROM history_samples WHERE run_id = ?",
                     -1, &st, nullptr);
  sqlite3_bind_text(st, 1, run_id.c_str(), -1, SQLITE_TRANSIENT);
  Stored s;
  if (sqlite3_step(st) == SQLITE_ROW) {
    s = {sqlite3_column_int(st, 0), sqlite3_column_int(st, 1), sqlite3_column_int(st, 2)};
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return s;
}

int count(const std::filesystem::path& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr);
  const int n = sqlite3_step(st) == SQLITE_ROW ? sqlite3_column_int(st, 0) : -1;
  sqlite3_finalize(st);
  sqlite3_close(db);
  return n;
}

std::string submit(v1::StudyService::Stub& stub, const v1::StudySpec& spec) {
  v1::SubmitStudyRequest req;
  *req.mutable_spec() = spec;
  v1::SubmitStudyResponse resp;
  grpc::ClientContext ctx;
  with_token(ctx, "");
  const auto st = stub.SubmitStudy(&ctx, req, &resp);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return resp.study_id();
}

v1::Run get_run(v1::StudyService::Stub& stub, const std::string& study_id, int index) {
  grpc::ClientContext ctx;
  with_token(ctx, "");
  v1::GetResultsRequest r;
  r.set_study_id(study_id);
  v1::GetResultsResponse res;
  if (!stub.GetResults(&ctx, r, &res).ok() || res.runs_size() <= index) return {};
  return res.runs(index);
}

TEST(ServiceCrash, WorkerKilledMidRunIsFinishedByAnotherWithOneAttemptsHistory) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=1"});
  auto stub = v1::StudyService::NewStub(server.channel());
  const std::string id = submit(*stub, small_sweep(1));
  EXPECT_EQ(get_run(*stub, id, 0).started_unix_ms(), 0);  // queued: never leased
  Process a(synthetic_worker(server.address(), "doomed", 3.0), dir.path() / "a.log");
  // Wait until the run is well under way (its history partly stored), then kill -9.
  ASSERT_TRUE(wait_for([&] { return get_run(*stub, id, 0).progress() > 0.3; }, 10)) << a.log();
  const v1::Run running = get_run(*stub, id, 0);
  const std::string run_id = running.run_id();
  EXPECT_GT(running.started_unix_ms(), 0);
  EXPECT_EQ(running.finished_unix_ms(), 0);
  EXPECT_GT(stored(server.db(), run_id).samples, 0);
  a.stop(SIGKILL);
  Process b(synthetic_worker(server.address(), "rescuer", 0.5), dir.path() / "b.log");
  const auto st = wait_study(*stub, id, 20);
  EXPECT_EQ(st.state(), v1::STUDY_STATE_SUCCEEDED) << server.process().log();
  const auto run = get_run(*stub, id, 0);
  EXPECT_EQ(run.attempts(), 2);
  EXPECT_EQ(run.worker(), "rescuer");
  // The times are the second attempt's: leased after the first lease expired, then finished.
  EXPECT_GT(run.started_unix_ms(), running.started_unix_ms());
  EXPECT_GE(run.finished_unix_ms(), run.started_unix_ms());
  const Stored s = stored(server.db(), run_id);
  EXPECT_EQ(s.samples, kSamplesPerRun);
  EXPECT_EQ(s.attempts, 1);
  EXPECT_EQ(s.steps, kSamplesPerRun);
}

TEST(ServiceCrash, SigtermHandsTheRunBackAndCancelStopsARunningWorker) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=1", "--max-attempts=1"});
  auto stub = v1::StudyService::NewStub(server.channel());
  const std::string id = submit(*stub, small_sweep(1));
  Process a(synthetic_worker(server.address(), "leaving", 3.0), dir.path() / "a.log");
  ASSERT_TRUE(wait_for([&] { return get_run(*stub, id, 0).progress() > 0.2; }, 10)) << a.log();
  const auto t0 = std::chrono::steady_clock::now();
  const int status = a.stop(SIGTERM);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
  // Handed back, not lost: queued again at once, and (with --max-attempts=1) not failed.
  const auto back = get_run(*stub, id, 0);
  EXPECT_EQ(back.state(), v1::RUN_STATE_QUEUED) << back.error();
  Process b(synthetic_worker(server.address(), "staying", 0.5), dir.path() / "b.log");
  EXPECT_EQ(wait_study(*stub, id, 20).state(), v1::STUDY_STATE_SUCCEEDED);
  EXPECT_EQ(stored(server.db(), id + "-r0").attempts, 1);

  // Cancel a study while a real worker runs it: the worker stops the run.
  b.stop(SIGTERM);
  const std::string slow = submit(*stub, small_sweep(1));
  Process c(synthetic_worker(server.address(), "second", 3.0), dir.path() / "c.log");
  ASSERT_TRUE(wait_for([&] { return get_run(*stub, slow, 0).progress() > 0.1; }, 10));
  {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::CancelStudyRequest req;
    req.set_study_id(slow);
    v1::CancelStudyResponse resp;
    ASSERT_TRUE(stub->CancelStudy(&ctx, req, &resp).ok());
  }
  EXPECT_EQ(wait_study(*stub, slow, 5).state(), v1::STUDY_STATE_CANCELLED);
  // Within a heartbeat (lease / 4 = 0.25 s) plus a sample period, far less than the 3 s run.
  EXPECT_TRUE(
      wait_for([&] { return c.log().find("cancelled by the server") != std::string::npos; }, 1.5))
      << c.log();
  EXPECT_EQ(count(server.db(), "SELECT COUNT(*) FROM summaries WHERE run_id = '" + slow + "-r0'"),
            0);
}

TEST(ServiceCrash, ServerKilledMidStudyRestartsAndNothingIsLostOrDuplicated) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=2"});
  auto stub = v1::StudyService::NewStub(server.channel());
  const std::string id = submit(*stub, small_sweep(6));
  // Workers outlive the server: they keep running, reconnect and resume their streams.
  Process w1(synthetic_worker(server.address(), "w1", 1.0), dir.path() / "w1.log");
  Process w2(synthetic_worker(server.address(), "w2", 1.0), dir.path() / "w2.log");
  ASSERT_TRUE(wait_for(
      [&] {
        const std::string runs_in = "SELECT COUNT(*) FROM runs WHERE state = ";
        return count(server.db(), runs_in + std::to_string(v1::RUN_STATE_SUCCEEDED)) >= 1 &&
               count(server.db(), runs_in + std::to_string(v1::RUN_STATE_LEASED)) >= 1;
      },
      15));
  const int port = server.port();
  server.process().stop(SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  server.start(port);  // same file, same address
  auto stub2 = v1::StudyService::NewStub(server.channel());
  const auto st = wait_study(*stub2, id, 30);
  ASSERT_EQ(st.state(), v1::STUDY_STATE_SUCCEEDED) << server.process().log();
  EXPECT_EQ(st.runs_total(), 6);
  EXPECT_EQ(count(server.db(), "SELECT COUNT(*) FROM runs"), 6);
  EXPECT_EQ(count(server.db(), "SELECT COUNT(*) FROM summaries"), 6);
  EXPECT_EQ(count(server.db(), "SELECT COUNT(*) FROM studies"), 1);
  for (int i = 0; i < 6; ++i) {
    const Stored s = stored(server.db(), id + "-r" + std::to_string(i));
    EXPECT_EQ(s.samples, kSamplesPerRun) << "run " << i;
    EXPECT_EQ(s.attempts, 1) << "run " << i;
    EXPECT_EQ(s.steps, kSamplesPerRun) << "run " << i;
  }
}

}  // namespace

namespace {

// The live (not zombie) processes whose parent is `parent`, from /proc.
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    // pid (comm) state ppid ...: comm may hold spaces, so read after the last ')'.
    std::istringstream rest(line.substr(line.rfind(')') + 1));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && state != 'Z') out.push_back(std::stoi(name));
  }
  return out;
}

// Whether `pid` is gone (or a zombie nobody has reaped yet: it runs no more).
bool gone(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;
  return line.substr(line.rfind(')') + 2, 1) == "Z";
}

}  // namespace

// A server's local workers die with it, kill -9 included (issue 17: after five server restarts
// twelve worker processes were running, the killed servers' workers re-parented to init and
// still leasing): each restart finds only the workers it started.
TEST(ServiceCrash, LocalWorkersDieWithTheirServerKilledHard) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=2", "--workers=2", "--worker-arg=--runner=synthetic",
                             "--worker-arg=--synthetic-seconds=5"});
  std::vector<pid_t> workers;
  ASSERT_TRUE(wait_for(
      [&] {
        workers = children_of(server.process().pid());
        return workers.size() == 2;
      },
      10));
  const int port = server.port();
  server.process().stop(SIGKILL);
  for (pid_t w : workers) EXPECT_TRUE(wait_for([&] { return gone(w); }, 10)) << "worker " << w;
  server.start(port);
  std::vector<pid_t> second;
  ASSERT_TRUE(wait_for(
      [&] {
        second = children_of(server.process().pid());
        return second.size() == 2;
      },
      10));
  for (pid_t w : workers) EXPECT_TRUE(gone(w)) << "a first server's worker is still running";
  server.process().stop(SIGTERM);
  for (pid_t w : second) EXPECT_TRUE(wait_for([&] { return gone(w); }, 10)) << "worker " << w;
}
