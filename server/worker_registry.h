#pragma once
// The workers the server has heard from: each Lease call (busy or idle, long-polling or not)
// records the worker's name, threads, capabilities and when. Kept in memory: after a restart a
// worker reappears with its next Lease call (at most 30 s of long-poll away) or by the runs it
// still holds (ListWorkers adds those from the store).
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace furrow::server {

class WorkerRegistry {
 public:
  struct Entry {
    std::string name;
    int threads = 0;
    std::vector<std::string> capabilities;
    std::int64_t last_seen_unix_ms = 0;
  };
  void seen(const std::string& name, int threads, std::vector<std::string> capabilities,
            std::int64_t now_ms);
  std::vector<Entry> entries() const;  // by name

 private:
  mutable std::mutex mu_;
  std::map<std::string, Entry> by_name_;
};

}  // namespace furrow::server
