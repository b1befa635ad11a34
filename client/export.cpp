#include "export.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "furrow/spec/spec_io.h"
#include "furrow/v1/study_service.grpc.pb.h"
#include "history_csv.h"
#include "standalone_page.h"

namespace furrow::client {
namespace v1 = furrow::v1;
namespace {

void ok_or_throw(const grpc::Status& st, const std::string& what) {
  if (st.ok()) return;
  const char* kind = st.error_code() == grpc::StatusCode::NOT_FOUND           ? "not found"
                     : st.error_code() == grpc::StatusCode::UNAVAILABLE       ? "server unavailable"
                     : st.error_code() == grpc::StatusCode::PERMISSION_DENIED ? "permission denied"
                     : st.error_code() == grpc::StatusCode::UNAUTHENTICATED   ? "unauthenticated"
                                                                              : "error";
  throw std::runtime_error(std::string(kind) + ": " + what + ": " + st.error_message());
}


void write_file(const std::filesystem::path& p, const std::string& text,
                std::vector<std::filesystem::path>& written) {
  std::ofstream out(p, std::ios::binary);
  if (!out || !(out << text) || !out.flush())
    throw std::runtime_error("cannot write " + p.string());
  written.push_back(p);
}

// The dashboard's run page as one file (standalone_page.h): provenance, the force histories, the
// disturbance pictures and the spec, drawn by the dashboard's own scripts.
std::string run_page(const v1::Study& study, const v1::Run& run,
                     const std::vector<v1::HistoryChunk>& chunks) {
  Embed embed;
  embed.made_by = "furrow export";
  embed.params = {{"id", run.run_id()}, {"study", study.study_id()}};
  embed.answers["/api/contract"] = contract_tables();
  embed.answers["/api/runs/" + run.run_id() + "?study=" + study.study_id()] = {
      {"study", message_json(study)}, {"run", message_json(run)}};
  nlohmann::json history = nlohmann::json::array();
  for (const auto& chunk : chunks) history.push_back(message_json(chunk));
  embed.answers["/api/runs/" + run.run_id() + "/history"] = {{"run_id", run.run_id()},
                                                             {"chunks", history}};
  return standalone_page("run.html", "furrow export · run " + run.run_id(), embed);
}

}  // namespace

std::string fetch_snapshot(const std::shared_ptr<grpc::Channel>& channel, const CallSetup& setup,
                           const std::string& run_id) {
  auto stub = v1::StudyService::NewStub(channel);
  grpc::ClientContext ctx;
  setup(ctx, 300);
  v1::GetSnapshotRequest req;
  req.set_run_id(run_id);
  auto reader = stub->GetSnapshot(&ctx, req);
  std::string data;
  std::int64_t total = -1;
  v1::SnapshotChunk c;
  while (reader->Read(&c)) {
    if (c.offset() != static_cast<std::int64_t>(data.size()))
      throw std::runtime_error("snapshot of " + run_id + ": chunk out of order");
    total = c.total_bytes();
    data += c.data();
  }
  ok_or_throw(reader->Finish(), "snapshot of " + run_id);
  if (static_cast<std::int64_t>(data.size()) != total)
    throw std::runtime_error("snapshot of " + run_id + ": " + std::to_string(data.size()) +
                             " bytes of " + std::to_string(total) + " arrived");
  return data;
}

std::vector<std::filesystem::path> export_run(const std::shared_ptr<grpc::Channel>& channel,
                                              const CallSetup& setup, const std::string& run_id,
                                              const std::filesystem::path& dir) {
  // The study id is the run id without its "-r<index>" suffix.
  const auto cut = run_id.rfind("-r");
  if (cut == std::string::npos) throw std::runtime_error("RUN: not a run id (STUDY-r<index>)");
  auto stub = v1::StudyService::NewStub(channel);
  // Page through the study's runs until this one (a loop study's do not fit one message).
  v1::GetResultsResponse res;
  const v1::Run* run = nullptr;
  std::string token;
  do {
    grpc::ClientContext ctx;
    setup(ctx, 60);
    v1::GetResultsRequest req;
    req.set_study_id(run_id.substr(0, cut));
    req.set_page_size(200);
    req.set_page_token(token);
    ok_or_throw(stub->GetResults(&ctx, req, &res), "run " + run_id);
    for (const auto& r : res.runs())
      if (r.run_id() == run_id) run = &r;
    token = res.next_page_token();
  } while (run == nullptr && !token.empty());
  if (run == nullptr) throw std::runtime_error("not found: no run '" + run_id + "'");

  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> written;
  std::vector<v1::HistoryChunk> chunks;
  {
    grpc::ClientContext ctx;
    setup(ctx, 120);
    v1::GetHistoryRequest req;
    req.set_run_id(run_id);
    auto reader = stub->GetHistory(&ctx, req);
    for (v1::HistoryChunk chunk; reader->Read(&chunk);) chunks.push_back(chunk);
    ok_or_throw(reader->Finish(), "history of " + run_id);
  }
  std::string csv = history_csv_header();
  for (const auto& chunk : chunks)
    for (const auto& h : chunk.samples()) csv += history_csv_line(h);
  write_file(dir / "history.csv", csv, written);
  write_file(dir / "run.json", furrow::spec::to_json(*run) + "\n", written);
  write_file(dir / "run.html", run_page(res.study(), *run, chunks), written);
  if (run->state() == v1::RUN_STATE_SUCCEEDED) {
    if (run->summary().has_snapshot()) {
      write_file(dir / "snapshot.vtp", fetch_snapshot(channel, setup, run_id), written);
    } else if (run->spec().measure().snapshots()) {
      std::fprintf(stderr, "furrow: note: run %s asked for a snapshot but none was stored\n",
                   run_id.c_str());
    }
  }
  return written;
}

}  // namespace furrow::client
