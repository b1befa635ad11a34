#pragma once
// Sends a run's VTK snapshot to the server on its lease (WorkerService.UploadSnapshot), in
// chunks of kSnapshotChunkBytes, before the run is completed.
#include <string>

#include "lease_session.h"

namespace furrow::worker {

constexpr std::size_t kSnapshotChunkBytes = 1 << 20;  // 1 MiB: well under gRPC's 4 MB limit

grpc::Status upload_snapshot(furrow::v1::WorkerService::Stub& stub, const ContextSetup& setup,
                             const std::string& lease_token, const std::string& format,
                             const std::string& data);

}  // namespace furrow::worker
