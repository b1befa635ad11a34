#pragma once
// Fan-out of live study events to watchers. Publishing never blocks: each watcher has a bounded
// queue, and a watcher whose queue is full is marked dropped (it then gets a `dropped` event and
// its stream ends). A slow watcher therefore never slows a worker or another watcher.
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "furrow/v1/study_service.pb.h"

namespace furrow::server {

class Hub {
 public:
  explicit Hub(size_t queue_limit) : limit_(queue_limit) {}

  struct Watcher {
    std::mutex mu;
    std::condition_variable cv;
    std::deque<furrow::v1::StudyEvent> queue;
    bool dropped = false;
    bool closed = false;
    bool include_samples = false;
  };

  std::shared_ptr<Watcher> subscribe(const std::string& study_id, bool include_samples);
  void unsubscribe(const std::string& study_id, const std::shared_ptr<Watcher>& w);
  void publish(const std::string& study_id, const furrow::v1::StudyEvent& event);
  void close_all();  // shutdown: every watcher's stream ends

  // Waits up to `timeout_ms` for an event; false when none (check dropped/closed).
  static bool next(Watcher& w, furrow::v1::StudyEvent* event, int timeout_ms);

 private:
  size_t limit_;
  std::mutex mu_;
  std::multimap<std::string, std::shared_ptr<Watcher>> watchers_;
};

}  // namespace furrow::server
