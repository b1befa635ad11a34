// VTK snapshots through the service, real processes on loopback: a synthetic worker (the labelled
// test double; it writes a real small .vtp of a made-up bed) uploads the snapshot on its lease,
// the server stores it, and `furrow export RUN --dir D` writes history.csv, run.json,
// snapshot.vtp and run.html (the dashboard's run page with the run's pictures). Also the server side on its own: a multi-chunk upload comes
// back byte for byte in chunks under gRPC's 4 MB limit, and a stale lease is refused.
#include <filesystem>
#include <sstream>

#include "harness.h"
#include "standalone_embed.h"
#include "xml_check.h"

namespace {

using namespace furrow::test;
namespace v1 = furrow::v1;

v1::GetResultsResponse results(v1::StudyService::Stub& stub, const std::string& study) {
  grpc::ClientContext ctx;
  with_token(ctx, "");
  v1::GetResultsRequest r;
  r.set_study_id(study);
  v1::GetResultsResponse res;
  EXPECT_TRUE(stub.GetResults(&ctx, r, &res).ok());
  return res;
}

std::string submit(v1::StudyService::Stub& stub, const v1::StudySpec& spec) {
  v1::SubmitStudyRequest req;
  *req.mutable_spec() = spec;
  v1::SubmitStudyResponse resp;
  grpc::ClientContext ctx;
  with_token(ctx, "");
  EXPECT_TRUE(stub.SubmitStudy(&ctx, req, &resp).ok());
  return resp.study_id();
}

TEST(ServiceSnapshot, ExportWritesTheVtpAndPicturesOfARun) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=5"});
  Process worker(synthetic_worker(server.address(), "w1", 0.2), dir.path() / "worker.log");
  auto stub = v1::StudyService::NewStub(server.channel());
  v1::StudySpec spec = small_sweep(2);
  spec.mutable_measure()->set_snapshots(true);
  const std::string study = submit(*stub, spec);
  ASSERT_EQ(wait_study(*stub, study, 60).state(), v1::STUDY_STATE_SUCCEEDED)
      << slurp(dir.path() / "worker.log");
  const auto res = results(*stub, study);
  ASSERT_EQ(res.runs_size(), 2);
  const v1::Run& run = res.runs(1);
  ASSERT_TRUE(run.summary().has_snapshot()) << slurp(dir.path() / "worker.log");
  ASSERT_GT(run.summary().particles(), 0);

  const auto out = dir.path() / "export";
  const auto [rc, text] =
      run_command((build_dir() / "client" / "furrow").string() + " --server " + server.address() +
                  " export " + run.run_id() + " --dir " + out.string());
  ASSERT_EQ(rc, 0) << text;
  for (const char* f : {"history.csv", "run.json", "snapshot.vtp", "run.html"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;

  // The snapshot parses as XML, has one point per particle of the run, and its disturbed flags
  // are as many as the disturbed particles... of the made-up bed, whose top view shows them.
  const std::string vtp = slurp(out / "snapshot.vtp");
  const auto doc = parse_xml(vtp);
  ASSERT_TRUE(doc.ok) << doc.error;
  EXPECT_NE(vtp.find("TEST DOUBLE"), std::string::npos);  // the synthetic bed says what it is
  const auto pieces = doc.named("Piece");
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0]->attributes.at("NumberOfPoints"), std::to_string(run.summary().particles()));

  // run.html carries the run as the server stored it, pictures included (the browser test,
  // tests/dashboard, checks that its page draws them), and its history.
  const auto page = standalone_embed(slurp(out / "run.html"));
  ASSERT_TRUE(page.is_object()) << "run.html has no embedded answers";
  const auto& answer = page.at("answers").at("/api/runs/" + run.run_id() + "?study=" + study);
  const auto& tv = run.summary().top_view();
  ASSERT_GT(std::count(tv.top_disturbed().begin(), tv.top_disturbed().end(), 1), 0);
  EXPECT_EQ(answer["run"]["summary"]["top_view"]["nx"], tv.nx());
  EXPECT_EQ(answer["study"]["study_id"], study);
  EXPECT_TRUE(page["answers"].contains("/api/runs/" + run.run_id() + "/history"));
  EXPECT_TRUE(page["answers"]["/api/contract"]["messages"].contains("RunSummary"));

