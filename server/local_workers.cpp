#include "local_workers.h"

#include <signal.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace furrow::server {

LocalWorkers::LocalWorkers(std::string binary, std::vector<std::string> args, std::string token)
    : binary_(std::move(binary)), args_(std::move(args)), token_(std::move(token)) {}

LocalWorkers::~LocalWorkers() { stop(0); }

pid_t LocalWorkers::spawn(int index) {
  std::vector<std::string> argv_s = {binary_};
  argv_s.insert(argv_s.end(), args_.begin(), args_.end());
  argv_s.push_back("--name=local-" + std::to_string(index));
  // The worker dies with this server (kill -9 included): no orphan keeps working, and a
  // restarted server does not find strays beside the workers it starts (worker/main.cpp).
  argv_s.push_back("--parent-pid=" + std::to_string(getpid()));
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The token goes by environment, not argv, so it does not show in ps.
  std::vector<std::string> env_s;
  for (char** e = environ; *e; ++e) {
    if (std::strncmp(*e, "FURROW_TOKEN=", 13) != 0) env_s.emplace_back(*e);
  }
  if (!token_.empty()) env_s.push_back("FURROW_TOKEN=" + token_);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);

  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // The server blocks SIGINT/SIGTERM for its sigwait; the child must get them back.
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, binary_.c_str(), nullptr, &attr, argv.data(), envp.data());
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("cannot start " + binary_ + ": " + std::strerror(rc));
  spdlog::info("started local worker {} (pid {})", index, pid);
  return pid;
}

void LocalWorkers::start(int count) {
  {
    std::lock_guard lock(mu_);
    for (int i = 0; i < count; ++i) children_[spawn(i)] = i;
  }
  monitor_ = std::thread([this] { monitor(); });
}

void LocalWorkers::monitor() {
  while (!stopping_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::lock_guard lock(mu_);
    for (auto it = children_.begin(); it != children_.end();) {
      int status = 0;
      if (waitpid(it->first, &status, WNOHANG) == it->first) {
        const int index = it->second;
        it = children_.erase(it);
        if (stopping_) continue;
        spdlog::warn("local worker {} exited ({}); restarting", index,
                     WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                         : "status " + std::to_string(WEXITSTATUS(status)));
        std::this_thread::sleep_for(std::chrono::milliseconds(500));  // no tight crash loop
        try {
          children_[spawn(index)] = index;
        } catch (const std::exception& e) {
          spdlog::error("{}", e.what());
        }
      } else {
        ++it;
      }
    }
  }
}

void LocalWorkers::stop(int grace_ms) {
  if (stopping_.exchange(true)) return;
  if (monitor_.joinable()) monitor_.join();
  std::lock_guard lock(mu_);
  for (const auto& [pid, index] : children_) kill(pid, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(grace_ms);
  while (!children_.empty()) {
    for (auto it = children_.begin(); it != children_.end();) {
      int status = 0;
      if (waitpid(it->first, &status, WNOHANG) == it->first) {
        it = children_.erase(it);
      } else {
        ++it;
      }
    }
    if (children_.empty()) break;
    if (std::chrono::steady_clock::now() >= until) {
      for (const auto& [pid, index] : children_) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
      }
      children_.clear();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace furrow::server
