// furrow-server: the gRPC front of the durable study queue (docs/service.md).
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "furrow/dem/version.h"
#include "furrow/spec/validate.h"
#include "local_workers.h"
#include "loop_orchestrator.h"
#include "services.h"

namespace {

using furrow::server::Auth;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool is_loopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1" || host == "[::1]";
}

// The command line, as parsed (with --listen HOST:PORT split by split_listen).
struct Options {
  std::string db_path = "furrow-data/furrow.db";
  std::string host = "127.0.0.1";
  int port = 50551;
  std::string tokens_path, tls_cert, tls_key, worker_binary, bed_cache;
  double lease_s = 30;
  int max_attempts = 3, max_handbacks = 20, workers = 0;
  size_t watch_buffer = 1024;
  std::vector<std::string> worker_args;
  bool open_remote = false;
  bool plaintext_remote = false;
  bool no_run_reuse = false;
  std::string reuse_model_version;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--db", o.db_path, "SQLite file (created with its directory)");
  app.add_option("--listen", o.host,
                 "address to bind, HOST or HOST:PORT (default 127.0.0.1, loopback only)");
  app.add_option("--port", o.port, "port; 0 picks a free one (printed as 'listening on HOST:PORT')")
      ->check(CLI::Range(0, 65535));
  app.add_option("--tokens", o.tokens_path,
                 "token file, lines 'TOKEN ROLE [NAME]' with roles client, worker, admin; "
                 "without it the server is open (loopback only)");
  app.add_option("--tls-cert", o.tls_cert, "PEM certificate chain (TLS with --tls-key)");
  app.add_option("--tls-key", o.tls_key, "PEM private key");
  app.add_option("--lease-seconds", o.lease_s, "lease length, renewed by each heartbeat")
      ->check(CLI::Range(0.2, 3600.0));
  app.add_option("--max-attempts", o.max_attempts, "lost leases before a run fails")
      ->check(CLI::Range(1, 100));
  app.add_option("--max-handbacks", o.max_handbacks,
                 "hand-backs (a worker's retryable failure, e.g. on SIGTERM) before a run fails")
      ->check(CLI::Range(1, 10000));
  app.add_option("--workers", o.workers, "local furrow-worker processes to start")
      ->check(CLI::Range(0, 256));
  app.add_option("--worker-binary", o.worker_binary, "default: furrow-worker next to this binary");
  app.add_option("--bed-cache", o.bed_cache, "bed cache directory for local workers");
  app.add_option("--worker-arg", o.worker_args, "extra argument for local workers (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--watch-buffer", o.watch_buffer,
                 "events buffered per watcher before it is dropped")
      ->check(CLI::Range(8, 1000000));
  app.add_flag("--no-run-reuse", o.no_run_reuse,
               "simulate every run, even one whose physics and model version match a stored "
               "succeeded run (by default such a run is completed from the store at once: "
               "docs/service.md, \"Run reuse\"); for benchmarks and determinism checks");
  app.add_option("--reuse-model-version", o.reuse_model_version,
                 "the model version a stored result must carry to be reused (default: this "
                 "build's, " + std::string(furrow::dem::model_version()) +
                     "); for workers of another build")
      ->check([](const std::string& v) { return v.empty() ? "must not be empty" : ""; });
  app.add_flag("--insecure-open-remote", o.open_remote,
               "allow open mode (no tokens) on a non-loopback address");
  app.add_flag("--insecure-plaintext-remote", o.plaintext_remote,
               "allow tokens over plaintext (no --tls-cert) on a non-loopback address");
}

