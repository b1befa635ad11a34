#pragma once
// Local worker processes for the single-host default (`--workers N`). Started with posix_spawn
// (never fork: the workers use OpenMP and the server uses gRPC threads, neither fork-safe),
// restarted when they die unexpectedly, and stopped with SIGTERM so they hand their runs back.
// Each gets --parent-pid: it asks the kernel for SIGTERM when the server dies (even by kill -9),
// so no local worker outlives its server.
#include <sys/types.h>

#include <atomic>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace furrow::server {

class LocalWorkers {
 public:
  LocalWorkers(std::string binary, std::vector<std::string> args, std::string token);
  ~LocalWorkers();
  void start(int count);
  // SIGTERM to all, wait up to `grace_ms`, then SIGKILL what is left.
  void stop(int grace_ms);

 private:
  pid_t spawn(int index);
  void monitor();

  std::string binary_;
  std::vector<std::string> args_;
  std::string token_;
  std::mutex mu_;
  std::map<pid_t, int> children_;  // pid -> worker index
  std::atomic<bool> stopping_{false};
  std::thread monitor_;
};

}  // namespace furrow::server