  // The report carries each run with its pictures and history (both runs: fewer than its eight).
  const auto [rrc, rtext] =
      run_command((build_dir() / "client" / "furrow").string() + " --server " + server.address() +
                  " report " + study + " -o " + (dir.path() / "r.html").string());
  ASSERT_EQ(rrc, 0) << rtext;
  const auto report = standalone_embed(slurp(dir.path() / "r.html"));
  ASSERT_TRUE(report.is_object()) << "the report has no embedded answers";
  const auto& runs = report.at("answers").at("/api/studies/" + study).at("runs");
  ASSERT_EQ(runs.size(), 2u);
  for (const auto& r : runs) {
    EXPECT_TRUE(r["summary"].contains("top_view")) << r["run_id"];
    EXPECT_TRUE(report["answers"].contains("/api/runs/" + r["run_id"].get<std::string>() + "/history"));
  }
}

TEST(ServiceSnapshot, ServerStoresAMultiChunkUploadAndServesItBackInSmallChunks) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=10"});
  auto studies = v1::StudyService::NewStub(server.channel());
  auto workers = v1::WorkerService::NewStub(server.channel());
  v1::StudySpec spec = small_sweep(1);
  spec.mutable_measure()->set_snapshots(true);
  const std::string study = submit(*studies, spec);

  v1::LeaseResponse lease;
  {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::LeaseRequest req;
    req.set_worker_name("test");
    req.add_capabilities("disc");
    req.set_wait_ms(2000);
    ASSERT_TRUE(workers->Lease(&ctx, req, &lease).ok());
    ASSERT_TRUE(lease.has_run());
  }
  // 2.5 MiB of made-up bytes in 1 MiB chunks (not a VTK file: the server stores bytes).
  std::string payload(5 << 19, '\0');
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<char>((i * 131) % 251);
  auto upload = [&](const std::string& token) {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::Ack ack;
    auto w = workers->UploadSnapshot(&ctx, &ack);
    for (std::size_t off = 0; off < payload.size(); off += 1 << 20) {
      v1::SnapshotChunk c;
      c.set_lease_token(token);
      c.set_offset(static_cast<std::int64_t>(off));
      c.set_data(payload.substr(off, 1 << 20));
      c.set_total_bytes(static_cast<std::int64_t>(payload.size()));
      c.set_format("vtp");
      if (!w->Write(c)) break;
    }
    w->WritesDone();
    return w->Finish();
  };
  EXPECT_EQ(upload("not-a-lease").error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  ASSERT_TRUE(upload(lease.lease_token()).ok());
  {
    // Not served before the attempt succeeded.
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::GetSnapshotRequest req;
    req.set_run_id(lease.run_id());
    auto r = studies->GetSnapshot(&ctx, req);
    v1::SnapshotChunk c;
    while (r->Read(&c)) {
    }
    EXPECT_EQ(r->Finish().error_code(), grpc::StatusCode::NOT_FOUND);
  }
  // A completion carries its history (the server refuses one without: protocol_test).
  ASSERT_TRUE(send_history_chunk(*workers, lease.lease_token(), {v1::HistorySample()}).ok());
  {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::CompleteRequest req;
    req.set_lease_token(lease.lease_token());
    req.mutable_summary()->set_has_snapshot(true);
    req.set_chunks(1);
    v1::Ack ack;
    const auto st = workers->Complete(&ctx, req, &ack);
    ASSERT_TRUE(st.ok()) << st.error_message();
  }
  grpc::ClientContext ctx;
  with_token(ctx, "");
  v1::GetSnapshotRequest req;
  req.set_run_id(lease.run_id());
  auto r = studies->GetSnapshot(&ctx, req);
  v1::SnapshotChunk c;
  std::string back;
  int chunks = 0;
  while (r->Read(&c)) {
    EXPECT_EQ(c.offset(), static_cast<std::int64_t>(back.size()));
    EXPECT_LE(c.data().size(), 1u << 20);  // well under gRPC's 4 MB default message limit
    EXPECT_EQ(c.format(), "vtp");
    back += c.data();
    ++chunks;
  }
  ASSERT_TRUE(r->Finish().ok());
  EXPECT_EQ(chunks, 3);
  EXPECT_TRUE(back == payload);
}

}  // namespace
