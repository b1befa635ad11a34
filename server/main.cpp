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

#include "furrow/spec/validate.h"
#include "local_workers.h"
#include "loop_orchestrator.h"
#include "services.h"

namespace {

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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"furrow-server: queues DEM studies, leases runs to workers, stores results"};
  std::string db_path = "furrow-data/furrow.db";
  std::string host = "127.0.0.1";
  int port = 50551;
  std::string tokens_path, tls_cert, tls_key, worker_binary, bed_cache;
  double lease_s = 30;
  int max_attempts = 3, max_handbacks = 20, workers = 0;
  size_t watch_buffer = 1024;
  std::vector<std::string> worker_args;
  bool open_remote = false;
  app.add_option("--db", db_path, "SQLite file (created with its directory)");
  app.add_option("--listen", host,
                 "address to bind, HOST or HOST:PORT (default 127.0.0.1, loopback only)");
  app.add_option("--port", port, "port; 0 picks a free one (printed as 'listening on HOST:PORT')")
      ->check(CLI::Range(0, 65535));
  app.add_option("--tokens", tokens_path,
                 "token file, lines 'TOKEN ROLE [NAME]' with roles client, worker, admin; "
                 "without it the server is open (loopback only)");
  app.add_option("--tls-cert", tls_cert, "PEM certificate chain (TLS with --tls-key)");
  app.add_option("--tls-key", tls_key, "PEM private key");
  app.add_option("--lease-seconds", lease_s, "lease length, renewed by each heartbeat")
      ->check(CLI::Range(0.2, 3600.0));
  app.add_option("--max-attempts", max_attempts, "lost leases before a run fails")
      ->check(CLI::Range(1, 100));
  app.add_option("--max-handbacks", max_handbacks,
                 "hand-backs (a worker's retryable failure, e.g. on SIGTERM) before a run fails")
      ->check(CLI::Range(1, 10000));
  app.add_option("--workers", workers, "local furrow-worker processes to start")
      ->check(CLI::Range(0, 256));
  app.add_option("--worker-binary", worker_binary, "default: furrow-worker next to this binary");
  app.add_option("--bed-cache", bed_cache, "bed cache directory for local workers");
  app.add_option("--worker-arg", worker_args, "extra argument for local workers (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--watch-buffer", watch_buffer, "events buffered per watcher before it is dropped")
      ->check(CLI::Range(8, 1000000));
  app.add_flag("--insecure-open-remote", open_remote,
               "allow open mode (no tokens) on a non-loopback address");
  bool plaintext_remote = false;
  app.add_flag("--insecure-plaintext-remote", plaintext_remote,
               "allow tokens over plaintext (no --tls-cert) on a non-loopback address");
  CLI11_PARSE(app, argc, argv);
  // --listen HOST:PORT (IPv6 as [::1]:PORT) sets the port too.
  if (const auto colon = host.rfind(':');
      colon != std::string::npos &&
      (host[0] == '[' ? host[colon - 1] == ']' : host.find(':') == colon)) {
    try {
      port = std::stoi(host.substr(colon + 1));
    } catch (const std::exception&) {
      std::fprintf(stderr, "furrow-server: --listen %s: bad port\n", host.c_str());
      return 2;
    }
    host = host.substr(0, colon);
    if (host.size() > 1 && host[0] == '[') host = host.substr(1, host.size() - 2);
  }

  try {
    // Block the shutdown signals before gRPC starts threads, so only sigwait() below sees them.
    sigset_t sigs;
    sigemptyset(&sigs);
    sigaddset(&sigs, SIGINT);
    sigaddset(&sigs, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &sigs, nullptr);

    const furrow::server::Auth auth =
        tokens_path.empty() ? furrow::server::Auth() : furrow::server::Auth::from_file(tokens_path);
    if (auth.open() && !is_loopback(host) && !open_remote) {
      throw std::runtime_error("refusing open mode (no --tokens) on non-loopback address " + host +
                               "; give --tokens or --insecure-open-remote");
    }
    // Bearer tokens in the clear on a network address can be read by anyone on the path.
    if (!auth.open() && tls_cert.empty() && !is_loopback(host)) {
      if (!plaintext_remote) {
        throw std::runtime_error("refusing plaintext on non-loopback address " + host +
                                 ": the tokens would cross the network in the clear; give "
                                 "--tls-cert and --tls-key, or --insecure-plaintext-remote");
      }
      spdlog::warn(
          "plaintext on non-loopback address {} (--insecure-plaintext-remote): bearer "
          "tokens cross the network in the clear",
          host);
    }
    const auto parent = std::filesystem::path(db_path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    furrow::server::Store store(
        db_path, {static_cast<std::int64_t>(lease_s * 1000), max_attempts, max_handbacks});
    store.grace_leases();  // workers of a previous server process get time to reconnect
    furrow::server::Hub hub(watch_buffer);
    furrow::server::Shared shared(store, hub, auth);
    furrow::server::LoopOrchestrator loops(store);
    shared.loops = &loops;
    if (const int n = loops.recover(); n > 0) {
      spdlog::info("{} loop studies carried on after the restart", n);
    }
    furrow::server::StudyServiceImpl study(shared);
    furrow::server::DatasetServiceImpl datasets(shared);
    furrow::server::WorkerServiceImpl worker(shared);

    grpc::EnableDefaultHealthCheckService(true);
    grpc::reflection::InitProtoReflectionServerBuilderPlugin();
    grpc::ServerBuilder builder;
    builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
    // Stated in docs/service.md: a study with a 64 MiB mesh fits; gRPC's default (4 MB) does not.
    builder.SetMaxReceiveMessageSize(furrow::spec::kMaxMessageBytes);
    std::shared_ptr<grpc::ServerCredentials> creds = grpc::InsecureServerCredentials();
    if (!tls_cert.empty() || !tls_key.empty()) {
      if (tls_cert.empty() || tls_key.empty()) {
        throw std::runtime_error("TLS needs both --tls-cert and --tls-key");
      }
      grpc::SslServerCredentialsOptions ssl;
      ssl.pem_key_cert_pairs.push_back({read_file(tls_key), read_file(tls_cert)});
      creds = grpc::SslServerCredentials(ssl);
    }
    int bound = 0;
    const std::string addr = (host.find(':') != std::string::npos && host[0] != '[')
                                 ? "[" + host + "]:" + std::to_string(port)
                                 : host + ":" + std::to_string(port);
    builder.AddListeningPort(addr, creds, &bound);
    builder.RegisterService(&study);
    builder.RegisterService(&datasets);
    builder.RegisterService(&worker);
    std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
    if (!server || bound == 0) throw std::runtime_error("cannot listen on " + addr);
    std::printf("listening on %s:%d\n", host.c_str(), bound);
    std::fflush(stdout);
    spdlog::info("furrow-server on {}:{} ({}, {}, db {}, lease {} s)", host, bound,
                 auth.open() ? "open mode" : "token auth", tls_cert.empty() ? "plaintext" : "TLS",
                 db_path, lease_s);

    // The reaper: expired leases go back to the queue (or fail after max_attempts).
    std::thread reaper([&] {
      const auto period = std::chrono::milliseconds(
          std::clamp<std::int64_t>(static_cast<std::int64_t>(lease_s * 1000 / 10), 50, 1000));
      while (!shared.stopping) {
        std::this_thread::sleep_for(period);
        try {
          const auto ids = store.expire_leases();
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

    std::unique_ptr<furrow::server::LocalWorkers> local;
    if (workers > 0 && !auth.open() && auth.worker_token().empty()) {
      throw std::runtime_error("--workers needs a worker or admin token in the token file");
    }
    if (workers > 0) {
      if (worker_binary.empty()) {
        worker_binary =
            (std::filesystem::read_symlink("/proc/self/exe").parent_path().parent_path() /
             "worker" / "furrow-worker")
                .string();
        if (!std::filesystem::exists(worker_binary)) {
          worker_binary =
              (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "furrow-worker")
                  .string();
        }
      }
      std::vector<std::string> args = {"--server=127.0.0.1:" + std::to_string(bound)};
      if (!tls_cert.empty()) args.push_back("--tls-ca=" + tls_cert);
      if (!bed_cache.empty()) args.push_back("--bed-cache=" + bed_cache);
      // Share the cores between the local workers: N workers with the OpenMP default of one
      // thread per core each would oversubscribe the machine N times. A --worker-arg --threads
      // of the user's replaces the share (given twice, the worker would refuse to start).
      const bool threads_given = std::any_of(worker_args.begin(), worker_args.end(),
                                             [](const std::string& a) {
                                               return a == "--threads" || a.rfind("--threads=", 0) == 0;
                                             });
      const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
      if (!threads_given)
        args.push_back("--threads=" +
                       std::to_string(std::max(1u, cores / static_cast<unsigned>(workers))));
      args.insert(args.end(), worker_args.begin(), worker_args.end());
      local =
          std::make_unique<furrow::server::LocalWorkers>(worker_binary, args, auth.worker_token());
      local->start(workers);
    }

    int sig = 0;
    sigwait(&sigs, &sig);
    spdlog::info("signal {}: shutting down", sig);
    // Workers first, while the server still answers, so they can hand their runs back.
    if (local) local->stop(10000);
    shared.stopping = true;
    shared.work_changed();
    hub.close_all();
    server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
    reaper.join();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow-server: %s\n", e.what());
    return 1;
  }
}
