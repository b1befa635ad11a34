#include <spdlog/spdlog.h>

#include <set>
#include <vector>

#include "furrow/scenarios/tool_kinds.h"
#include "services.h"

namespace furrow::server {

using grpc::Status;
using grpc::StatusCode;
namespace v1 = furrow::v1;

Status to_status(const LeaseStatus& st) {
  switch (st.code) {
    case LeaseStatus::kOk:
      return Status::OK;
    case LeaseStatus::kStale:
      return {StatusCode::FAILED_PRECONDITION, st.message};
    case LeaseStatus::kCancelled:
      return {StatusCode::ABORTED, st.message};
    case LeaseStatus::kBadSummary:
      return {StatusCode::INVALID_ARGUMENT, st.message};
    default:
      return {StatusCode::OUT_OF_RANGE, st.message};
  }
}

Status WorkerServiceImpl::Lease(grpc::ServerContext* ctx, const v1::LeaseRequest* req,
                                v1::LeaseResponse* resp) {
  if (auto a = s_.auth.check(ctx, Role::kWorker, "WorkerService.Lease"); !a.ok()) return a;
  if (req->wait_ms() < 0 || req->wait_ms() > 30000) {
    return {StatusCode::INVALID_ARGUMENT, "wait_ms: allowed 0 .. 30000 ms"};
  }
  // A lease matches what the worker says it runs: no capabilities is no match, not "anything".
  const std::vector<std::string> caps(req->capabilities().begin(), req->capabilities().end());
  static const std::vector<std::string> names = furrow::scenarios::tool_kind_names();
  static const std::set<std::string> kKinds(names.begin(), names.end());
  if (caps.empty())
    return {StatusCode::INVALID_ARGUMENT, "capabilities: name the tool kinds this worker runs (" +
                                              furrow::scenarios::tool_kind_names_text() + ")"};
  for (int i = 0; i < req->capabilities_size(); ++i)
    if (!kKinds.count(req->capabilities(i)))
      return {StatusCode::INVALID_ARGUMENT,
              "capabilities[" + std::to_string(i) + "]: unknown tool kind; allowed: " +
                  furrow::scenarios::tool_kind_names_text()};
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(req->wait_ms());
  // The worker's name is its token's (the token file's NAME), with what it calls itself after a
  // slash: a worker cannot pass for another token's (issue 17). Open mode has only the claim.
  const std::string claim = req->worker_name().empty() ? ctx->peer() : req->worker_name();
  const std::string holder = s_.auth.identity(ctx);
  const std::string worker = holder.empty() ? claim : holder + "/" + claim;
  s_.workers.seen(worker, req->threads(), caps, now_ms());
  while (true) {
    // A caller that went away (worker stopped mid long-poll) must not be handed a run: that
    // lease would only expire and cost the run an attempt.
    if (ctx->IsCancelled()) return {StatusCode::CANCELLED, "caller went away"};
    if (auto g = s_.scheduler.lease(worker, caps)) {
      resp->set_has_run(true);
      resp->set_run_id(g->run_id);
      resp->set_attempt(g->attempt);
      resp->set_lease_token(g->token);
      resp->set_lease_deadline_unix_ms(g->deadline_ms);
      *resp->mutable_spec() = std::move(g->spec);
      spdlog::info("run {} attempt {} leased to {}", g->run_id, g->attempt, worker);
      s_.publish_run(g->run_id, g->attempt == 1);
      return Status::OK;
    }
    if (s_.stopping || ctx->IsCancelled() || std::chrono::steady_clock::now() >= until) break;
    std::unique_lock lock(s_.work_mu);
    // Woken by new or requeued work; the timeout bounds the cost of a missed wake-up.
    s_.work_cv.wait_until(
        lock, std::min(until, std::chrono::steady_clock::now() + std::chrono::milliseconds(500)));
  }
  resp->set_has_run(false);
  return Status::OK;
}

Status WorkerServiceImpl::Report(
    grpc::ServerContext* ctx,
    grpc::ServerReaderWriter<v1::ServerDirective, v1::WorkerReport>* stream) {
  if (auto a = s_.auth.check(ctx, Role::kWorker, "WorkerService.Report"); !a.ok()) return a;
  v1::WorkerReport msg;
  if (!stream->Read(&msg)) return Status::OK;
  const std::string token = msg.lease_token();
  if (token.empty())
    return {StatusCode::INVALID_ARGUMENT, "lease_token: required on the first report"};
  LeaseStatus st = s_.scheduler.check(token);
  if (st.code != LeaseStatus::kOk) {
    if (st.code == LeaseStatus::kCancelled) {
      v1::ServerDirective d;
      d.set_cancel(true);
      stream->Write(d);
      return Status::OK;
    }
    return to_status(st);
  }
  {
    // First directive: where the history resumes (a reconnecting worker resends from here).
    v1::ServerDirective d;
    d.set_lease_deadline_unix_ms(st.deadline_ms);
    d.set_next_sequence(st.next_sequence);
    if (!stream->Write(d)) return Status::OK;
  }
  bool first = true;
  while (first || stream->Read(&msg)) {
    first = false;
    if (!msg.lease_token().empty() && msg.lease_token() != token) {
      return {StatusCode::INVALID_ARGUMENT, "lease_token: changed within one stream"};
    }
    bool answer = true;
    switch (msg.report_case()) {
      case v1::WorkerReport::kChunk: {
        st = s_.scheduler.add_chunk(token, msg.chunk());
        answer = false;  // chunks are not answered one by one; heartbeats are
        if (st.code == LeaseStatus::kOk) {
          v1::StudyEvent e;
          *e.mutable_samples() = msg.chunk();
          e.mutable_samples()->set_run_id(st.run_id);
          e.mutable_samples()->set_attempt(st.attempt);
          s_.hub.publish(st.study_id, e);
        }
        break;
      }
      case v1::WorkerReport::kProgress:
        st = s_.scheduler.renew(token, msg.progress());
        if (st.code == LeaseStatus::kOk) s_.publish_run(st.run_id, false);
        break;
      default:
        st = s_.scheduler.renew(token, std::nullopt);
        break;
    }
    if (st.code == LeaseStatus::kCancelled) {
      v1::ServerDirective d;
      d.set_cancel(true);
      stream->Write(d);
      return Status::OK;
    }
    if (st.code != LeaseStatus::kOk) {
      if (st.code == LeaseStatus::kStale) s_.work_changed();
      spdlog::warn("report refused: {}", st.message);
      return to_status(st);
    }
    if (answer) {
      v1::ServerDirective d;
      d.set_lease_deadline_unix_ms(st.deadline_ms);
      d.set_next_sequence(st.next_sequence);
      if (!stream->Write(d)) return Status::OK;
    }
  }
  return Status::OK;
}

Status WorkerServiceImpl::Complete(grpc::ServerContext* ctx, const v1::CompleteRequest* req,
                                   v1::Ack* resp) {
  if (auto a = s_.auth.check(ctx, Role::kWorker, "WorkerService.Complete"); !a.ok()) return a;
  const LeaseStatus st = s_.scheduler.complete(req->lease_token(), req->summary(), req->chunks());
  if (st.code != LeaseStatus::kOk) {
    spdlog::warn("completion refused: {}", st.message);
    return to_status(st);
  }
  spdlog::info("run {} attempt {} succeeded", st.run_id, st.attempt);
  s_.publish_run(st.run_id, true);
  for (const auto& twin : st.twins_completed) s_.publish_run(twin, true);  // the run cache's
  if (st.study_finished) spdlog::info("study {} finished", st.study_id);
  s_.work_changed();  // a loop study may have queued its next batch
  resp->set_ok(true);
  return Status::OK;
}

Status WorkerServiceImpl::Fail(grpc::ServerContext* ctx, const v1::FailRequest* req,
                               v1::Ack* resp) {
  if (auto a = s_.auth.check(ctx, Role::kWorker, "WorkerService.Fail"); !a.ok()) return a;
  const LeaseStatus st = s_.scheduler.fail(req->lease_token(), req->error(), req->retryable());
  if (st.code != LeaseStatus::kOk) return to_status(st);
  spdlog::info("run {} attempt {} {}: {}", st.run_id, st.attempt,
               req->retryable() ? "handed back" : "failed", req->error());
  s_.publish_run(st.run_id, true);
  s_.work_changed();
  resp->set_ok(true);
  return Status::OK;
}

}  // namespace furrow::server
