#include "snapshot_upload.h"

#include <algorithm>
#include <chrono>

namespace furrow::worker {

grpc::Status upload_snapshot(furrow::v1::WorkerService::Stub& stub, const ContextSetup& setup,
                             const std::string& lease_token, const std::string& format,
                             const std::string& data) {
  grpc::ClientContext ctx;
  setup(ctx);
  // Generous: a paper-fidelity snapshot is tens of MB over a loopback or LAN link.
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::minutes(5));
  furrow::v1::Ack ack;
  auto writer = stub.UploadSnapshot(&ctx, &ack);
  std::size_t offset = 0;
  do {
    const std::size_t n = std::min(kSnapshotChunkBytes, data.size() - offset);
    furrow::v1::SnapshotChunk c;
    c.set_lease_token(lease_token);
    c.set_offset(static_cast<std::int64_t>(offset));
    c.set_data(data.substr(offset, n));
    c.set_total_bytes(static_cast<std::int64_t>(data.size()));
    c.set_format(format);
    if (!writer->Write(c)) break;  // the server ended the call: Finish says why
    offset += n;
  } while (offset < data.size());
  writer->WritesDone();
  return writer->Finish();
}

}  // namespace furrow::worker
