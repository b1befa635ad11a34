// The CLI's connection to a furrow-server: channel, credentials, errors and shared fetches.
#include "conn.h"

#include <chrono>
#include <fstream>
#include <sstream>
#include <utility>

#include "furrow/spec/validate.h"

namespace furrow::client {

namespace v1 = furrow::v1;

void Conn::open() {
  std::shared_ptr<grpc::ChannelCredentials> creds = grpc::InsecureChannelCredentials();
  if (!tls_ca.empty()) {
    std::ifstream in(tls_ca);
    if (!in) throw Failure{"cannot read --tls-ca " + tls_ca};
    std::ostringstream s;
    s << in.rdbuf();
    grpc::SslCredentialsOptions o;
    o.pem_root_certs = s.str();
    creds = grpc::SslCredentials(o);
  }
  // The contract's message limit both ways (a study with its mesh out, results back).
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(furrow::spec::kMaxMessageBytes);
  args.SetMaxSendMessageSize(furrow::spec::kMaxMessageBytes);
  channel = grpc::CreateCustomChannel(server, creds, args);
}

void Conn::setup(grpc::ClientContext& ctx, int timeout_s) const {
  if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
  if (timeout_s > 0)
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(timeout_s));
}

namespace {

const char* code_name(grpc::StatusCode c) {
  switch (c) {
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "invalid argument";
    case grpc::StatusCode::NOT_FOUND:
      return "not found";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "unauthenticated";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "permission denied";
    case grpc::StatusCode::UNAVAILABLE:
      return "server unavailable";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "deadline exceeded";
    default:
      return "error";
  }
}

}  // namespace

void check(const grpc::Status& st, const Conn& c) {
  if (st.ok()) return;
  std::string msg = std::string(code_name(st.error_code())) + ": " + st.error_message();
  if (st.error_code() == grpc::StatusCode::UNAVAILABLE) msg += " (server " + c.server + ")";
  throw Failure{msg};
}

// Fetched a page at a time: a loop study's runs do not fit one message.
v1::GetResultsResponse fetch_results(const Conn& c, const std::string& study_id) {
  auto stub = v1::StudyService::NewStub(c.channel);
  v1::GetResultsResponse all;
  std::string token;
  do {
    grpc::ClientContext ctx;
    c.setup(ctx, 60);
    v1::GetResultsRequest req;
    req.set_study_id(study_id);
    req.set_page_size(200);
    req.set_page_token(token);
    v1::GetResultsResponse page;
    check(stub->GetResults(&ctx, req, &page), c);
    *all.mutable_study() = page.study();
    for (auto& r : *page.mutable_runs()) *all.add_runs() = std::move(r);
    token = page.next_page_token();
  } while (!token.empty());
  return all;
}

std::vector<v1::HistoryChunk> fetch_history_chunks(const Conn& c, const std::string& run_id) {
  auto stub = v1::StudyService::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.setup(ctx, 120);
  v1::GetHistoryRequest req;
  req.set_run_id(run_id);
  auto reader = stub->GetHistory(&ctx, req);
  std::vector<v1::HistoryChunk> out;
  for (v1::HistoryChunk chunk; reader->Read(&chunk);) out.push_back(chunk);
  check(reader->Finish(), c);
  return out;
}

std::vector<v1::HistorySample> fetch_history(const Conn& c, const std::string& run_id) {
  std::vector<v1::HistorySample> out;
  for (const auto& chunk : fetch_history_chunks(c, run_id))
    out.insert(out.end(), chunk.samples().begin(), chunk.samples().end());
  return out;
}

std::vector<v1::Dataset> fetch_datasets(const Conn& c) {
  auto stub = v1::DatasetService::NewStub(c.channel);
  v1::ListDatasetsResponse list;
  {
    grpc::ClientContext ctx;
    c.setup(ctx);
    check(stub->ListDatasets(&ctx, v1::ListDatasetsRequest(), &list), c);
  }
  std::vector<v1::Dataset> out;
  for (const auto& d : list.datasets()) {
    grpc::ClientContext ctx;
    c.setup(ctx);
    v1::GetDatasetRequest req;
    req.set_dataset_id(d.dataset_id());
    check(stub->GetDataset(&ctx, req, &out.emplace_back()), c);
  }
  return out;
}

}  // namespace furrow::client
