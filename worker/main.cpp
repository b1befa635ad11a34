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

#include "furrow/scenarios/tool_kinds.h"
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

using furrow::worker::ContextSetup;
using Stub = v1::WorkerService::Stub;

// The command line, as parsed.
struct Options {
  std::string server =
      std::getenv("FURROW_SERVER") ? std::getenv("FURROW_SERVER") : "127.0.0.1:50551";
  std::string token_file, tls_ca, runner_name = "scenario", bed_cache;
  std::string name = "worker-" + std::to_string(getpid());
  int threads = 0, wait_ms = 5000, max_runs = 0, synthetic_steps = 2000;
  double synthetic_seconds = 1.0, idle_exit_s = 0;
  std::vector<std::string> capabilities = furrow::scenarios::tool_kind_names();  // every kind
  int parent_pid = 0;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--server", o.server, "server address HOST:PORT (env FURROW_SERVER)");
  app.add_option("--token-file", o.token_file,
                 "file holding the worker token (else env FURROW_TOKEN)");
  app.add_option("--tls-ca", o.tls_ca, "PEM CA (or server certificate) to trust: use TLS");
  app.add_option("--name", o.name, "worker name shown in run records");
  app.add_option("--threads", o.threads, "OpenMP threads per run (0: OpenMP default)")
      ->check(CLI::Range(0, 1024));
  app.add_option("--capabilities", o.capabilities, "tool kinds this worker runs")->delimiter(',');
  app.add_option("--bed-cache", o.bed_cache, "directory for prepared soil beds (by content hash)");
  app.add_option("--wait-ms", o.wait_ms, "long-poll time per Lease call")
      ->check(CLI::Range(0, 30000));
  app.add_option("--max-runs", o.max_runs, "exit after this many runs (0: run until stopped)");
  app.add_option("--idle-exit-s", o.idle_exit_s,
                 "exit when no run came for this long (0: never; batch jobs give cores back)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--runner", o.runner_name,
                 "scenario (default: the DEM) or synthetic (TEST DOUBLE for service tests: a "
                 "made-up deterministic force history, results marked fidelity 'synthetic')")
      ->check(CLI::IsMember({"scenario", "synthetic"}));
  app.add_option("--synthetic-steps", o.synthetic_steps, "synthetic runner: steps per run")
      ->check(CLI::Range(1, 100000000));
  app.add_option("--synthetic-seconds", o.synthetic_seconds, "synthetic runner: wall time per run")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--parent-pid", o.parent_pid,
                 "stop (as on SIGTERM) when this process dies: a server's local workers")
      ->check(CLI::Range(1, 1 << 30));
}

// The worker token: the first word of --token-file, else env FURROW_TOKEN (may be empty).
// False (said on stderr) when --token-file holds none.
bool read_token(const Options& o, std::string& token) {
  token = std::getenv("FURROW_TOKEN") ? std::getenv("FURROW_TOKEN") : "";
  if (!o.token_file.empty()) {
    std::ifstream in(o.token_file);
    if (!in || !(in >> token)) {
      std::fprintf(stderr, "furrow-worker: cannot read a token from %s\n", o.token_file.c_str());
      return false;
    }
  }
  return true;
}

// Blocks SIGINT and SIGTERM in the calling thread (and the threads it starts later); returns
// the set for sigwait().
sigset_t block_shutdown_signals() {
  sigset_t sigs;
  sigemptyset(&sigs);
  sigaddset(&sigs, SIGINT);
  sigaddset(&sigs, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &sigs, nullptr);
  return sigs;
}

// --parent-pid: stop with the server. False (said on stderr) when it is gone already.
bool stop_with_parent(int parent_pid) {
  // SIGTERM when the thread that started us exits (the server's main or monitor thread, both
  // alive as long as the server); delivered to the blocked set, so the sigwait of
  // start_signal_thread hands the run back as on any SIGTERM. If the server died before this
  // call, leave at once.
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent_pid) {
    std::fprintf(stderr, "furrow-worker: the server (pid %d) is gone; not starting\n", parent_pid);
    return false;
  }
  return true;
}

