// Snapshot RPCs: WorkerService.UploadSnapshot (client stream on a lease) and
// StudyService.GetSnapshot (server stream, 1 MiB chunks).
#include <spdlog/spdlog.h>

#include <algorithm>

#include "services.h"

namespace furrow::server {

using grpc::Status;
using grpc::StatusCode;
namespace v1 = furrow::v1;

namespace {
constexpr std::size_t kChunkBytes = 1 << 20;           // well under gRPC's 4 MB message limit
constexpr std::int64_t kMaxSnapshotBytes = 1ll << 30;  // a paper bed is ~30 MB; 1 GiB is a bug
}  // namespace

Status WorkerServiceImpl::UploadSnapshot(grpc::ServerContext* ctx,
                                         grpc::ServerReader<v1::SnapshotChunk>* reader,
                                         v1::Ack* resp) {
  if (auto a = s_.auth.check(ctx, Role::kWorker, "WorkerService.UploadSnapshot"); !a.ok()) return a;
  v1::SnapshotChunk c;
  std::string token, format, data;
  std::int64_t total = -1;
  while (reader->Read(&c)) {
    if (token.empty()) {
      token = c.lease_token();
      format = c.format();
      total = c.total_bytes();
      if (token.empty())
        return {StatusCode::INVALID_ARGUMENT, "lease_token: required on the first chunk"};
      if (format != "vtp") return {StatusCode::INVALID_ARGUMENT, "format: allowed \"vtp\""};
      if (total < 0 || total > kMaxSnapshotBytes)
        return {StatusCode::INVALID_ARGUMENT, "total_bytes: allowed 0 .. 1073741824"};
      // Refuse a stale lease before taking megabytes from it.
      if (const LeaseStatus st = s_.scheduler.check(token); st.code != LeaseStatus::kOk)
        return to_status(st);
      data.reserve(static_cast<std::size_t>(total));
    } else if (!c.lease_token().empty() && c.lease_token() != token) {
      return {StatusCode::INVALID_ARGUMENT, "lease_token: changed within one upload"};
    }
    if (c.offset() != static_cast<std::int64_t>(data.size()))
      return {StatusCode::OUT_OF_RANGE, "offset: expected " + std::to_string(data.size()) +
                                            ", got " + std::to_string(c.offset())};
    if (static_cast<std::int64_t>(data.size() + c.data().size()) > total)
      return {StatusCode::OUT_OF_RANGE, "data: more bytes than total_bytes"};
    data += c.data();
  }
  if (token.empty()) return {StatusCode::INVALID_ARGUMENT, "no chunks: nothing uploaded"};
  if (static_cast<std::int64_t>(data.size()) != total)
    return {StatusCode::OUT_OF_RANGE, "data: " + std::to_string(data.size()) + " bytes of " +
                                          std::to_string(total) + " arrived"};
  const LeaseStatus st = s_.scheduler.put_snapshot(token, format, data);
  if (st.code != LeaseStatus::kOk) return to_status(st);
  spdlog::info("run {} attempt {}: snapshot stored ({} bytes)", st.run_id, st.attempt, data.size());
  resp->set_ok(true);
  return Status::OK;
}

Status StudyServiceImpl::GetSnapshot(grpc::ServerContext* ctx, const v1::GetSnapshotRequest* req,
                                     grpc::ServerWriter<v1::SnapshotChunk>* writer) {
  if (auto a = s_.auth.check(ctx, Role::kClient, "StudyService.GetSnapshot"); !a.ok()) return a;
  if (!s_.run_visible(s_.auth.caller(ctx), req->run_id()))
    return {StatusCode::NOT_FOUND, "no run '" + req->run_id() + "'"};
  const auto snap = s_.store.snapshot(req->run_id());
  if (!snap) {
    return {StatusCode::NOT_FOUND, "run '" + req->run_id() +
                                       "' has no snapshot (set measure.snapshots and let the run "
                                       "succeed)"};
  }
  const std::size_t n = snap->data.size();
  std::size_t off = 0;
  do {
    v1::SnapshotChunk c;
    c.set_run_id(req->run_id());
    c.set_offset(static_cast<std::int64_t>(off));
    const std::size_t len = std::min(kChunkBytes, n - off);
    c.set_data(snap->data.substr(off, len));
    c.set_total_bytes(static_cast<std::int64_t>(n));
    c.set_format(snap->format);
    if (!writer->Write(c)) break;
    off += len;
  } while (off < n);
  return Status::OK;
}

}  // namespace furrow::server
