#pragma once
// The CLI's connection to a furrow-server, its error type, and the fetches commands share.
#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>
#include <vector>

#include "furrow/v1/dataset_service.grpc.pb.h"
#include "furrow/v1/study_service.grpc.pb.h"

namespace furrow::client {

// A command's failure: main prints "furrow: <message>" on stderr and exits with `code`.
struct Failure {
  std::string message;
  int code = 1;
};

// Where the server is and how to talk to it (--server, --token, --tls-ca).
struct Conn {
  std::string server, token, tls_ca;
  std::shared_ptr<grpc::Channel> channel;

  // Creates `channel`; throws Failure when the --tls-ca file cannot be read.
  void open();
  // Adds the bearer token and, when timeout_s > 0, a deadline to one call.
  void setup(grpc::ClientContext& ctx, int timeout_s = 30) const;
};

// Throws Failure with one line ("not found: ...") unless `st` is ok.
void check(const grpc::Status& st, const Conn& c);

// The study and all its runs.
furrow::v1::GetResultsResponse fetch_results(const Conn& c, const std::string& study_id);
// A run's stored force history, as the server streams it and as one list of samples.
std::vector<furrow::v1::HistoryChunk> fetch_history_chunks(const Conn& c, const std::string& run_id);
std::vector<furrow::v1::HistorySample> fetch_history(const Conn& c, const std::string& run_id);
// Every dataset the token may see (ListDatasets, then GetDataset of each).
std::vector<furrow::v1::Dataset> fetch_datasets(const Conn& c);

}  // namespace furrow::client
