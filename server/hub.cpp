#include "hub.h"

#include <chrono>

namespace furrow::server {

std::shared_ptr<Hub::Watcher> Hub::subscribe(const std::string& study_id, bool include_samples) {
  auto w = std::make_shared<Watcher>();
  w->include_samples = include_samples;
  std::lock_guard lock(mu_);
  watchers_.emplace(study_id, w);
  return w;
}

void Hub::unsubscribe(const std::string& study_id, const std::shared_ptr<Watcher>& w) {
  std::lock_guard lock(mu_);
  auto [b, e] = watchers_.equal_range(study_id);
  for (auto it = b; it != e; ++it) {
    if (it->second == w) {
      watchers_.erase(it);
      return;
    }
  }
}

void Hub::publish(const std::string& study_id, const furrow::v1::StudyEvent& event) {
  std::lock_guard lock(mu_);
  auto [b, e] = watchers_.equal_range(study_id);
  for (auto it = b; it != e; ++it) {
    Watcher& w = *it->second;
    if (event.has_samples() && !w.include_samples) continue;
    std::lock_guard wl(w.mu);
    if (w.dropped || w.closed) continue;
    if (w.queue.size() >= limit_) {
      w.dropped = true;
      w.queue.clear();
    } else {
      w.queue.push_back(event);
    }
    w.cv.notify_one();
  }
}

void Hub::close_all() {
  std::lock_guard lock(mu_);
  for (auto& [id, w] : watchers_) {
    std::lock_guard wl(w->mu);
    w->closed = true;
    w->cv.notify_one();
  }
}

bool Hub::next(Watcher& w, furrow::v1::StudyEvent* event, int timeout_ms) {
  std::unique_lock lock(w.mu);
  w.cv.wait_for(lock, std::chrono::milliseconds(timeout_ms),
                [&] { return !w.queue.empty() || w.dropped || w.closed; });
  if (w.queue.empty()) return false;
  *event = std::move(w.queue.front());
  w.queue.pop_front();
  return true;
}

}  // namespace furrow::server
