#pragma once
// The three gRPC services over one Store, its Scheduler and one Hub.
#include <atomic>
#include <condition_variable>
#include <mutex>

#include "auth.h"
#include "furrow/v1/dataset_service.grpc.pb.h"
#include "furrow/v1/study_service.grpc.pb.h"
#include "furrow/v1/worker_service.grpc.pb.h"
#include "hub.h"
#include "scheduler.h"
#include "store.h"
#include "worker_registry.h"

namespace furrow::server {

// What the services share: the store, the scheduler, the watchers, auth, and a signal that wakes
// long-polling Lease calls when work may have appeared.
class LoopOrchestrator;

struct Shared {
  Store& store;
  Scheduler& scheduler;  // leases, completions, failures (server/scheduler.h)
  LoopOrchestrator* loops = nullptr;  // loop studies (server/loop_orchestrator.h); null: refused
  Hub& hub;
  const Auth& auth;
  WorkerRegistry workers;  // who called Lease, and when (ListWorkers)
  std::mutex work_mu;
  std::condition_variable work_cv;
  std::atomic<bool> stopping{false};

  Shared(Store& s, Scheduler& sc, Hub& h, const Auth& a)
      : store(s), scheduler(sc), hub(h), auth(a) {}
  void work_changed() { work_cv.notify_all(); }
  // Publishes the run's current state (and its study's, when that changed) to watchers.
  void publish_run(const std::string& run_id, bool study_changed);
  void publish_study(const std::string& study_id);
  // The study if `caller` may see it (its owner's token, a reader of that name, or an admin),
  // else nullopt: another owner's study answers NOT_FOUND like a missing one, so its id cannot
  // be probed. The same for a run (through its study).
  std::optional<furrow::v1::Study> visible_study(const Caller& caller, const std::string& id);
  bool run_visible(const Caller& caller, const std::string& run_id);
};

class StudyServiceImpl final : public furrow::v1::StudyService::Service {
 public:
  explicit StudyServiceImpl(Shared& s) : s_(s) {}
  grpc::Status SubmitStudy(grpc::ServerContext*, const furrow::v1::SubmitStudyRequest*,
                           furrow::v1::SubmitStudyResponse*) override;
  grpc::Status GetStudy(grpc::ServerContext*, const furrow::v1::GetStudyRequest*,
                        furrow::v1::Study*) override;
  grpc::Status ListStudies(grpc::ServerContext*, const furrow::v1::ListStudiesRequest*,
                           furrow::v1::ListStudiesResponse*) override;
  grpc::Status CancelStudy(grpc::ServerContext*, const furrow::v1::CancelStudyRequest*,
                           furrow::v1::CancelStudyResponse*) override;
  grpc::Status WatchStudy(grpc::ServerContext*, const furrow::v1::WatchStudyRequest*,
                          grpc::ServerWriter<furrow::v1::StudyEvent>*) override;
  grpc::Status GetResults(grpc::ServerContext*, const furrow::v1::GetResultsRequest*,
                          furrow::v1::GetResultsResponse*) override;
  grpc::Status GetHistory(grpc::ServerContext*, const furrow::v1::GetHistoryRequest*,
                          grpc::ServerWriter<furrow::v1::HistoryChunk>*) override;
  grpc::Status GetSnapshot(grpc::ServerContext*, const furrow::v1::GetSnapshotRequest*,
                           grpc::ServerWriter<furrow::v1::SnapshotChunk>*) override;
  grpc::Status ListWorkers(grpc::ServerContext*, const furrow::v1::ListWorkersRequest*,
                           furrow::v1::ListWorkersResponse*) override;

 private:
  Shared& s_;
};

class DatasetServiceImpl final : public furrow::v1::DatasetService::Service {
 public:
  explicit DatasetServiceImpl(Shared& s) : s_(s) {}
  grpc::Status AddDataset(grpc::ServerContext*, const furrow::v1::AddDatasetRequest*,
                          furrow::v1::AddDatasetResponse*) override;
  grpc::Status ListDatasets(grpc::ServerContext*, const furrow::v1::ListDatasetsRequest*,
                            furrow::v1::ListDatasetsResponse*) override;
  grpc::Status GetDataset(grpc::ServerContext*, const furrow::v1::GetDatasetRequest*,
                          furrow::v1::Dataset*) override;

 private:
  Shared& s_;
};

class WorkerServiceImpl final : public furrow::v1::WorkerService::Service {
 public:
  explicit WorkerServiceImpl(Shared& s) : s_(s) {}
  grpc::Status Lease(grpc::ServerContext*, const furrow::v1::LeaseRequest*,
                     furrow::v1::LeaseResponse*) override;
  grpc::Status Report(
      grpc::ServerContext*,
      grpc::ServerReaderWriter<furrow::v1::ServerDirective, furrow::v1::WorkerReport>*) override;
  grpc::Status Complete(grpc::ServerContext*, const furrow::v1::CompleteRequest*,
                        furrow::v1::Ack*) override;
  grpc::Status Fail(grpc::ServerContext*, const furrow::v1::FailRequest*,
                    furrow::v1::Ack*) override;
  grpc::Status UploadSnapshot(grpc::ServerContext*, grpc::ServerReader<furrow::v1::SnapshotChunk>*,
                              furrow::v1::Ack*) override;

 private:
  Shared& s_;
};

// LeaseStatus -> gRPC status: stale FAILED_PRECONDITION, cancelled ABORTED, bad chunk OUT_OF_RANGE.
grpc::Status to_status(const LeaseStatus& st);

}  // namespace furrow::server