// SIGINT or SIGTERM (blocked in `sigs`): set g_stop and cancel the long poll in flight, so the
// current run is handed back and the worker stops.
void start_signal_thread(const sigset_t& sigs) {
  std::thread signals([sigs] {
    int sig = 0;
    sigwait(&sigs, &sig);
    spdlog::info("signal {}: handing back and stopping", sig);
    g_stop = true;
    std::lock_guard lock(g_ctx_mu);
    if (g_lease_ctx) g_lease_ctx->TryCancel();
  });
  signals.detach();
}

// The channel to --server: TLS trusting --tls-ca when given, else plaintext.
std::shared_ptr<grpc::Channel> server_channel(const Options& o) {
  std::shared_ptr<grpc::ChannelCredentials> creds = grpc::InsecureChannelCredentials();
  if (!o.tls_ca.empty()) {
    std::ifstream in(o.tls_ca);
    std::ostringstream s;
    s << in.rdbuf();
    grpc::SslCredentialsOptions opts;
    opts.pem_root_certs = s.str();
    creds = grpc::SslCredentials(opts);
  }
  // Reconnect fast after a server restart: the restarted server grants one lease length of
  // grace, and gRPC's default reconnect backoff (1 s growing to 120 s) would overrun it.
  grpc::ChannelArguments channel_args;
  channel_args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 100);
  channel_args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 1000);
  // A leased run carries its mesh (up to 64 MiB): the contract's message limit, not gRPC's 4 MB.
  channel_args.SetMaxReceiveMessageSize(furrow::spec::kMaxMessageBytes);
  return grpc::CreateCustomChannel(o.server, creds, channel_args);
}

std::unique_ptr<furrow::worker::Runner> make_runner(const Options& o) {
  if (o.runner_name == "synthetic") {
    spdlog::warn("synthetic runner: test double, results are NOT physics");
    return furrow::worker::make_synthetic_runner({o.synthetic_steps, o.synthetic_seconds});
  }
  return furrow::worker::make_scenario_runner({o.bed_cache, o.threads});
}

// One Lease long poll, cancelled by a signal (g_lease_ctx); `lease` has a run or not.
grpc::Status lease_call(const Options& o, Stub& stub, const ContextSetup& setup,
                        v1::LeaseResponse& lease) {
  v1::LeaseRequest req;
  req.set_worker_name(o.name);
  req.set_threads(o.threads);
  for (const auto& c : o.capabilities) req.add_capabilities(c);
  req.set_wait_ms(o.wait_ms);
  grpc::ClientContext ctx;
  setup(ctx);
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(o.wait_ms + 10000));
  {
    std::lock_guard lock(g_ctx_mu);
    g_lease_ctx = &ctx;
  }
  const grpc::Status st = g_stop ? grpc::Status::CANCELLED : stub.Lease(&ctx, req, &lease);
  {
    std::lock_guard lock(g_ctx_mu);
    g_lease_ctx = nullptr;
  }
  return st;
}

// Fails the leased run (retryable: hands it back to the queue), retrying while the server is
// unreachable.
void fail_run(Stub& stub, const ContextSetup& setup, const v1::LeaseResponse& lease,
              const std::string& error, bool retryable) {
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
        return stub.Fail(&c, f, &ack);
      },
      retryable ? 5000 : 60000);
  if (!s.ok()) spdlog::warn("run {}: Fail not accepted: {}", lease.run_id(), s.error_message());
}

