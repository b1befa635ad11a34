#pragma once
// `furrow export RUN --dir D`: a run's artefacts as files (docs/service.md, "Export").
#include <grpcpp/grpcpp.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace furrow::client {

// Adds the bearer token and a deadline of timeout_s to a call.
using CallSetup = std::function<void(grpc::ClientContext&, int timeout_s)>;

// Writes history.csv, run.json, run.html (the dashboard's run page as one file that opens
// offline: provenance, force histories, disturbance pictures) and, when the run has one,
// snapshot.vtp into `dir` (created). Returns the files written. Throws std::runtime_error with
// one line ("not found: ...") on failure.
std::vector<std::filesystem::path> export_run(const std::shared_ptr<grpc::Channel>& channel,
                                              const CallSetup& setup, const std::string& run_id,
                                              const std::filesystem::path& dir);

// The run's VTK snapshot through StudyService.GetSnapshot (chunks checked for order and size).
std::string fetch_snapshot(const std::shared_ptr<grpc::Channel>& channel, const CallSetup& setup,
                           const std::string& run_id);

}  // namespace furrow::client
