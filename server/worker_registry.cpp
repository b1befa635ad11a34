// The workers the server has heard from (worker_registry.h).
#include "worker_registry.h"

#include <utility>

namespace furrow::server {

void WorkerRegistry::seen(const std::string& name, int threads,
                          std::vector<std::string> capabilities, std::int64_t now_ms) {
  std::lock_guard lock(mu_);
  Entry& e = by_name_[name];
  e.name = name;
  e.threads = threads;
  e.capabilities = std::move(capabilities);
  e.last_seen_unix_ms = now_ms;
}

std::vector<WorkerRegistry::Entry> WorkerRegistry::entries() const {
  std::lock_guard lock(mu_);
  std::vector<Entry> out;
  for (const auto& [name, e] : by_name_) out.push_back(e);
  return out;
}

}  // namespace furrow::server
