// The API's refusals: invalid specs (INVALID_ARGUMENT naming the field, nothing stored), auth
// (UNAUTHENTICATED / PERMISSION_DENIED), stale leases, and cancellation reaching a running
// worker's stream.
#include <google/protobuf/unknown_field_set.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <tuple>

#include "harness.h"

namespace {

using namespace furrow::test;
namespace v1 = furrow::v1;

grpc::Status submit(v1::StudyService::Stub& stub, const v1::StudySpec& spec,
                    const std::string& token = "", std::string* id = nullptr) {
  v1::SubmitStudyRequest req;
  *req.mutable_spec() = spec;
  v1::SubmitStudyResponse resp;
  grpc::ClientContext ctx;
  with_token(ctx, token);
  const auto st = stub.SubmitStudy(&ctx, req, &resp);
  if (id) *id = resp.study_id();
  return st;
}

int studies(v1::StudyService::Stub& stub, const std::string& token = "") {
  grpc::ClientContext ctx;
  with_token(ctx, token);
  v1::ListStudiesResponse resp;
  EXPECT_TRUE(stub.ListStudies(&ctx, v1::ListStudiesRequest(), &resp).ok());
  return resp.studies_size();
}

// A bad-input case: what it is, the field its refusal must name, how it spoils a good spec.
struct Case {
  std::string what, field;
  std::function<void(v1::StudySpec&)> spoil;
};

TEST(ServiceProtocol, InvalidSpecsNameTheFieldAndStoreNothing) {
  TempDir dir;
  Server server(dir.path(), {});
  auto stub = v1::StudyService::NewStub(server.channel());
  const std::vector<Case> cases = {
      {"NaN", "soil.friction",
       [](auto& s) { s.mutable_soil()->set_friction(std::numeric_limits<double>::quiet_NaN()); }},
      {"negative depth", "grid.depth_m[0]", [](auto& s) { s.mutable_grid()->add_depth_m(-0.05); }},
      {"400 degree gang", "grid.gang_angle_deg[1]",
       [](auto& s) { s.mutable_grid()->set_gang_angle_deg(1, 400); }},
      {"1e9 particles", "soil.particle_diameter_m",
       [](auto& s) {
         s.set_fidelity(v1::FIDELITY_PAPER);
         s.mutable_soil()->set_particle_diameter_m(0.001);
         s.mutable_soil()->set_bed_depth_m(1.0);
       }},
      {"malformed STL", "tools[0].mesh.stl",
       [](auto& s) {
         auto* m = s.mutable_tools(0)->mutable_mesh();
         m->set_stl("solid broken\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n");
         m->set_unit_m(0.001);
       }},
      {"unknown field", "grid",
       [](auto& s) {
         s.mutable_grid()
             ->GetReflection()
             ->MutableUnknownFields(s.mutable_grid())
             ->AddVarint(99, 1);
       }},
  };
  for (const auto& c : cases) {
    v1::StudySpec spec = small_sweep(3);
    c.spoil(spec);
    const auto st = submit(*stub, spec);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.what;
    EXPECT_EQ(st.error_message().rfind(c.field, 0), 0u) << c.what << ": " << st.error_message();
  }
  EXPECT_EQ(studies(*stub), 0);

  // Through the CLI: an unknown YAML field is one line naming it, exit code non-zero.
  std::ofstream(dir.path() / "bad.yaml") << "kind: sweep\ntools: [{disc: {}}]\ngang_angel_deg: 3\n";
  auto [rc, out] =
      run_command((build_dir() / "client" / "furrow").string() + " --server=" + server.address() +
                  " submit " + (dir.path() / "bad.yaml").string());
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("gang_angel_deg"), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_EQ(studies(*stub), 0);
}

// A guessable token or bearer tokens in the clear on a network address stop the server at
// start, each with a message that says what to do.
TEST(ServiceProtocol, ShortTokensAndRemotePlaintextStopTheServer) {
  TempDir dir;
  const std::string start = (build_dir() / "server" / "furrow-server").string() +
                            " --db=" + (dir.path() / "furrow.db").string() + " --port=0";
  std::ofstream(dir.path() / "short") << "# token role name\nc-secret client alice\n";
  auto [rc, out] = run_command(start + " --tokens=" + (dir.path() / "short").string());
  EXPECT_NE(rc, 0) << out;
  EXPECT_NE(out.find("short:2: the token is 8 characters; at least 16"), std::string::npos) << out;
  std::ofstream(dir.path() / "tokens") << "c-secret-0123456789 client alice\n";
  std::tie(rc, out) =
      run_command(start + " --listen=0.0.0.0 --tokens=" + (dir.path() / "tokens").string());
  EXPECT_NE(rc, 0) << out;
  EXPECT_NE(out.find("refusing plaintext on non-loopback address 0.0.0.0"), std::string::npos)
      << out;
  // Local workers with no worker token to give them: a clear error and exit 1 (it used to abort
  // with std::terminate, the message unprinted, once the lease reaper had started).
  std::tie(rc, out) =
      run_command(start + " --workers=1 --tokens=" + (dir.path() / "tokens").string());
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("--workers needs a worker or admin token"), std::string::npos) << out;
}