// Completes a run whose history the server has stored: uploads its snapshot (when it made one),
// then Complete.
void complete_run(Stub& stub, const ContextSetup& setup, const v1::LeaseResponse& lease,
                  const v1::RunSummary& summary, const furrow::worker::LeaseSession& session,
                  const Sink& sink) {
  v1::CompleteRequest c;
  c.set_lease_token(lease.lease_token());
  *c.mutable_summary() = summary;
  if (!sink.snapshot_data.empty()) {
    const auto up = with_retry(
        [&] {
          return furrow::worker::upload_snapshot(stub, setup, lease.lease_token(),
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
        return stub.Complete(&cc, c, &ack);
      },
      60000);
  if (s.ok()) {
    spdlog::info("run {} completed", lease.run_id());
  } else {
    spdlog::warn("run {}: completion refused: {}", lease.run_id(), s.error_message());
  }
}

// Runs a leased run, streaming its history, and completes, fails or hands it back. False when
// the run ended but its history could not be finished (cancelled or lease lost): then it does
// not count as work done (--idle-exit-s, --max-runs).
bool run_lease(Stub& stub, const ContextSetup& setup, furrow::worker::Runner& runner,
               const v1::LeaseResponse& lease) {
  const auto lease_ms = std::max<std::int64_t>(
      200, lease.lease_deadline_unix_ms() - std::chrono::duration_cast<std::chrono::milliseconds>(
                                                std::chrono::system_clock::now().time_since_epoch())
                                                .count());
  spdlog::info("run {} attempt {}: {}", lease.run_id(), lease.attempt(), lease.spec().label());
  furrow::worker::LeaseSession session(stub, setup, lease,
                                       std::max<std::int64_t>(50, lease_ms / 4));
  Sink sink(session);
  try {
    const v1::RunSummary summary = runner.run(lease.spec(), sink);
    if (!session.finish(60000)) {
      spdlog::warn("run {}: not completed ({})", lease.run_id(),
                   session.cancelled() ? "cancelled" : session.lost_reason());
      return false;
    }
    complete_run(stub, setup, lease, summary, session, sink);
  } catch (const furrow::worker::RunCancelled&) {
    session.abort();
    if (g_stop) {
      fail_run(stub, setup, lease, "worker stopping (signal): run handed back", true);
    } else if (session.cancelled()) {
      spdlog::info("run {} cancelled by the server", lease.run_id());
    } else {
      spdlog::warn("run {}: lease lost: {}", lease.run_id(), session.lost_reason());
    }
  } catch (const std::invalid_argument& e) {
    session.finish(10000);
    fail_run(stub, setup, lease, std::string("invalid run spec: ") + e.what(), false);
  } catch (const std::exception& e) {
    session.finish(10000);
    fail_run(stub, setup, lease, e.what(), false);
  }
  return true;
}

// Leases and runs runs until a signal, --max-runs or --idle-exit-s: 0, or 2 when the server
// refuses the token.
int serve(const Options& o, Stub& stub, const ContextSetup& setup, furrow::worker::Runner& runner) {
  int runs_done = 0;
  int backoff = 100;
  auto last_work = std::chrono::steady_clock::now();
  while (!g_stop) {
    if (o.idle_exit_s > 0 && std::chrono::steady_clock::now() - last_work >
                                 std::chrono::duration<double>(o.idle_exit_s)) {
      spdlog::info("{}: idle for {} s, exiting", o.name, o.idle_exit_s);
      break;
    }
    v1::LeaseResponse lease;
    const grpc::Status st = lease_call(o, stub, setup, lease);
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
    if (!run_lease(stub, setup, runner, lease)) continue;
    last_work = std::chrono::steady_clock::now();
    if (o.max_runs > 0 && ++runs_done >= o.max_runs) break;
  }
  spdlog::info("{} stopped", o.name);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"furrow-worker: runs leased DEM runs for furrow-server"};
  Options o;
  add_options(app, o);
  CLI11_PARSE(app, argc, argv);

  std::string token;
  if (!read_token(o, token)) return 2;
  const sigset_t sigs = block_shutdown_signals();
  if (o.parent_pid > 0 && !stop_with_parent(o.parent_pid)) return 1;
  start_signal_thread(sigs);

  const auto channel = server_channel(o);
  const auto stub = v1::WorkerService::NewStub(channel);
  const ContextSetup setup = [token](grpc::ClientContext& ctx) {
    if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
  };
  const std::unique_ptr<furrow::worker::Runner> runner = make_runner(o);
  spdlog::info("{} serving {} (runner {})", o.name, o.server, o.runner_name);
  return serve(o, *stub, setup, *runner);
}
