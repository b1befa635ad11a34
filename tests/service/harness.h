#pragma once
// Real processes on loopback for the service tests: furrow-server and furrow-worker started with
// posix_spawn from the build tree (FURROW_BUILD_DIR), output to log files, stopped by pid.
#include <fcntl.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "furrow/spec/validate.h"
#include "furrow/v1/dataset_service.grpc.pb.h"
#include "furrow/v1/study_service.grpc.pb.h"
#include "furrow/v1/worker_service.grpc.pb.h"

extern char** environ;

namespace furrow::test {

inline std::filesystem::path build_dir() {
  const char* b = std::getenv("FURROW_BUILD_DIR");
  return b ? std::filesystem::path(b) : std::filesystem::current_path();
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh directory per test, removed at the end when the test passed.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/furrow-test-XXXXXX";
    path_ = mkdtemp(tmpl);
  }
  ~TempDir() {
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(path_);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

class Process {
 public:
  Process() = default;
  Process(const std::vector<std::string>& argv, const std::filesystem::path& log,
          const std::vector<std::string>& extra_env = {}) {
    start(argv, log, extra_env);
  }
  ~Process() { stop(SIGKILL); }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  void start(const std::vector<std::string>& argv, const std::filesystem::path& log,
             const std::vector<std::string>& extra_env = {}) {
    log_ = log;
    std::vector<std::string> a = argv;
    std::vector<char*> av;
    for (auto& s : a) av.push_back(s.data());
    av.push_back(nullptr);
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e) env.emplace_back(*e);
    env.insert(env.end(), extra_env.begin(), extra_env.end());
    std::vector<char*> ev;
    for (auto& s : env) ev.push_back(s.data());
    ev.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    const int rc = posix_spawn(&pid_, a[0].c_str(), &fa, nullptr, av.data(), ev.data());
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw std::runtime_error("cannot start " + a[0]);
  }
  pid_t pid() const { return pid_; }
  // Sends `sig` and reaps the process; returns its wait status.
  int stop(int sig) {
    if (pid_ <= 0) return 0;
    kill(pid_, sig);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    return waitpid(pid_, &status, WNOHANG) == 0;
  }
  std::string log() const { return slurp(log_); }

 private:
  pid_t pid_ = -1;
  std::filesystem::path log_;
};

inline bool wait_for(const std::function<bool()>& cond, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return cond();
}

// furrow-server on an ephemeral port (or a given one, for restarts on the same address).
class Server {
 public:
  Server(const std::filesystem::path& dir, std::vector<std::string> args, int port = 0)
      : dir_(dir), args_(std::move(args)) {
    start(port);
  }
  void start(int port) {
    std::vector<std::string> argv = {(build_dir() / "server" / "furrow-server").string(),
                                     "--db=" + (dir_ / "furrow.db").string(),
                                     "--port=" + std::to_string(port)};
    argv.insert(argv.end(), args_.begin(), args_.end());
    const auto log = dir_ / ("server-" + std::to_string(++starts_) + ".log");
    proc_.start(argv, log);
    port_ = 0;
    const bool up = wait_for(
        [&] {
          const std::string text = slurp(log);
          const auto at = text.find("listening on 127.0.0.1:");
          if (at == std::string::npos) return false;
          port_ = std::stoi(text.substr(at + 23));
          return true;
        },
        10);
    if (!up) throw std::runtime_error("server did not start: " + slurp(log));
  }
  // The arguments of the next start (a restart with other flags).
  void set_args(std::vector<std::string> args) { args_ = std::move(args); }
  int port() const { return port_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  Process& process() { return proc_; }
  // A client as the CLI is one: the contract's message limit, not gRPC's 4 MB default.
  std::shared_ptr<grpc::Channel> channel() const {
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(furrow::spec::kMaxMessageBytes);
    return grpc::CreateCustomChannel(address(), grpc::InsecureChannelCredentials(), args);
  }
  std::filesystem::path db() const { return dir_ / "furrow.db"; }

 private:
  std::filesystem::path dir_;
  std::vector<std::string> args_;
  Process proc_;
  int port_ = 0;
  int starts_ = 0;
};

inline std::vector<std::string> synthetic_worker(const std::string& address,
                                                 const std::string& name, double seconds) {
  return {(build_dir() / "worker" / "furrow-worker").string(),
          "--server=" + address,
          "--name=" + name,
          "--runner=synthetic",
          "--synthetic-steps=2000",
          "--synthetic-seconds=" + std::to_string(seconds),
          "--wait-ms=500"};
}

// A raw Lease request as a worker that runs every tool kind sends it (the server refuses a lease
// that names no capabilities).
inline furrow::v1::LeaseRequest any_tool_lease() {
  furrow::v1::LeaseRequest r;
  for (const char* kind : {"disc", "hoe", "blade", "vane", "mesh"}) r.add_capabilities(kind);
  return r;
}

inline void with_token(grpc::ClientContext& ctx, const std::string& token);

// One Lease call as a worker named `name` that runs every tool kind, waiting up to 2 s.
inline furrow::v1::LeaseResponse lease_one(furrow::v1::WorkerService::Stub& workers,
                                           const std::string& name) {
  grpc::ClientContext ctx;
  with_token(ctx, "");
  furrow::v1::LeaseRequest req = any_tool_lease();
  req.set_worker_name(name);
  req.set_wait_ms(2000);
  furrow::v1::LeaseResponse r;
  EXPECT_TRUE(workers.Lease(&ctx, req, &r).ok());
  return r;
}

// Streams one history chunk (sequence 0) on a lease, as a worker's Report does; OK when stored.
inline grpc::Status send_history_chunk(furrow::v1::WorkerService::Stub& workers,
                                       const std::string& lease_token,
                                       const std::vector<furrow::v1::HistorySample>& samples) {
  grpc::ClientContext ctx;
  with_token(ctx, "");
  auto stream = workers.Report(&ctx);
  furrow::v1::WorkerReport chunk;
  chunk.set_lease_token(lease_token);
  chunk.mutable_chunk()->set_sequence(0);
  for (const auto& h : samples) *chunk.mutable_chunk()->add_samples() = h;
  stream->Write(chunk);
  stream->WritesDone();
  furrow::v1::ServerDirective d;
  while (stream->Read(&d)) {
  }
  return stream->Finish();
}

inline void with_token(grpc::ClientContext& ctx, const std::string& token) {
  if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
}

// Runs a command, returns (exit code, stdout+stderr).
inline std::pair<int, std::string> run_command(const std::string& cmd) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// A small synthetic-friendly sweep: `runs` gang angles at the test fidelity.
inline furrow::v1::StudySpec small_sweep(int runs) {
  furrow::v1::StudySpec s;
  s.set_name("service test sweep");
  s.set_kind(furrow::v1::STUDY_KIND_SWEEP);
  s.set_fidelity(furrow::v1::FIDELITY_TEST);
  s.set_seed(11);
  s.mutable_soil()->set_preset("sandy_loam");
  s.add_tools()->mutable_disc();
  s.mutable_grid()->mutable_base()->set_depth_m(0.0375);
  s.mutable_grid()->mutable_base()->set_speed_m_s(2.22);
  for (int i = 0; i < runs; ++i) s.mutable_grid()->add_gang_angle_deg(5.0 * i);
  s.mutable_measure()->set_history_every_n_steps(10);
  return s;
}

inline furrow::v1::Study wait_study(furrow::v1::StudyService::Stub& stub, const std::string& id,
                                    double seconds, const std::string& token = "") {
  furrow::v1::Study st;
  wait_for(
      [&] {
        grpc::ClientContext ctx;
        with_token(ctx, token);
        furrow::v1::GetStudyRequest req;
        req.set_study_id(id);
        if (!stub.GetStudy(&ctx, req, &st).ok()) return false;
        return st.state() == furrow::v1::STUDY_STATE_SUCCEEDED ||
               st.state() == furrow::v1::STUDY_STATE_FAILED ||
               st.state() == furrow::v1::STUDY_STATE_CANCELLED;
      },
      seconds);
  return st;
}

}  // namespace furrow::test