TEST(ServiceProtocol, TokensAndRoles) {
  TempDir dir;
  std::ofstream(dir.path() / "tokens") << "# token role name\n"
                                          "c-secret-0123456789 client alice\n"
                                          "w-secret-0123456789 worker pool\n"
                                          "a-secret-0123456789 admin ops\n";
  Server server(dir.path(), {"--tokens=" + (dir.path() / "tokens").string()});
  auto stub = v1::StudyService::NewStub(server.channel());
  auto workers = v1::WorkerService::NewStub(server.channel());
  EXPECT_EQ(submit(*stub, small_sweep(1)).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(submit(*stub, small_sweep(1), "nope").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(submit(*stub, small_sweep(1), "w-secret-0123456789").error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_TRUE(submit(*stub, small_sweep(1), "c-secret-0123456789").ok());
  EXPECT_TRUE(submit(*stub, small_sweep(1), "a-secret-0123456789").ok());
  auto lease = [&](const std::string& token) {
    grpc::ClientContext ctx;
    with_token(ctx, token);
    v1::LeaseResponse r;
    return workers->Lease(&ctx, any_tool_lease(), &r);
  };
  EXPECT_EQ(lease("").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(lease("c-secret-0123456789").error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_TRUE(lease("w-secret-0123456789").ok());
  EXPECT_EQ(studies(*stub, "c-secret-0123456789"), 1);  // its own (ownership: below)
  EXPECT_EQ(studies(*stub, "a-secret-0123456789"), 2);  // everyone's
  // The worker recorded on a run is its token's name, whatever it claims to be.
  grpc::ClientContext ctx;
  with_token(ctx, "w-secret-0123456789");
  v1::LeaseRequest claim = any_tool_lease();
  claim.set_worker_name("ops");
  v1::LeaseResponse r;
  ASSERT_TRUE(workers->Lease(&ctx, claim, &r).ok());
  ASSERT_TRUE(r.has_run());
  grpc::ClientContext c2;
  with_token(c2, "a-secret-0123456789");
  v1::GetResultsRequest req;
  req.set_study_id(r.run_id().substr(0, r.run_id().rfind("-r")));  // run ids are STUDY-rN
  v1::GetResultsResponse res;
  ASSERT_TRUE(stub->GetResults(&c2, req, &res).ok()) << "run " << r.run_id();
  bool found = false;
  for (const auto& run : res.runs())
    if (run.run_id() == r.run_id()) {
      found = true;
      EXPECT_EQ(run.worker(), "pool/ops");
    }
  EXPECT_TRUE(found);
}

// ListWorkers: every worker that called Lease, busy or idle, with the runs it holds; a run of a
// study the caller may not see is counted, not named; a reader may list, a worker may not.
TEST(ServiceProtocol, ListWorkersShowsIdleAndBusyWorkersAndHidesOtherOwnersRuns) {
  TempDir dir;
  std::ofstream(dir.path() / "tokens") << "c-alice-0123456789 client alice\n"
                                          "r-alice-0123456789 reader alice\n"
                                          "c-bobby-0123456789 client bob\n"
                                          "w-secret-0123456789 worker pool\n";
  Server server(dir.path(), {"--tokens=" + (dir.path() / "tokens").string()});
  auto stub = v1::StudyService::NewStub(server.channel());
  auto workers = v1::WorkerService::NewStub(server.channel());
  std::string alice_study, bob_study;
  ASSERT_TRUE(submit(*stub, small_sweep(1), "c-alice-0123456789", &alice_study).ok());
  ASSERT_TRUE(submit(*stub, small_sweep(1), "c-bobby-0123456789", &bob_study).ok());
  auto lease = [&](const std::string& name, std::vector<std::string> caps, int threads) {
    grpc::ClientContext ctx;
    with_token(ctx, "w-secret-0123456789");
    v1::LeaseRequest req;
    req.set_worker_name(name);
    req.set_threads(threads);
    for (const auto& c : caps) req.add_capabilities(c);
    v1::LeaseResponse r;
    EXPECT_TRUE(workers->Lease(&ctx, req, &r).ok());
    return r;
  };
  const auto first = lease("a", {"disc", "hoe", "blade", "vane", "mesh"}, 2);  // first submitted
  const auto second = lease("b", {"disc", "hoe", "blade", "vane", "mesh"}, 1);
  const auto idle = lease("idle", {"vane"}, 4);  // no vane run queued: nothing leased
  ASSERT_TRUE(first.has_run() && second.has_run());
  EXPECT_FALSE(idle.has_run());
  EXPECT_EQ(first.run_id().rfind(alice_study, 0), 0u);
  EXPECT_EQ(second.run_id().rfind(bob_study, 0), 0u);
  auto list = [&](const std::string& token, v1::ListWorkersResponse* out) {
    grpc::ClientContext ctx;
    with_token(ctx, token);
    return stub->ListWorkers(&ctx, v1::ListWorkersRequest(), out);
  };
  for (const std::string token : {"c-alice-0123456789", "r-alice-0123456789"}) {
    SCOPED_TRACE(token);
    v1::ListWorkersResponse res;
    ASSERT_TRUE(list(token, &res).ok());
    ASSERT_EQ(res.workers_size(), 3);
    std::map<std::string, v1::Worker> by;
    for (const auto& w : res.workers()) by[w.name()] = w;
    const v1::Worker &a = by["pool/a"], &b = by["pool/b"], &i = by["pool/idle"];
    ASSERT_EQ(a.run_ids_size(), 1);
    EXPECT_EQ(a.run_ids(0), first.run_id());
    EXPECT_EQ(a.hidden_runs(), 0);
    EXPECT_EQ(a.threads(), 2);
    EXPECT_EQ(b.run_ids_size(), 0);  // bob's run: counted, not named
    EXPECT_EQ(b.hidden_runs(), 1);
    EXPECT_EQ(i.run_ids_size() + i.hidden_runs(), 0);
    EXPECT_EQ(i.threads(), 4);
    ASSERT_EQ(i.capabilities_size(), 1);
    EXPECT_EQ(i.capabilities(0), "vane");
    for (const auto* w : {&a, &b, &i}) EXPECT_GT(w->last_seen_unix_ms(), 0);
  }
  v1::ListWorkersResponse res;
  EXPECT_EQ(list("", &res).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(list("w-secret-0123456789", &res).error_code(), grpc::StatusCode::PERMISSION_DENIED);
}

// Ownership (docs/service.md, "Tokens, roles and ownership"): a client sees, reads and cancels
// its own studies only (another's answers NOT_FOUND, like a missing id), an admin all; a reader
// token of the same name sees what that client sees and can change nothing; datasets likewise;
// every submit, cancel and dataset addition is in the audit table with the token's name.
TEST(ServiceProtocol, OwnersSeeTheirOwnAndTheAuditSaysWho) {
  TempDir dir;
  std::ofstream(dir.path() / "tokens") << "alice-secret-0123456789 client alice\n"
                                          "bob-secret-01234567890 client bob\n"
                                          "alice-dashboard-012345 reader alice\n"
                                          "ops-secret-01234567890 admin ops\n";
  Server server(dir.path(), {"--tokens=" + (dir.path() / "tokens").string()});
  auto stub = v1::StudyService::NewStub(server.channel());
  auto data = v1::DatasetService::NewStub(server.channel());
  const std::string alice = "alice-secret-0123456789", bob = "bob-secret-01234567890",
                    reader = "alice-dashboard-012345", ops = "ops-secret-01234567890";
  std::string a_id, b_id;
  ASSERT_TRUE(submit(*stub, small_sweep(1), alice, &a_id).ok());
  ASSERT_TRUE(submit(*stub, small_sweep(1), bob, &b_id).ok());
  EXPECT_EQ(submit(*stub, small_sweep(1), reader).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(studies(*stub, alice), 1);
  EXPECT_EQ(studies(*stub, bob), 1);
  EXPECT_EQ(studies(*stub, reader), 1);
  EXPECT_EQ(studies(*stub, ops), 2);
  auto get = [&](const std::string& token, const std::string& id, v1::Study* out = nullptr) {
    grpc::ClientContext ctx;
    with_token(ctx, token);
    v1::GetStudyRequest req;
    req.set_study_id(id);
    v1::Study st;
    const auto status = stub->GetStudy(&ctx, req, &st);
    if (out) *out = st;
    return status.error_code();
  };
  v1::Study seen;
  EXPECT_EQ(get(alice, a_id, &seen), grpc::StatusCode::OK);
  EXPECT_EQ(seen.owner(), "alice");
  EXPECT_EQ(get(alice, b_id), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(get(reader, a_id), grpc::StatusCode::OK);
  EXPECT_EQ(get(reader, b_id), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(get(ops, b_id), grpc::StatusCode::OK);
  auto results = [&](const std::string& token, const std::string& id) {
    grpc::ClientContext ctx;
    with_token(ctx, token);
    v1::GetResultsRequest req;
    req.set_study_id(id);
    v1::GetResultsResponse res;
    return stub->GetResults(&ctx, req, &res).error_code();
  };
  EXPECT_EQ(results(alice, b_id), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(results(bob, b_id), grpc::StatusCode::OK);
  auto history = [&](const std::string& token, const std::string& run_id) {
    grpc::ClientContext ctx;
    with_token(ctx, token);
    v1::GetHistoryRequest req;
    req.set_run_id(run_id);
    auto reader_stream = stub->GetHistory(&ctx, req);
    v1::HistoryChunk c;
    while (reader_stream->Read(&c)) {
    }
    return reader_stream->Finish().error_code();
  };
  EXPECT_EQ(history(alice, b_id + "-r0"), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(history(bob, b_id + "-r0"), grpc::StatusCode::OK);
  auto cancel = [&](const std::string& token, const std::string& id) {
    grpc::ClientContext ctx;
    with_token(ctx, token);
    v1::CancelStudyRequest req;
    req.set_study_id(id);
    v1::CancelStudyResponse r;
    return stub->CancelStudy(&ctx, req, &r).error_code();
  };
  EXPECT_EQ(cancel(alice, b_id), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(cancel(reader, a_id), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(cancel(ops, b_id), grpc::StatusCode::OK);
  EXPECT_EQ(cancel(alice, a_id), grpc::StatusCode::OK);
  // The same idempotency key from two owners makes two studies.
  auto submit_keyed = [&](const std::string& token) {
    v1::SubmitStudyRequest req;
    *req.mutable_spec() = small_sweep(1);
    req.set_idempotency_key("nightly");
    v1::SubmitStudyResponse resp;
    grpc::ClientContext ctx;
    with_token(ctx, token);
    EXPECT_TRUE(stub->SubmitStudy(&ctx, req, &resp).ok());
    return resp.study_id();
  };
  const std::string ka = submit_keyed(alice), kb = submit_keyed(bob);
  EXPECT_NE(ka, kb);
  EXPECT_EQ(submit_keyed(alice), ka);
  // Datasets: the adder's.
  v1::AddDatasetRequest add;
  add.mutable_dataset()->set_name("bin");
  add.mutable_dataset()->mutable_soil()->set_preset("sandy_loam");
  auto* row = add.mutable_dataset()->add_rows();
  row->set_tool("disc");
  row->mutable_point()->set_gang_angle_deg(10);
  row->mutable_point()->set_depth_m(0.0375);
  row->mutable_point()->set_speed_m_s(2.22);
  auto* m = row->add_measurements();
  m->set_output("draft_n");
  m->set_value(18);
  v1::AddDatasetResponse added;
  {
    grpc::ClientContext ctx;
    with_token(ctx, alice);
    ASSERT_TRUE(data->AddDataset(&ctx, add, &added).ok());
  }
  auto datasets = [&](const std::string& token) {
    grpc::ClientContext ctx;
    with_token(ctx, token);
    v1::ListDatasetsResponse r;
    EXPECT_TRUE(data->ListDatasets(&ctx, v1::ListDatasetsRequest(), &r).ok());
    return r.datasets_size();
  };
  EXPECT_EQ(datasets(alice), 1);
  EXPECT_EQ(datasets(reader), 1);
  EXPECT_EQ(datasets(bob), 0);
  EXPECT_EQ(datasets(ops), 1);
  {
    grpc::ClientContext ctx;
    with_token(ctx, bob);
    v1::GetDatasetRequest req;
    req.set_dataset_id(added.dataset_id());
    v1::Dataset d;
    EXPECT_EQ(data->GetDataset(&ctx, req, &d).error_code(), grpc::StatusCode::NOT_FOUND);
  }
  // The audit table: who did what, in order.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(server.db().c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT actor, action, object_id FROM audit ORDER BY seq", -1,
                               &st, nullptr),
            SQLITE_OK);
  std::vector<std::string> rows;
  while (sqlite3_step(st) == SQLITE_ROW) {
    rows.push_back(std::string(reinterpret_cast<const char*>(sqlite3_column_text(st, 0))) + " " +
                   reinterpret_cast<const char*>(sqlite3_column_text(st, 1)) + " " +
                   reinterpret_cast<const char*>(sqlite3_column_text(st, 2)));
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  const std::vector<std::string> expected = {
      "alice submit " + a_id, "bob submit " + b_id,  "ops cancel " + b_id,
      "alice cancel " + a_id, "alice submit " + ka,  "bob submit " + kb,
      "alice add_dataset " + added.dataset_id()};
  EXPECT_EQ(rows, expected);
}

TEST(ServiceProtocol, StaleLeaseIsRefusedAndCancellationReachesTheWorker) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=0.5"});
  auto stub = v1::StudyService::NewStub(server.channel());
  auto workers = v1::WorkerService::NewStub(server.channel());
  std::string id;
  ASSERT_TRUE(submit(*stub, small_sweep(1), "", &id).ok());
  auto lease = [&] {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::LeaseRequest req = any_tool_lease();
    req.set_worker_name("raw");
    req.set_wait_ms(2000);
    v1::LeaseResponse r;
    EXPECT_TRUE(workers->Lease(&ctx, req, &r).ok());
    return r;
  };
  const v1::LeaseResponse first = lease();
  ASSERT_TRUE(first.has_run());
  EXPECT_EQ(first.attempt(), 1);
  // No heartbeat: the lease expires and the run is queued again, as attempt 2.
  const v1::LeaseResponse second = lease();
  ASSERT_TRUE(second.has_run());
  EXPECT_EQ(second.run_id(), first.run_id());
  EXPECT_EQ(second.attempt(), 2);
  {
    // A late completion on the first lease is refused and changes nothing.
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::CompleteRequest c;
    c.set_lease_token(first.lease_token());
    v1::Ack ack;
    EXPECT_EQ(workers->Complete(&ctx, c, &ack).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  }
  {
    // A chunk out of sequence is refused.
    grpc::ClientContext ctx;
    with_token(ctx, "");
    auto stream = workers->Report(&ctx);
    v1::WorkerReport r;
    r.set_lease_token(second.lease_token());
    r.set_heartbeat(true);
    ASSERT_TRUE(stream->Write(r));
    v1::ServerDirective d;
    ASSERT_TRUE(stream->Read(&d));
    EXPECT_EQ(d.next_sequence(), 0);
    v1::WorkerReport chunk;
    chunk.mutable_chunk()->set_sequence(5);
    chunk.mutable_chunk()->add_samples()->set_step(0);
    stream->Write(chunk);
    while (stream->Read(&d)) {
    }
    EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::OUT_OF_RANGE);
  }
  // Cancel the study while the second lease is live: the worker's next heartbeat is answered
  // with cancel, and the run ends cancelled.
  grpc::ClientContext ctx;
  with_token(ctx, "");
  auto stream = workers->Report(&ctx);
  v1::WorkerReport beat;
  beat.set_lease_token(second.lease_token());
  beat.set_heartbeat(true);
  ASSERT_TRUE(stream->Write(beat));
  v1::ServerDirective d;
  ASSERT_TRUE(stream->Read(&d));
  EXPECT_FALSE(d.cancel());
  {
    grpc::ClientContext c2;
    with_token(c2, "");
    v1::CancelStudyRequest req;
    req.set_study_id(id);
    v1::CancelStudyResponse resp;
    ASSERT_TRUE(stub->CancelStudy(&c2, req, &resp).ok());
    EXPECT_EQ(resp.runs_cancelled(), 1);
  }
  // The server may already have answered the stream's first heartbeat with cancel and closed
  // it, in which case this write fails: either way a cancel directive must be waiting.
  stream->Write(beat);
  bool cancelled = false;
  while (stream->Read(&d)) cancelled = cancelled || d.cancel();
  EXPECT_TRUE(cancelled);
  stream->Finish();
  EXPECT_EQ(wait_study(*stub, id, 5).state(), v1::STUDY_STATE_CANCELLED);
}

}  // namespace

namespace {

TEST(ServiceProtocol, TlsServesClientsAndWorkers) {
  if (run_command("command -v openssl").first != 0) GTEST_SKIP() << "openssl not installed";
  TempDir dir;
  const auto key = dir.path() / "key.pem", cert = dir.path() / "cert.pem";
  const auto [rc, out] = run_command(
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost -addext "
      "subjectAltName=IP:127.0.0.1,DNS:localhost -keyout " +
      key.string() + " -out " + cert.string());
  ASSERT_EQ(rc, 0) << out;
  Server server(dir.path(),
                {"--tls-cert=" + cert.string(), "--tls-key=" + key.string(), "--lease-seconds=2"});
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = slurp(cert);
  auto secure =
      v1::StudyService::NewStub(grpc::CreateChannel(server.address(), grpc::SslCredentials(ssl)));
  std::string id;
  ASSERT_TRUE(submit(*secure, small_sweep(1), "", &id).ok());
  // Plaintext is not served.
  EXPECT_FALSE(submit(*v1::StudyService::NewStub(server.channel()), small_sweep(1)).ok());
  auto worker = synthetic_worker(server.address(), "tls", 0.2);
  worker.push_back("--tls-ca=" + cert.string());
  Process w(worker, dir.path() / "w.log");
  EXPECT_EQ(wait_study(*secure, id, 15).state(), furrow::v1::STUDY_STATE_SUCCEEDED) << w.log();
}

}  // namespace

namespace {

TEST(ServiceProtocol, DatasetsFromCsvFeedValidationStudies) {
  TempDir dir;
  Server server(dir.path(), {});
  // The documented format (docs/datasets.md), a row measured as the mean over three tilts too.
  std::ofstream(dir.path() / "m.csv") << "# soil bin\n"
                                         "row_id,tool,gang_deg,tilt_deg,depth_m,speed_m_s,"
                                         "output,value,sd,count\n"
                                         "g10,disc,10,0,0.0375,2.22,draft_n,120,10,5\n"
                                         "g10,disc,10,0,0.0375,2.22,vertical_n,80,8,5\n"
                                         "g20,disc,20,0,0.0375,2.22,draft_n,150,12,5\n"
                                         "tilts,disc,10,0;10;20,0.0375,2.22,draft_n,18,,\n";
  const std::string cli =
      (build_dir() / "client" / "furrow").string() + " --server=" + server.address();
  auto [rc, id] = run_command(cli + " dataset add " + (dir.path() / "m.csv").string() +
                              " --name bin-2019 --soil-preset sandy_loam");
  ASSERT_EQ(rc, 0) << id;
  id.erase(id.find_last_not_of("\n") + 1);
  auto [lrc, list] = run_command(cli + " dataset list");
  EXPECT_EQ(lrc, 0);
  EXPECT_NE(list.find(id + "  bin-2019"), std::string::npos) << list;
  // `furrow dataset show`: every measured output of every row, with its point and scatter.
  auto [src, shown] = run_command(cli + " dataset show " + id);
  EXPECT_EQ(src, 0) << shown;
  EXPECT_NE(shown.find("3 rows"), std::string::npos) << shown;  // two points and a mean row
  for (const char* cell : {"draft_n", "vertical_n", "120", "80", "150", "0.0375", "2.22", "g20",
                           "0;10;20", "# soil bin"})
    EXPECT_NE(shown.find(cell), std::string::npos) << cell << "\n" << shown;
  EXPECT_NE(run_command(cli + " dataset show ds-missing").first, 0);

  auto stub = v1::StudyService::NewStub(server.channel());
  v1::StudySpec spec = small_sweep(1);
  spec.set_kind(v1::STUDY_KIND_VALIDATION);
  spec.clear_grid();
  spec.set_validation_dataset_id("ds-missing");
  const auto missing = submit(*stub, spec);
  EXPECT_EQ(missing.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(missing.error_message().rfind("validation_dataset_id", 0), 0u);
  spec.set_validation_dataset_id(id);
  std::string study;
  ASSERT_TRUE(submit(*stub, spec, "", &study).ok());
  grpc::ClientContext ctx;
  with_token(ctx, "");
  v1::GetResultsRequest r;
  r.set_study_id(study);
  v1::GetResultsResponse res;
  ASSERT_TRUE(stub->GetResults(&ctx, r, &res).ok());
  ASSERT_EQ(res.runs_size(), 5);  // one run per measured operating point, the mean row's three
  EXPECT_EQ(res.runs(1).spec().point().gang_angle_deg(), 20);
  EXPECT_EQ(res.runs(4).spec().point().tilt_angle_deg(), 20);
  EXPECT_EQ(res.runs(4).spec().label(), "row=2 tool=disc point=2");
  EXPECT_EQ(res.runs(0).spec().soil().preset(), "sandy_loam");  // the dataset's soil
  EXPECT_TRUE(res.runs(0).spec().tool().has_disc());
}

}  // namespace

namespace {

TEST(ServiceProtocol, LeasesGoByPriorityThenFirstSubmitted) {
  TempDir dir;
  Server server(dir.path(), {});
  auto stub = v1::StudyService::NewStub(server.channel());
  auto workers = v1::WorkerService::NewStub(server.channel());
  std::string low, high;
  ASSERT_TRUE(submit(*stub, small_sweep(2), "", &low).ok());
  v1::StudySpec urgent = small_sweep(1);
  urgent.set_priority(10);
  ASSERT_TRUE(submit(*stub, urgent, "", &high).ok());
  std::vector<std::string> order;
  for (int i = 0; i < 3; ++i) {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::LeaseResponse r;
    ASSERT_TRUE(workers->Lease(&ctx, any_tool_lease(), &r).ok());
    order.push_back(r.run_id());
  }
  EXPECT_EQ(order, (std::vector<std::string>{high + "-r0", low + "-r0", low + "-r1"}));
  // Capabilities: a worker that only runs hoes gets nothing from a disc-only queue.
  ASSERT_TRUE(submit(*stub, small_sweep(1)).ok());
  grpc::ClientContext ctx;
  with_token(ctx, "");
  v1::LeaseRequest hoe_only;
  hoe_only.add_capabilities("hoe");
  v1::LeaseResponse r;
  ASSERT_TRUE(workers->Lease(&ctx, hoe_only, &r).ok());
  EXPECT_FALSE(r.has_run());
  // A lease that names no capabilities, or an unknown one, matches nothing: it is refused
  // (issue 17: it used to get any kind of run).
  for (const std::string& cap : {std::string(), std::string("spaceship")}) {
    grpc::ClientContext c;
    with_token(c, "");
    v1::LeaseRequest req;
    if (!cap.empty()) req.add_capabilities(cap);
    const auto st = workers->Lease(&c, req, &r);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << cap;
    EXPECT_NE(st.error_message().find(cap.empty() ? "capabilities:" : "capabilities[0]"),
              std::string::npos)
        << st.error_message();
  }
}

}  // namespace

namespace {

// A worker that hands the same run back again and again (a retryable Fail, as on SIGTERM) does not
// keep it in the queue forever: after --max-handbacks the run fails with the reason, and hand-backs
// below the cap requeue it as before (issue 17: 41 attempts, no cap).
TEST(ServiceProtocol, HandBacksAreCappedAndTheRunFailsWithTheReason) {
  TempDir dir;
  Server server(dir.path(), {"--max-handbacks=3"});
  auto stub = v1::StudyService::NewStub(server.channel());
  auto workers = v1::WorkerService::NewStub(server.channel());
  std::string id;
  ASSERT_TRUE(submit(*stub, small_sweep(1), "", &id).ok());
  for (int k = 1; k <= 3; ++k) {
    const v1::LeaseResponse lease = lease_one(*workers, "polite");
    ASSERT_TRUE(lease.has_run()) << "hand-back " << k << ": the run was not requeued";
    grpc::ClientContext c2;
    with_token(c2, "");
    v1::FailRequest fail;
    fail.set_lease_token(lease.lease_token());
    fail.set_error("stopping");
    fail.set_retryable(true);
    v1::Ack ack;
    ASSERT_TRUE(workers->Fail(&c2, fail, &ack).ok());
  }
  const auto study = wait_study(*stub, id, 5);
  EXPECT_EQ(study.state(), v1::STUDY_STATE_FAILED);
  grpc::ClientContext ctx;
  with_token(ctx, "");
  v1::GetResultsRequest r;
  r.set_study_id(id);
  v1::GetResultsResponse res;
  ASSERT_TRUE(stub->GetResults(&ctx, r, &res).ok());
  ASSERT_EQ(res.runs_size(), 1);
  EXPECT_EQ(res.runs(0).state(), v1::RUN_STATE_FAILED);
  EXPECT_NE(res.runs(0).error().find("3 hand-backs"), std::string::npos) << res.runs(0).error();
}

}  // namespace

namespace {

// A worker cannot complete a run with a summary its history does not give (issue 17: a lease
// completed with draft 123456 N and no history was stored as succeeded): no history, no steady
// window, or a mean that is not the mean of the window's stored samples (even one inside their
// range) is refused with INVALID_ARGUMENT and nothing is stored; the honest completion of the
// same lease then succeeds.
TEST(ServiceProtocol, ACompletionThatItsHistoryContradictsIsRefused) {
  TempDir dir;
  Server server(dir.path(), {});
  auto stub = v1::StudyService::NewStub(server.channel());
  auto workers = v1::WorkerService::NewStub(server.channel());
  std::string id;
  ASSERT_TRUE(submit(*stub, small_sweep(1), "", &id).ok());
  const v1::LeaseResponse lease = lease_one(*workers, "forger");
  ASSERT_TRUE(lease.has_run());
  auto complete = [&](double draft, int chunks, bool window = true) {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::CompleteRequest c;
    c.set_lease_token(lease.lease_token());
    c.set_chunks(chunks);
    c.mutable_summary()->mutable_draft_n()->set_mean(draft);
    c.mutable_summary()->mutable_vertical_n()->set_mean(5);
    if (window) {  // the three samples below, steps 0 .. 20
      c.mutable_summary()->set_window_first_step(0);
      c.mutable_summary()->set_window_last_step(20);
    }
    v1::Ack ack;
    return workers->Complete(&ctx, c, &ack);
  };
  const auto no_history = complete(123456, 0);
  EXPECT_EQ(no_history.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(no_history.error_message().find("no history"), std::string::npos)
      << no_history.error_message();
  std::vector<v1::HistorySample> samples(3);
  for (int k = 0; k < 3; ++k) {
    samples[k].set_step(10 * k);
    samples[k].set_draft_n(10.0 * (k + 1));  // 10, 20, 30 N
    samples[k].set_vertical_n(5);
  }
  ASSERT_TRUE(send_history_chunk(*workers, lease.lease_token(), samples).ok());
  const auto forged = complete(123456, 1);
  EXPECT_EQ(forged.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(forged.error_message().find("draft_n mean 123456 is not the mean of the 3"),
            std::string::npos)
      << forged.error_message();
  // Inside the samples' range (10 .. 30 N) but not their mean (20 N): refused too.
  const auto near = complete(25, 1);
  EXPECT_EQ(near.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(near.error_message().find(": 20"), std::string::npos) << near.error_message();
  const auto no_window = complete(20, 1, false);
  EXPECT_EQ(no_window.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(no_window.error_message().find("window_first_step"), std::string::npos)
      << no_window.error_message();
  grpc::ClientContext ctx;
  with_token(ctx, "");
  v1::GetResultsRequest r;
  r.set_study_id(id);
  v1::GetResultsResponse res;
  ASSERT_TRUE(stub->GetResults(&ctx, r, &res).ok());
  ASSERT_EQ(res.runs_size(), 1);
  EXPECT_NE(res.runs(0).state(), v1::RUN_STATE_SUCCEEDED);
  EXPECT_TRUE(complete(20, 1).ok());
  EXPECT_EQ(wait_study(*stub, id, 5).state(), v1::STUDY_STATE_SUCCEEDED);
}

}  // namespace

namespace {

// A study's runs page (issue 17: `furrow status` on a ~700-run loop study failed with "Received
// message larger than max"): 10,000 runs come back in pages of 1000, each run once and in index
// order; asking for all at once is refused naming page_size; a bad token or size is refused.
TEST(ServiceProtocol, ResultsOfATenThousandRunStudyComeInPages) {
  TempDir dir;
  Server server(dir.path(), {});
  auto stub = v1::StudyService::NewStub(server.channel());
  v1::StudySpec spec = small_sweep(0);
  spec.mutable_grid()->clear_gang_angle_deg();
  // 100 x 100 points the disc can run in the test fidelity's 0.24 x 0.30 m bin (gang 0 .. 9.9
  // deg, depth 10 .. 49.6 mm): a point that does not fit is refused at submit.
  for (int k = 0; k < 100; ++k) {
    spec.mutable_grid()->add_gang_angle_deg(0.1 * k);
    spec.mutable_grid()->add_depth_m(0.01 + 0.0004 * k);
  }
  std::string id;
  ASSERT_TRUE(submit(*stub, spec, "", &id).ok());
  auto page = [&](int size, const std::string& token, v1::GetResultsResponse* res) {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::GetResultsRequest r;
    r.set_study_id(id);
    r.set_page_size(size);
    r.set_page_token(token);
    return stub->GetResults(&ctx, r, res);
  };
  v1::GetResultsResponse res;
  const auto all = page(0, "", &res);
  EXPECT_EQ(all.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(all.error_message().find("page_size"), std::string::npos) << all.error_message();
  EXPECT_EQ(page(1001, "", &res).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(page(10, "x1", &res).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  std::string token;
  int pages = 0, next_index = 0;
  do {
    v1::GetResultsResponse p;
    ASSERT_TRUE(page(1000, token, &p).ok());
    ++pages;
    for (const auto& run : p.runs())
      EXPECT_EQ(run.run_id(), id + "-r" + std::to_string(next_index++));
    token = p.next_page_token();
  } while (!token.empty() && pages < 20);
  EXPECT_EQ(pages, 10);
  EXPECT_EQ(next_index, 10000);
  // Listing studies by an unknown state is refused, not answered with nothing.
  grpc::ClientContext ctx;
  with_token(ctx, "");
  v1::ListStudiesRequest l;
  l.set_state(static_cast<v1::StudyState>(42));
  v1::ListStudiesResponse lr;
  const auto st = stub->ListStudies(&ctx, l, &lr);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("state: unknown study state 42"), std::string::npos)
      << st.error_message();
}

}  // namespace

namespace {

// A binary STL of n copies of one small triangle (1 mm legs): valid, with a surface.
std::string binary_stl(std::uint32_t n) {
  std::string stl(84 + 50ull * n, '\0');
  std::memcpy(stl.data() + 80, &n, 4);
  const float tri[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};  // normal, then three vertices
  for (std::uint32_t t = 0; t < n; ++t) std::memcpy(stl.data() + 84 + 50ull * t, tri, sizeof tri);
  return stl;
}

// The message limit is the contract's (furrow::spec::kMaxMessageBytes, 80 MiB), not gRPC's 4 MB
// default (issue 17: messages over 4 MB were refused without naming the field, so an allowed
// 64 MiB mesh could not be sent): a study with a 5 MB mesh is accepted and a worker leases and
// completes its run; over the limit the CLI refuses before sending, naming the field.
TEST(ServiceProtocol, MessagesUpToTheStatedLimitPassAndTheCliNamesTheFieldBeyond) {
  TempDir dir;
  Server server(dir.path(), {});
  auto stub = v1::StudyService::NewStub(server.channel());
  v1::StudySpec spec = small_sweep(1);
  spec.clear_tools();
  auto* mesh = spec.add_tools()->mutable_mesh();
  mesh->set_name("plate");
  mesh->set_unit_m(0.001);
  mesh->set_stl(binary_stl(100'000));  // 5,000,084 bytes
  std::string id;
  const auto st = submit(*stub, spec, "", &id);
  ASSERT_TRUE(st.ok()) << st.error_message();
  Process w(synthetic_worker(server.address(), "big", 0.2), dir.path() / "w.log");
  EXPECT_EQ(wait_study(*stub, id, 20).state(), v1::STUDY_STATE_SUCCEEDED) << w.log();

  // Over the limit: the CLI names the mesh's bytes and the limit, and sends nothing.
  {
    std::ofstream(dir.path() / "huge.stl", std::ios::binary) << binary_stl(1'700'000);  // 85 MB
    std::ofstream(dir.path() / "huge.yaml")
        << "spec_version: 1\nname: huge\nkind: sweep\nsoil: {preset: sandy_loam}\n"
           "tools: [{mesh: {name: huge, unit_m: 0.001, stl_file: huge.stl}}]\n"
           "grid: {base: {depth_m: 0.0375, speed_m_s: 2.22}}\nfidelity: test\nseed: 1\n";
  }
  const std::string cli =
      (build_dir() / "client" / "furrow").string() + " --server=" + server.address();
  const auto [rc, out] = run_command(cli + " submit " + (dir.path() / "huge.yaml").string());
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("tools[0].mesh.stl: is 85000084 bytes"), std::string::npos) << out;
  EXPECT_NE(out.find("at most 83886080 bytes"), std::string::npos) << out;
}

}  // namespace

namespace {

// Sets a numeric field of `m` by name (double or int32), through reflection, so a case table
// can name fields as the error messages do.
void set_number(google::protobuf::Message& m, const std::string& name, double v) {
  const auto* f = m.GetDescriptor()->FindFieldByName(name);
  ASSERT_NE(f, nullptr) << name;
  const auto* refl = m.GetReflection();
  if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_INT32) {
    refl->SetInt32(&m, f, static_cast<std::int32_t>(std::clamp(v, -1e9, 1e9)));
  } else {
    refl->SetDouble(&m, f, v);
  }
}

// The bad-input suite of issue 17 item 8: every range check of a study spec, each value out of
// range on both sides (and not a number), every kind of bad text, a bad mesh, a bad grid axis,
// an unknown enum or effect: each is INVALID_ARGUMENT whose message starts with the field's path,
// and nothing is stored. The ranges are the validator's (spec/src/validate.cpp, furrow/scenarios/
// ranges.h); -1e6 and 1e12 lie outside every one of them (1e9 for integers), so no case depends
// on a bound's value.
TEST(ServiceProtocol, ABadInputSuiteOfOverAHundredCasesIsRefusedByField) {
  TempDir dir;
  Server server(dir.path(), {});
  auto stub = v1::StudyService::NewStub(server.channel());
  std::vector<Case> cases;
  const double kNaN = std::numeric_limits<double>::quiet_NaN();
  auto numeric = [&](const std::string& path, const std::string& name,
                     std::function<google::protobuf::Message&(v1::StudySpec&)> target,
                     std::vector<double> values) {
    for (double v : values)
      cases.push_back({path + name + " = " + std::to_string(v), path + name,
                       [=](v1::StudySpec& s) { set_number(target(s), name, v); }});
  };
  const std::vector<double> both = {-1e6, 1e12}, all = {-1e6, 1e12, kNaN};
  for (const char* f :
       {"particle_diameter_m", "particle_density_kg_m3", "effective_modulus_pa", "stiffness_ratio",
        "friction", "bond_effective_modulus_pa", "bond_stiffness_ratio", "bond_radius_multiplier",
        "bond_tensile_strength_pa", "bond_cohesion_pa", "bond_friction_angle_deg",
        "bond_moment_factor", "normal_damping_ratio", "shear_damping_ratio", "local_damping",
        "wall_effective_modulus_pa", "wall_friction", "bed_depth_m", "bin_length_m", "bin_width_m",
        "bin_height_m", "pour_friction"})
    numeric("soil.", f, [](v1::StudySpec& s) -> google::protobuf::Message& {
      return *s.mutable_soil();
    }, std::string(f) == "friction" ? all : both);
  for (const char* f : {"diameter_m", "back_diameter_m", "thickness_m", "imposed_spin_rad_s",
                        "bearing_friction_torque_nm", "moment_of_inertia_kg_m2",
                        "lateral_offset_m"})
    numeric("tools[0].disc.", f, [](v1::StudySpec& s) -> google::protobuf::Message& {
      return *s.mutable_tools(0)->mutable_disc();
    }, both);
  for (const char* f : {"point_width_m", "rake_deg", "point_height_m", "wing_width_left_m",
                        "wing_width_right_m", "wing_sweep_deg", "wing_tilt_deg"})
    numeric("tools[0].hoe.", f, [](v1::StudySpec& s) -> google::protobuf::Message& {
      auto* h = s.mutable_tools(0)->mutable_hoe();  // a custom hoe with a valid point
      if (h->point_width_m() == 0) h->set_point_width_m(0.025);
      return *h;
    }, both);
  for (const char* f : {"width_m", "rake_deg", "thickness_m"})
    numeric("tools[0].blade.", f, [](v1::StudySpec& s) -> google::protobuf::Message& {
      auto* b = s.mutable_tools(0)->mutable_blade();
      if (b->width_m() == 0) b->set_width_m(0.06);
      return *b;
    }, both);
  for (const char* f : {"blade_count", "blade_width_m", "blade_height_m", "blade_thickness_m",
                        "insertion_speed_m_s", "rotation_rpm", "rotation_deg", "can_radius_m",
                        "insertion_modulus_pa"})
    numeric("tools[0].vane.", f, [](v1::StudySpec& s) -> google::protobuf::Message& {
      return *s.mutable_tools(0)->mutable_vane();
    }, both);
  for (const char* f : {"gang_angle_deg", "tilt_angle_deg", "depth_m", "speed_m_s"})
    numeric("grid.base.", f, [](v1::StudySpec& s) -> google::protobuf::Message& {
      return *s.mutable_grid()->mutable_base();
    }, all);
  numeric("model.", "timestep_safety_factor", [](v1::StudySpec& s) -> google::protobuf::Message& {
    return *s.mutable_model();
  }, all);
  numeric("measure.", "history_every_n_steps", [](v1::StudySpec& s) -> google::protobuf::Message& {
    return *s.mutable_measure();
  }, {-5, 1e6});
  numeric("measure.", "disturbed_threshold_m", [](v1::StudySpec& s) -> google::protobuf::Message& {
    return *s.mutable_measure();
  }, both);
  numeric("", "priority", [](v1::StudySpec& s) -> google::protobuf::Message& { return s; },
          {-1e6, 1e6});
  // The grid's axes: out of range, repeated, on each axis (small_sweep(3): gang 0, 5, 10).
  cases.push_back({"gang axis 400", "grid.gang_angle_deg[3]",
                   [](auto& s) { s.mutable_grid()->add_gang_angle_deg(400); }});
  cases.push_back({"gang axis repeated", "grid.gang_angle_deg[3]",
                   [](auto& s) { s.mutable_grid()->add_gang_angle_deg(5); }});
  cases.push_back({"tilt axis 100", "grid.tilt_angle_deg[0]",
                   [](auto& s) { s.mutable_grid()->add_tilt_angle_deg(100); }});
  cases.push_back({"depth axis -1", "grid.depth_m[0]",
                   [](auto& s) { s.mutable_grid()->add_depth_m(-1); }});
  cases.push_back({"depth axis NaN", "grid.depth_m[0]",
                   [=](auto& s) { s.mutable_grid()->add_depth_m(kNaN); }});
  cases.push_back({"speed axis 100", "grid.speed_m_s[0]",
                   [](auto& s) { s.mutable_grid()->add_speed_m_s(100); }});
  // The tool in the test fidelity's bin (0.24 x 0.30 m, bed 0.07 m) at every grid point, by the
  // worker's own placement (issue 17): a point deeper than the bed, a disc at 45 deg wider than
  // the bin, a bin too short for the disc's chord; the server names the study's field.
  cases.push_back({"depth below the test bed", "grid.depth_m",
                   [](auto& s) { s.mutable_grid()->add_depth_m(0.075); }});
  cases.push_back({"disc wider than the bin", "soil.bin_width_m", [](auto& s) {
                     s.mutable_grid()->clear_gang_angle_deg();
                     s.mutable_grid()->add_gang_angle_deg(45);
                     s.mutable_grid()->mutable_base()->set_depth_m(0.065);
                   }});
  cases.push_back({"bin shorter than the disc's chord", "soil.bin_length_m",
                   [](auto& s) { s.mutable_soil()->set_bin_length_m(0.15); }});
  // Names: plain text, bounded (broken UTF-8 is spec_test's: a C++ client cannot even send it).
  for (const auto& [what, name] : std::vector<std::pair<std::string, std::string>>{
           {"NUL in the name", std::string("a\0b", 3)},
           {"ESC in the name", "a\x1b[31mred"},
           {"OSC in the name", "a\x1b]0;title\x07"},
           {"bidi override in the name", "a\u202eb"},
           {"a 1 MiB name", std::string(1 << 20, 'a')}})
    cases.push_back({what, "name", [n = name](auto& s) { s.set_name(n); }});
  // Enums, versions, effects.
  cases.push_back({"fidelity 42", "fidelity",
                   [](auto& s) { s.set_fidelity(static_cast<v1::Fidelity>(42)); }});
  cases.push_back({"kind 42", "kind", [](auto& s) { s.set_kind(static_cast<v1::StudyKind>(42)); }});
  cases.push_back({"spec_version 99", "spec_version", [](auto& s) { s.set_spec_version(99); }});
  cases.push_back({"unknown effect", "model.effects[0].effect", [](auto& s) {
                     s.mutable_model()->add_effects()->set_effect(static_cast<v1::Effect>(999));
                   }});
  cases.push_back({"effect value NaN", "model.effects[0].value", [=](auto& s) {
                     auto* e = s.mutable_model()->add_effects();
                     e->set_effect(v1::EFFECT_ROLLING_RESISTANCE);
                     e->set_value(kNaN);
                   }});
  cases.push_back({"effect value 1e6", "model.effects[0].value", [](auto& s) {
                     auto* e = s.mutable_model()->add_effects();
                     e->set_effect(v1::EFFECT_ROLLING_RESISTANCE);
                     e->set_value(1e6);
                   }});
  cases.push_back({"unknown hoe preset", "tools[0].hoe.preset",
                   [](auto& s) { s.mutable_tools(0)->mutable_hoe()->set_preset("spaceship"); }});
  cases.push_back({"unknown soil preset", "soil.preset",
                   [](auto& s) { s.mutable_soil()->set_preset("loam"); }});
  cases.push_back({"no tool kind", "tools[0]", [](auto& s) { s.mutable_tools(0)->Clear(); }});
  // Meshes: unit, name, bytes.
  auto mesh = [](v1::StudySpec& s) {
    auto* m = s.mutable_tools(0)->mutable_mesh();
    m->set_name("m");
    m->set_unit_m(0.001);
    m->set_stl(binary_stl(1));
    return m;
  };
  cases.push_back({"mesh unit 0", "tools[0].mesh.unit_m", [=](auto& s) { mesh(s)->set_unit_m(0); }});
  cases.push_back({"mesh unit 2", "tools[0].mesh.unit_m", [=](auto& s) { mesh(s)->set_unit_m(2); }});
  cases.push_back({"mesh name with ESC", "tools[0].mesh.name",
                   [=](auto& s) { mesh(s)->set_name("m\x1b[2J"); }});
  cases.push_back({"mesh without bytes", "tools[0].mesh.stl", [=](auto& s) { mesh(s)->clear_stl(); }});
  cases.push_back({"all-zero mesh", "tools[0].mesh.stl", [=](auto& s) {
                     std::string z(84 + 50, '\0');
                     z[80] = 1;
                     mesh(s)->set_stl(z);
                   }});
  cases.push_back({"truncated binary mesh", "tools[0].mesh.stl", [=](auto& s) {
                     std::string b = binary_stl(2);
                     b.pop_back();
                     mesh(s)->set_stl(b);
                   }});
  ASSERT_GE(cases.size(), 100u);
  for (const auto& c : cases) {
    v1::StudySpec spec = small_sweep(3);
    c.spoil(spec);
    const auto st = submit(*stub, spec);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.what;
    EXPECT_EQ(st.error_message().rfind(c.field + ":", 0), 0u) << c.what << ": " << st.error_message();
    EXPECT_LE(st.error_message().size(), 600u) << c.what;  // a bad value is never echoed whole
  }
  EXPECT_EQ(studies(*stub), 0);
  std::printf("bad-input suite: %zu cases\n", cases.size());
}

}  // namespace
