// furrow-worker: leases runs from furrow-server, runs them, streams their force histories back
// (docs/service.md). SIGTERM or SIGINT: the current run is handed back (Fail, retryable) and the
// worker exits.
#include <grpcpp/grpcpp.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "furrow/spec/validate.h"
#include "lease_session.h"
#include "runner.h"
#include "snapshot_upload.h"

namespace v1 = furrow::v1;

namespace {

std::atomic<bool> g_stop{false};
std::mutex g_ctx_mu;
grpc::ClientContext* g_lease_ctx = nullptr;  // the long poll in flight, cancelled on SIGTERM

class Sink final : public furrow::worker::RunSink {
 public:
  explicit Sink(furrow::worker::LeaseSession& s) : s_(s) {}
  void progress(double f) override { s_.set_progress(f); }
  void samples(std::vector<v1::HistorySample> samples) override {
    s_.add_samples(std::move(samples));
  }
  bool cancelled() override { return g_stop || s_.cancelled() || s_.lost(); }
  void snapshot(std::string format, std::string data) override {
    snapshot_format = std::move(format);
    snapshot_data = std::move(data);
  }
  std::string snapshot_format, snapshot_data;

 private:
  furrow::worker::LeaseSession& s_;
};

// Retries a unary call while the server is unreachable (restarting), up to `give_up_ms`.
template <class Call>
grpc::Status with_retry(Call call, std::int64_t give_up_ms) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(give_up_ms);
  int backoff = 100;
  while (true) {
    grpc::Status st = call();
    if (st.error_code() != grpc::StatusCode::UNAVAILABLE &&
        st.error_code() != grpc::StatusCode::DEADLINE_EXCEEDED) {
      return st;
    }
    if (std::chrono::steady_clock::now() >= until) return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(backoff));
    backoff = std::min(backoff * 2, 1000);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"furrow-worker: runs leased DEM runs for furrow-server"};
  std::string server =
      std::getenv("FURROW_SERVER") ? std::getenv("FURROW_SERVER") : "127.0.0.1:50551";
  std::string token_file, tls_ca, runner_name = "scenario", bed_cache;
  std::string name = "worker-" + std::to_string(getpid());
  int threads = 0, wait_ms = 5000, max_runs = 0, synthetic_steps = 2000;
  double synthetic_seconds = 1.0, idle_exit_s = 0;
  std::vector<std::string> capabilities = {"disc", "hoe", "blade", "vane", "mesh"};
  app.add_option("--server", server, "server address HOST:PORT (env FURROW_SERVER)");
  app.add_option("--token-file", token_file,
                 "file holding the worker token (else env FURROW_TOKEN)");
  app.add_option("--tls-ca", tls_ca, "PEM CA (or server certificate) to trust: use TLS");
  app.add_option("--name", name, "worker name shown in run records");
  app.add_option("--threads", threads, "OpenMP threads per run (0: OpenMP default)")
      ->check(CLI::Range(0, 1024));
  app.add_option("--capabilities", capabilities, "tool kinds this worker runs")->delimiter(',');
  app.add_option("--bed-cache", bed_cache, "directory for prepared soil beds (by content hash)");
  app.add_option("--wait-ms", wait_ms, "long-poll time per Lease call")
      ->check(CLI::Range(0, 30000));
  app.add_option("--max-runs", max_runs, "exit after this many runs (0: run until stopped)");
  app.add_option("--idle-exit-s", idle_exit_s,
                 "exit when no run came for this long (0: never; batch jobs give cores back)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--runner", runner_name,
                 "scenario (default: the DEM) or synthetic (TEST DOUBLE for service tests: a "
                 "made-up deterministic force history, results marked fidelity 'synthetic')")
      ->check(CLI::IsMember({"scenario", "synthetic"}));
  app.add_option("--synthetic-steps", synthetic_steps, "synthetic runner: steps per run")
      ->check(CLI::Range(1, 100000000));
  app.add_option("--synthetic-seconds", synthetic_seconds, "synthetic runner: wall time per run")
      ->check(CLI::Range(0.0, 3600.0));
  int parent_pid = 0;
  app.add_option("--parent-pid", parent_pid,
                 "stop (as on SIGTERM) when this process dies: a server's local workers")
      ->check(CLI::Range(1, 1 << 30));
  CLI11_PARSE(app, argc, argv);

  std::string token = std::getenv("FURROW_TOKEN") ? std::getenv("FURROW_TOKEN") : "";
  if (!token_file.empty()) {
    std::ifstream in(token_file);
    if (!in || !(in >> token)) {
      std::fprintf(stderr, "furrow-worker: cannot read a token from %s\n", token_file.c_str());
      return 2;
    }
  }

  sigset_t sigs;
  sigemptyset(&sigs);
  sigaddset(&sigs, SIGINT);
  sigaddset(&sigs, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &sigs, nullptr);
  if (parent_pid > 0) {
    // SIGTERM when the thread that started us exits (the server's main or monitor thread, both
    // alive as long as the server); delivered to the blocked set, so the sigwait below hands
    // the run back as on any SIGTERM. If the server died before this call, leave at once.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent_pid) {
      std::fprintf(stderr, "furrow-worker: the server (pid %d) is gone; not starting\n",
                   parent_pid);
      return 1;
    }
  }
  std::thread signals([&] {
    int sig = 0;
    sigwait(&sigs, &sig);
    spdlog::info("signal {}: handing back and stopping", sig);
    g_stop = true;
    std::lock_guard lock(g_ctx_mu);
    if (g_lease_ctx) g_lease_ctx->TryCancel();
  });
  signals.detach();

  std::shared_ptr<grpc::ChannelCredentials> creds = grpc::InsecureChannelCredentials();
  if (!tls_ca.empty()) {
    std::ifstream in(tls_ca);
    std::ostringstream s;
    s << in.rdbuf();
    grpc::SslCredentialsOptions o;
    o.pem_root_certs = s.str();
    creds = grpc::SslCredentials(o);
  }
  // Reconnect fast after a server restart: the restarted server grants one lease length of
  // grace, and gRPC's default reconnect backoff (1 s growing to 120 s) would overrun it.
  grpc::ChannelArguments channel_args;
  channel_args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 100);
  channel_args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 1000);
  // A leased run carries its mesh (up to 64 MiB): the contract's message limit, not gRPC's 4 MB.
  channel_args.SetMaxReceiveMessageSize(furrow::spec::kMaxMessageBytes);
  auto channel = grpc::CreateCustomChannel(server, creds, channel_args);
  auto stub = v1::WorkerService::NewStub(channel);
  auto setup = [token](grpc::ClientContext& ctx) {
    if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
  };

  std::unique_ptr<furrow::worker::Runner> runner;
  if (runner_name == "synthetic") {
    spdlog::warn("synthetic runner: test double, results are NOT physics");
    runner = furrow::worker::make_synthetic_runner({synthetic_steps, synthetic_seconds});
  } else {
    runner = furrow::worker::make_scenario_runner({bed_cache, threads});
  }
  spdlog::info("{} serving {} (runner {})", name, server, runner_name);

  int runs_done = 0;
  int backoff = 100;
  auto last_work = std::chrono::steady_clock::now();
  while (!g_stop) {
    if (idle_exit_s > 0 &&
        std::chrono::steady_clock::now() - last_work > std::chrono::duration<double>(idle_exit_s)) {
      spdlog::info("{}: idle for {} s, exiting", name, idle_exit_s);
      break;
    }
    v1::LeaseRequest req;
    req.set_worker_name(name);
    req.set_threads(threads);
    for (const auto& c : capabilities) req.add_capabilities(c);
    req.set_wait_ms(wait_ms);
    v1::LeaseResponse lease;
    grpc::ClientContext ctx;
    setup(ctx);
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(wait_ms + 10000));
    {
      std::lock_guard lock(g_ctx_mu);
      g_lease_ctx = &ctx;
    }
    const grpc::Status st = g_stop ? grpc::Status::CANCELLED : stub->Lease(&ctx, req, &lease);
    {
      std::lock_guard lock(g_ctx_mu);
      g_lease_ctx = nullptr;
    }
    if (g_stop) break;
    if (!st.ok()) {
      if (st.error_code() == grpc::StatusCode::UNAUTHENTICATED ||
          st.error_code() == grpc::StatusCode::PERMISSION_DENIED) {
        std::fprintf(stderr, "furrow-worker: %s\n", st.error_message().c_str());
        return 2;
      }
      spdlog::debug("lease failed: {}", st.error_message());
      std::this_thread::sleep_for(std::chrono::milliseconds(backoff));
      backoff = std::min(backoff * 2, 2000);
      continue;
    }
    backoff = 100;
    if (!lease.has_run()) continue;
    last_work = std::chrono::steady_clock::now();

    const auto lease_ms =
        std::max<std::int64_t>(200, lease.lease_deadline_unix_ms() -
                                        std::chrono::duration_cast<std::chrono::milliseconds>(
                                            std::chrono::system_clock::now().time_since_epoch())
                                            .count());
    spdlog::info("run {} attempt {}: {}", lease.run_id(), lease.attempt(), lease.spec().label());
    furrow::worker::LeaseSession session(*stub, setup, lease,
                                         std::max<std::int64_t>(50, lease_ms / 4));
    Sink sink(session);
    const auto fail = [&](const std::string& error, bool retryable) {
      v1::FailRequest f;
      f.set_lease_token(lease.lease_token());
      f.set_error(error);
      f.set_retryable(retryable);
      v1::Ack ack;
      const auto s = with_retry(
          [&] {
            grpc::ClientContext c;
            setup(c);
            c.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
            return stub->Fail(&c, f, &ack);
          },
          retryable ? 5000 : 60000);
      if (!s.ok()) spdlog::warn("run {}: Fail not accepted: {}", lease.run_id(), s.error_message());
    };
    try {
      const v1::RunSummary summary = runner->run(lease.spec(), sink);
      if (!session.finish(60000)) {
        spdlog::warn("run {}: not completed ({})", lease.run_id(),
                     session.cancelled() ? "cancelled" : session.lost_reason());
        continue;
      }
      v1::CompleteRequest c;
      c.set_lease_token(lease.lease_token());
      *c.mutable_summary() = summary;
      if (!sink.snapshot_data.empty()) {
        const auto up = with_retry(
            [&] {
              return furrow::worker::upload_snapshot(*stub, setup, lease.lease_token(),
                                                     sink.snapshot_format, sink.snapshot_data);
            },
            60000);
        if (up.ok()) {
          c.mutable_summary()->set_has_snapshot(true);
          spdlog::info("run {}: snapshot uploaded ({} bytes)", lease.run_id(),
                       sink.snapshot_data.size());
        } else {
          // The run's measurements stand without it; export says the snapshot is missing.
          spdlog::warn("run {}: snapshot not stored: {}", lease.run_id(), up.error_message());
        }
      }
      c.set_chunks(session.chunks());
      v1::Ack ack;
      const auto s = with_retry(
          [&] {
            grpc::ClientContext cc;
            setup(cc);
            cc.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
            return stub->Complete(&cc, c, &ack);
          },
          60000);
      if (s.ok()) {
        spdlog::info("run {} completed", lease.run_id());
      } else {
        spdlog::warn("run {}: completion refused: {}", lease.run_id(), s.error_message());
      }
    } catch (const furrow::worker::RunCancelled&) {
      session.abort();
      if (g_stop) {
        fail("worker stopping (signal): run handed back", true);
      } else if (session.cancelled()) {
        spdlog::info("run {} cancelled by the server", lease.run_id());
      } else {
        spdlog::warn("run {}: lease lost: {}", lease.run_id(), session.lost_reason());
      }
    } catch (const std::invalid_argument& e) {
      session.finish(10000);
      fail(std::string("invalid run spec: ") + e.what(), false);
    } catch (const std::exception& e) {
      session.finish(10000);
      fail(e.what(), false);
    }
    last_work = std::chrono::steady_clock::now();
    if (max_runs > 0 && ++runs_done >= max_runs) break;
  }
  spdlog::info("{} stopped", name);
  return 0;
}
