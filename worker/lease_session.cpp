#include "lease_session.h"

#include <spdlog/spdlog.h>

#include <chrono>

namespace furrow::worker {

namespace v1 = furrow::v1;
using Clock = std::chrono::steady_clock;

namespace {
constexpr size_t kChunkSamples = 200;                       // samples per chunk at most
constexpr auto kChunkAge = std::chrono::milliseconds(250);  // and at least this often

// Codes that mean "this lease is over": do not retry, do not complete.
bool final_refusal(grpc::StatusCode c) {
  return c == grpc::StatusCode::FAILED_PRECONDITION || c == grpc::StatusCode::ABORTED ||
         c == grpc::StatusCode::OUT_OF_RANGE || c == grpc::StatusCode::INVALID_ARGUMENT ||
         c == grpc::StatusCode::PERMISSION_DENIED || c == grpc::StatusCode::UNAUTHENTICATED ||
         c == grpc::StatusCode::NOT_FOUND;
}
}  // namespace

LeaseSession::LeaseSession(v1::WorkerService::Stub& stub, ContextSetup setup,
                           const v1::LeaseResponse& lease, std::int64_t heartbeat_ms)
    : stub_(stub), setup_(std::move(setup)), lease_(lease), heartbeat_ms_(heartbeat_ms) {
  thread_ = std::thread([this] { loop(); });
}

LeaseSession::~LeaseSession() { abort(); }

void LeaseSession::add_samples(std::vector<v1::HistorySample> samples) {
  std::lock_guard lock(mu_);
  for (auto& s : samples) pending_.push_back(std::move(s));
  if (pending_.size() >= kChunkSamples) cut_chunk_locked();
  cv_.notify_all();
}

void LeaseSession::cut_chunk_locked() {
  if (pending_.empty()) return;
  v1::HistoryChunk c;
  c.set_run_id(lease_.run_id());
  c.set_attempt(lease_.attempt());
  c.set_sequence(static_cast<std::int64_t>(chunks_.size()));
  for (auto& s : pending_) *c.add_samples() = std::move(s);
  pending_.clear();
  chunks_.push_back(std::move(c));
}

void LeaseSession::set_progress(double f) {
  std::lock_guard lock(mu_);
  progress_ = f;
  progress_dirty_ = true;
}

std::string LeaseSession::lost_reason() const {
  std::lock_guard lock(mu_);
  return lost_reason_;
}

std::int64_t LeaseSession::chunks() const {
  std::lock_guard lock(mu_);
  return static_cast<std::int64_t>(chunks_.size());
}

bool LeaseSession::finish(std::int64_t give_up_ms) {
  std::unique_lock lock(mu_);
  cut_chunk_locked();
  closing_ = true;
  cv_.notify_all();
  const bool ended =
      cv_.wait_for(lock, std::chrono::milliseconds(give_up_ms), [&] { return done_; });
  const bool ok = ended && finished_ok_;
  lock.unlock();
  if (!ended) abort();
  if (thread_.joinable()) thread_.join();
  return ok;
}

void LeaseSession::abort() {
  abort_ = true;
  {
    std::lock_guard lock(mu_);
    if (live_ctx_) live_ctx_->TryCancel();
    cv_.notify_all();
  }
  if (thread_.joinable()) thread_.join();
}

void LeaseSession::loop() {
  int backoff_ms = 100;
  while (!abort_) {
    if (one_stream()) break;
    if (abort_) break;
    // The stream broke without a verdict (server down or restarting): try again.
    std::unique_lock lock(mu_);
    cv_.wait_for(lock, std::chrono::milliseconds(backoff_ms), [&] { return abort_.load(); });
    // Capped at the heartbeat period so a restarted server (which grants one lease length of grace)
    // hears from us in time.
    backoff_ms = static_cast<int>(
        std::min<std::int64_t>(backoff_ms * 2, std::max<std::int64_t>(100, heartbeat_ms_)));
  }
  std::lock_guard lock(mu_);
  done_ = true;
  cv_.notify_all();
}

bool LeaseSession::one_stream() {
  grpc::ClientContext ctx;
  setup_(ctx);
  // Wait for the channel rather than fail fast while it reconnects; abort() cancels the wait.
  ctx.set_wait_for_ready(true);
  {
    std::lock_guard lock(mu_);
    if (abort_) return true;
    live_ctx_ = &ctx;
  }
  auto stream = stub_.Report(&ctx);
  std::atomic<bool> reader_done{false};
  std::size_t sent = 0;
  bool ended_for_good = false;
  std::thread reader;

  v1::WorkerReport first;
  first.set_lease_token(lease_.lease_token());
  first.set_heartbeat(true);
  v1::ServerDirective d;
  if (stream->Write(first) && stream->Read(&d)) {
    if (d.cancel()) {
      cancelled_ = true;
      ended_for_good = true;
    } else {
      sent = static_cast<std::size_t>(d.next_sequence());
      reader = std::thread([&] {
        v1::ServerDirective dd;
        while (stream->Read(&dd)) {
          if (dd.cancel()) cancelled_ = true;
        }
        reader_done = true;
        std::lock_guard lock(mu_);
        cv_.notify_all();
      });
      auto last_beat = Clock::now();
      auto last_cut = Clock::now();
      while (!abort_ && !cancelled_) {
        std::vector<v1::WorkerReport> out;
        bool close_now = false;
        {
          std::unique_lock lock(mu_);
          cv_.wait_for(lock, std::chrono::milliseconds(std::min<std::int64_t>(heartbeat_ms_, 100)));
          if (reader_done || abort_) break;
          if (!pending_.empty() && Clock::now() - last_cut >= kChunkAge) {
            cut_chunk_locked();
            last_cut = Clock::now();
          }
          for (; sent < chunks_.size(); ++sent) {
            auto& r = out.emplace_back();
            *r.mutable_chunk() = chunks_[sent];
          }
          if (Clock::now() - last_beat >= std::chrono::milliseconds(heartbeat_ms_)) {
            auto& r = out.emplace_back();
            if (progress_dirty_) {
              r.set_progress(progress_);
              progress_dirty_ = false;
            } else {
              r.set_heartbeat(true);
            }
            last_beat = Clock::now();
          }
          close_now = closing_ && pending_.empty() && sent == chunks_.size();
        }
        bool ok = true;
        for (const auto& r : out) ok = ok && stream->Write(r);
        if (!ok) break;
        if (close_now) {
          stream->WritesDone();
          reader.join();
          const grpc::Status st = stream->Finish();
          std::lock_guard lock(mu_);
          live_ctx_ = nullptr;
          if (st.ok() && !cancelled_) {
            finished_ok_ = true;
            return true;
          }
          if (cancelled_ || final_refusal(st.error_code())) {
            if (!cancelled_) {
              lost_ = true;
              lost_reason_ = st.error_message();
            }
            return true;
          }
          return false;
        }
      }
    }
  }
  // Cancel only a call that is still open: after the server ended it, a cancel would mask the
  // server's verdict (e.g. a stale lease) with CANCELLED.
  if (reader.joinable() && !reader_done) ctx.TryCancel();
  if (reader.joinable()) reader.join();
  const grpc::Status st = stream->Finish();
  std::lock_guard lock(mu_);
  live_ctx_ = nullptr;
  if (cancelled_ || ended_for_good) return true;
  if (!st.ok() && final_refusal(st.error_code())) {
    lost_ = true;
    lost_reason_ = st.error_message();
    spdlog::warn("run {}: lease refused: {}", lease_.run_id(), st.error_message());
    return true;
  }
  spdlog::info("run {}: report stream broke ({}); reconnecting", lease_.run_id(),
               st.error_message());
  return abort_.load();
}

}  // namespace furrow::worker