// --listen HOST:PORT (IPv6 as [::1]:PORT) sets the port too. False (said on stderr) on a bad port.
bool split_listen(Options& o) {
  std::string& host = o.host;
  if (const auto colon = host.rfind(':');
      colon != std::string::npos &&
      (host[0] == '[' ? host[colon - 1] == ']' : host.find(':') == colon)) {
    try {
      o.port = std::stoi(host.substr(colon + 1));
    } catch (const std::exception&) {
      std::fprintf(stderr, "furrow-server: --listen %s: bad port\n", host.c_str());
      return false;
    }
    host = host.substr(0, colon);
    if (host.size() > 1 && host[0] == '[') host = host.substr(1, host.size() - 2);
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

// The token file's authentication, after refusing the unsafe combinations of it with the
// address (throws with the reason).
Auth checked_auth(const Options& o) {
  Auth auth = o.tokens_path.empty() ? Auth() : Auth::from_file(o.tokens_path);
  if (auth.open() && !is_loopback(o.host) && !o.open_remote) {
    throw std::runtime_error("refusing open mode (no --tokens) on non-loopback address " + o.host +
                             "; give --tokens or --insecure-open-remote");
  }
  // Bearer tokens in the clear on a network address can be read by anyone on the path.
  if (!auth.open() && o.tls_cert.empty() && !is_loopback(o.host)) {
    if (!o.plaintext_remote) {
      throw std::runtime_error("refusing plaintext on non-loopback address " + o.host +
                               ": the tokens would cross the network in the clear; give "
                               "--tls-cert and --tls-key, or --insecure-plaintext-remote");
    }
    spdlog::warn(
        "plaintext on non-loopback address {} (--insecure-plaintext-remote): bearer "
        "tokens cross the network in the clear",
        o.host);
  }
  // Checked here, before any thread starts: thrown once the reaper runs, the error aborted the
  // server (std::terminate on the joinable thread) without printing this message.
  if (o.workers > 0 && !auth.open() && auth.worker_token().empty()) {
    throw std::runtime_error("--workers needs a worker or admin token in the token file");
  }
  return auth;
}

// TLS with --tls-cert and --tls-key (both or neither), else plaintext.
std::shared_ptr<grpc::ServerCredentials> server_credentials(const Options& o) {
  if (o.tls_cert.empty() && o.tls_key.empty()) return grpc::InsecureServerCredentials();
  if (o.tls_cert.empty() || o.tls_key.empty()) {
    throw std::runtime_error("TLS needs both --tls-cert and --tls-key");
  }
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back({read_file(o.tls_key), read_file(o.tls_cert)});
  return grpc::SslServerCredentials(ssl);
}

// Binds the port and starts the services; sets `bound` to the port bound (the one picked for
// --port 0), prints it and logs how the server runs.
std::unique_ptr<grpc::Server> start_server(const Options& o, const Auth& auth,
                                           const std::vector<grpc::Service*>& services,
                                           int& bound) {
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  // Stated in docs/service.md: a study with a 64 MiB mesh fits; gRPC's default (4 MB) does not.
  builder.SetMaxReceiveMessageSize(furrow::spec::kMaxMessageBytes);
  const std::shared_ptr<grpc::ServerCredentials> creds = server_credentials(o);
  bound = 0;
  const std::string& host = o.host;
  const std::string addr = (host.find(':') != std::string::npos && host[0] != '[')
                               ? "[" + host + "]:" + std::to_string(o.port)
                               : host + ":" + std::to_string(o.port);
  builder.AddListeningPort(addr, creds, &bound);
  for (grpc::Service* s : services) builder.RegisterService(s);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || bound == 0) throw std::runtime_error("cannot listen on " + addr);
  std::printf("listening on %s:%d\n", host.c_str(), bound);
  std::fflush(stdout);
  spdlog::info("furrow-server on {}:{} ({}, {}, db {}, lease {} s, run reuse {})", host, bound,
               auth.open() ? "open mode" : "token auth", o.tls_cert.empty() ? "plaintext" : "TLS",
               o.db_path, o.lease_s,
               o.no_run_reuse ? std::string("off")
                              : "on for " + (o.reuse_model_version.empty()
                                                 ? std::string(furrow::dem::model_version())
                                                 : o.reuse_model_version));
  return server;
}

// The reaper: expired leases go back to the queue (or fail after max_attempts). Runs until
// shared.stopping.
std::thread start_reaper(furrow::server::Scheduler& scheduler, furrow::server::Shared& shared,
                         double lease_s) {
  return std::thread([&scheduler, &shared, lease_s] {
    const auto period = std::chrono::milliseconds(
        std::clamp<std::int64_t>(static_cast<std::int64_t>(lease_s * 1000 / 10), 50, 1000));
    while (!shared.stopping) {
      std::this_thread::sleep_for(period);
      try {
        const auto ids = scheduler.expire_leases();
        for (const auto& id : ids) {
          spdlog::warn("lease of run {} expired", id);
          shared.publish_run(id, true);
        }
        if (!ids.empty()) shared.work_changed();
      } catch (const std::exception& e) {
        spdlog::error("reaper: {}", e.what());
      }
    }
  });
}

// --worker-binary, else furrow-worker of the build tree (../worker/), else next to this binary.
std::string worker_binary(const Options& o) {
  if (!o.worker_binary.empty()) return o.worker_binary;
  std::string binary =
      (std::filesystem::read_symlink("/proc/self/exe").parent_path().parent_path() / "worker" /
       "furrow-worker")
          .string();
  if (!std::filesystem::exists(binary)) {
    binary =
        (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "furrow-worker").string();
  }
  return binary;
}

// The local workers' command line: this server on `bound`, its TLS certificate to trust, the
// bed cache, a share of the cores, then the --worker-arg arguments.
std::vector<std::string> local_worker_args(const Options& o, int bound) {
  std::vector<std::string> args = {"--server=127.0.0.1:" + std::to_string(bound)};
  if (!o.tls_cert.empty()) args.push_back("--tls-ca=" + o.tls_cert);
  if (!o.bed_cache.empty()) args.push_back("--bed-cache=" + o.bed_cache);
  // Share the cores between the local workers: N workers with the OpenMP default of one
  // thread per core each would oversubscribe the machine N times. A --worker-arg --threads
  // of the user's replaces the share (given twice, the worker would refuse to start).
  const bool threads_given = std::any_of(
      o.worker_args.begin(), o.worker_args.end(),
      [](const std::string& a) { return a == "--threads" || a.rfind("--threads=", 0) == 0; });
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  if (!threads_given)
    args.push_back("--threads=" +
                   std::to_string(std::max(1u, cores / static_cast<unsigned>(o.workers))));
  args.insert(args.end(), o.worker_args.begin(), o.worker_args.end());
  return args;
}

// The --workers local workers (none: nullptr), started once the server listens on `bound`.
std::unique_ptr<furrow::server::LocalWorkers> start_local_workers(const Options& o,
                                                                  const Auth& auth, int bound) {
  if (o.workers <= 0) return nullptr;
  auto local = std::make_unique<furrow::server::LocalWorkers>(
      worker_binary(o), local_worker_args(o, bound), auth.worker_token());
  local->start(o.workers);
  return local;
}

// Waits for SIGINT or SIGTERM (blocked in `sigs`), then stops the workers, the watchers, the
// server and the reaper.
void shut_down_on_signal(const sigset_t& sigs, furrow::server::LocalWorkers* local,
                         furrow::server::Shared& shared, furrow::server::Hub& hub,
                         grpc::Server& server, std::thread& reaper) {
  int sig = 0;
  sigwait(&sigs, &sig);
  spdlog::info("signal {}: shutting down", sig);
  // Workers first, while the server still answers, so they can hand their runs back.
  if (local) local->stop(10000);
  shared.stopping = true;
  shared.work_changed();
  hub.close_all();
  server.Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  reaper.join();
}

// Runs the server until SIGINT or SIGTERM: 0, or throws with the reason it cannot.
int serve(const Options& o) {
  // Block the shutdown signals before gRPC starts threads, so only sigwait() (in
  // shut_down_on_signal) sees them.
  const sigset_t sigs = block_shutdown_signals();
  const Auth auth = checked_auth(o);
  const auto parent = std::filesystem::path(o.db_path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  furrow::server::StoreOptions store_options;
  store_options.lease_ms = static_cast<std::int64_t>(o.lease_s * 1000);
  store_options.max_attempts = o.max_attempts;
  store_options.max_handbacks = o.max_handbacks;
  store_options.reuse_runs = !o.no_run_reuse;
  store_options.model_version = o.reuse_model_version;  // empty: this build's
  furrow::server::Store store(o.db_path, store_options);
  furrow::server::Scheduler scheduler(store);
  scheduler.grace_leases();  // workers of a previous server process get time to reconnect
  furrow::server::Hub hub(o.watch_buffer);
  furrow::server::Shared shared(store, scheduler, hub, auth);
  furrow::server::LoopOrchestrator loops(store, scheduler);
  shared.loops = &loops;
  if (const int n = loops.recover(); n > 0) {
    spdlog::info("{} loop studies carried on after the restart", n);
  }
  furrow::server::StudyServiceImpl study(shared);
  furrow::server::DatasetServiceImpl datasets(shared);
  furrow::server::WorkerServiceImpl worker(shared);

  int bound = 0;
  const std::unique_ptr<grpc::Server> server =
      start_server(o, auth, {&study, &datasets, &worker}, bound);
  std::thread reaper = start_reaper(scheduler, shared, o.lease_s);
  // After the port is bound: the workers are told it.
  const std::unique_ptr<furrow::server::LocalWorkers> local = start_local_workers(o, auth, bound);
  shut_down_on_signal(sigs, local.get(), shared, hub, *server, reaper);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"furrow-server: queues DEM studies, leases runs to workers, stores results"};
  Options o;
  add_options(app, o);
  CLI11_PARSE(app, argc, argv);
  if (!split_listen(o)) return 2;
  try {
    return serve(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow-server: %s\n", e.what());
    return 1;
  }
}
