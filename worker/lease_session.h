#pragma once
// One leased run's Report stream: heartbeats and progress renew the lease, history chunks go up
// in sequence, cancel directives come down. The stream is reopened with the same lease token when
// it breaks (server restart, network); the server's first directive says which chunk it expects
// next, and every chunk of the attempt is kept until the run ends so it can be resent.
#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "furrow/v1/worker_service.grpc.pb.h"

namespace furrow::worker {

using ContextSetup = std::function<void(grpc::ClientContext&)>;  // adds the bearer token

class LeaseSession {
 public:
  LeaseSession(furrow::v1::WorkerService::Stub& stub, ContextSetup setup,
               const furrow::v1::LeaseResponse& lease, std::int64_t heartbeat_ms);
  ~LeaseSession();

  void add_samples(std::vector<furrow::v1::HistorySample> samples);
  void set_progress(double fraction);
  bool cancelled() const { return cancelled_; }  // the server cancelled the run
  bool lost() const { return lost_; }            // the server refused the lease (stale)
  std::string lost_reason() const;

  // Sends what is left and closes the stream once the server has stored every chunk. Returns
  // false when the lease was lost or cancelled (then the run must not be completed), or when
  // the server stayed unreachable for `give_up_ms`.
  bool finish(std::int64_t give_up_ms);
  // Stops the stream without flushing (hand-back, cancel).
  void abort();
  std::int64_t chunks() const;

 private:
  void loop();
  bool one_stream();  // true when the session ended for good
  void cut_chunk_locked();

  furrow::v1::WorkerService::Stub& stub_;
  ContextSetup setup_;
  furrow::v1::LeaseResponse lease_;
  std::int64_t heartbeat_ms_;

  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::vector<furrow::v1::HistoryChunk> chunks_;
  std::vector<furrow::v1::HistorySample> pending_;
  double progress_ = 0;
  bool progress_dirty_ = false;
  bool closing_ = false;
  bool finished_ok_ = false;
  bool done_ = false;
  std::string lost_reason_;
  std::atomic<bool> cancelled_{false}, lost_{false}, abort_{false};
  grpc::ClientContext* live_ctx_ = nullptr;
  std::thread thread_;
};

}  // namespace furrow::worker
