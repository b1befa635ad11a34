// Loop and validation studies through the service: a real furrow-server and synthetic
// furrow-worker processes on loopback. The workers' synthetic runner (worker/synthetic_response.h,
// a labelled TEST DOUBLE, not physics) responds to each model effect in a documented closed form,
// so a dataset generated from it with one effect switched on has a residual the loop can trace.
// The same response computed in-process drives the same planner: the service must reproduce it
// exactly (same runs, same purposes, same report), also across a kill -9 of the server.
#include <sqlite3.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "furrow/loop/driver.h"
#include "furrow/spec/dataset.h"
#include "harness.h"
#include "standalone_embed.h"
#include "loop_convert.h"
#include "synthetic_response.h"

namespace {

using namespace furrow::test;
namespace v1 = furrow::v1;
namespace loop = furrow::loop;
namespace synthetic = furrow::worker::synthetic;
using nlohmann::json;

constexpr int kSteps = 400;  // synthetic steps per run (--synthetic-steps)
constexpr int kEvery = 20;   // measure.history_every_n_steps
constexpr double kTrueRollingResistance = 0.08;

std::vector<std::string> worker_argv(const std::string& address, const std::string& name) {
  return {(build_dir() / "worker" / "furrow-worker").string(),
          "--server=" + address,
          "--name=" + name,
          "--runner=synthetic",
          "--synthetic-steps=" + std::to_string(kSteps),
          "--synthetic-seconds=0.01",
          "--wait-ms=200"};
}

synthetic::Means response(const std::string& tool, const v1::OperatingPoint& p,
                          const furrow::scenarios::Effects& e, std::uint64_t seed) {
  synthetic::Input in;
  in.disc = tool == "disc";
  in.gang_deg = p.gang_angle_deg();
  in.tilt_deg = p.tilt_angle_deg();
  in.depth_m = p.depth_m();
  in.speed_m_s = p.speed_m_s();
  in.effects = e;
  in.seed = seed;
  return synthetic::means(in, kSteps, kEvery);
}

// "Measured" data: the synthetic response with rolling resistance switched on at a value the
// loop is not told, on a bed seed the loop never uses, with a stated 2 % standard error.
v1::Dataset measured_dataset() {
  v1::Dataset d;
  d.set_name("synthetic rolling resistance");
  d.set_description("synthetic response with rolling_resistance = 0.08 (test data)");
  d.mutable_soil()->set_preset("sandy_loam");
  furrow::scenarios::Effects truth;
  truth.rolling_resistance = kTrueRollingResistance;
  for (double depth : {0.025, 0.0375, 0.05}) {
    for (double speed : {1.5, 3.0}) {
      auto* row = d.add_rows();
      row->set_tool("disc");
      row->mutable_point()->set_gang_angle_deg(10);
      row->mutable_point()->set_depth_m(depth);
      row->mutable_point()->set_speed_m_s(speed);
      const auto m = response("disc", row->point(), truth, 777);
      for (auto [name, value] :
           {std::pair{"draft_n", m.draft}, std::pair{"vertical_n", std::abs(m.vertical)}}) {
        auto* x = row->add_measurements();
        x->set_output(name);
        x->set_value(value);
        x->set_standard_error(0.02 * value);
      }
    }
  }
  return d;
}

v1::StudySpec loop_spec(const std::string& dataset_id) {
  v1::StudySpec s;
  s.set_name("service loop test");
  s.set_kind(v1::STUDY_KIND_LOOP);
  s.set_fidelity(v1::FIDELITY_TEST);
  s.set_seed(5);
  s.mutable_soil()->set_preset("sandy_loam");
  s.add_tools()->mutable_disc();
  s.mutable_measure()->set_history_every_n_steps(kEvery);
  auto* l = s.mutable_loop();
  l->set_dataset_id(dataset_id);
  l->add_candidates(v1::EFFECT_ROLLING_RESISTANCE);
  l->add_candidates(v1::EFFECT_RATE_DAMPING);
  l->set_replicate_seeds(3);
  return s;
}

struct Client {
  std::unique_ptr<v1::StudyService::Stub> studies;
  std::unique_ptr<v1::DatasetService::Stub> datasets;
  explicit Client(const Server& s)
      : studies(v1::StudyService::NewStub(s.channel())),
        datasets(v1::DatasetService::NewStub(s.channel())) {}

  v1::Dataset upload(const v1::Dataset& d) {
    v1::AddDatasetRequest req;
    *req.mutable_dataset() = d;
    v1::AddDatasetResponse resp;
    grpc::ClientContext ctx;
    with_token(ctx, "");
    const auto st = datasets->AddDataset(&ctx, req, &resp);
    EXPECT_TRUE(st.ok()) << st.error_message();
    v1::GetDatasetRequest g;
    g.set_dataset_id(resp.dataset_id());
    v1::Dataset stored;
    grpc::ClientContext ctx2;
    with_token(ctx2, "");
    EXPECT_TRUE(datasets->GetDataset(&ctx2, g, &stored).ok());
    return stored;
  }
  grpc::Status submit(const v1::StudySpec& spec, std::string* id) {
    v1::SubmitStudyRequest req;
    *req.mutable_spec() = spec;
    v1::SubmitStudyResponse resp;
    grpc::ClientContext ctx;
    with_token(ctx, "");
    const auto st = studies->SubmitStudy(&ctx, req, &resp);
    *id = resp.study_id();
    return st;
  }
  v1::GetResultsResponse results(const std::string& id) {
    v1::GetResultsRequest req;
    req.set_study_id(id);
    v1::GetResultsResponse resp;
    grpc::ClientContext ctx;
    with_token(ctx, "");
    EXPECT_TRUE(studies->GetResults(&ctx, req, &resp).ok());
    return resp;
  }
  v1::Study study(const std::string& id) {
    v1::GetStudyRequest req;
    req.set_study_id(id);
    v1::Study st;
    grpc::ClientContext ctx;
    with_token(ctx, "");
    studies->GetStudy(&ctx, req, &st);
    return st;
  }
};

// The same planner driven in-process with the same synthetic response.
struct InProcess {
  loop::LoopReport report;
  std::map<std::string, int> purposes;
  int runs = 0;
};
InProcess drive_in_process(const v1::StudySpec& spec, const v1::Dataset& dataset) {
  loop::LoopPlanner planner(furrow::spec::to_loop(dataset),
                            furrow::server::loop_options(spec));
  InProcess out;
  const auto sim = [&](const loop::SimRequest& r) {
    ++out.runs;
    ++out.purposes[std::string(loop::purpose_name(r.purpose))];
    // Exactly what furrow::server::outputs_from_summary makes of the synthetic worker's summary.
    const auto m = response(r.point.tool, furrow::server::run_spec_for(spec, dataset, r).point(),
                            r.effects, r.seed);
    loop::Outputs o;
    o[loop::Output::kDraft] = m.draft;
    o[loop::Output::kVertical] = std::abs(m.vertical);
    o[loop::Output::kLateral] = m.lateral;
    if (m.throw_total != 0) o[loop::Output::kThrowTotal] = m.throw_total;
    return o;
  };
  out.report = loop::run_loop(planner, sim);
  return out;
}

std::map<std::string, int> stored_purposes(const v1::GetResultsResponse& res) {
  std::map<std::string, int> p;
  for (const auto& r : res.runs()) ++p[r.loop_purpose()];
  return p;
}

TEST(ServiceLoop, LoopStudyRunsThroughTheQueueExactlyAsThePlannerInProcess) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=5"});
  Client c(server);
  const v1::Dataset ds = c.upload(measured_dataset());
  const v1::StudySpec spec = loop_spec(ds.dataset_id());
  Process w1(worker_argv(server.address(), "w1"), dir.path() / "w1.log");
  Process w2(worker_argv(server.address(), "w2"), dir.path() / "w2.log");
  std::string id;
  const auto st = c.submit(spec, &id);
  ASSERT_TRUE(st.ok()) << st.error_message();
  EXPECT_EQ(c.study(id).loop_stage(), "baseline");
  const auto done = wait_study(*c.studies, id, 90);
  ASSERT_EQ(done.state(), v1::STUDY_STATE_SUCCEEDED)
      << done.analysis_json() << server.process().log();
  EXPECT_EQ(done.loop_stage(), "done");
  const json analysis = json::parse(done.analysis_json());
  ASSERT_EQ(analysis["loop"]["status"], "done") << analysis.dump(2);
  const json& report = analysis["loop"]["report"];
  // The effect the data was generated with is the one the loop adds.
  EXPECT_EQ(report["added_effect"], "rolling_resistance") << analysis["loop"]["markdown"];
  EXPECT_NE(analysis["loop"]["markdown"].get<std::string>().find("rolling_resistance"),
            std::string::npos);

  const InProcess ref = drive_in_process(spec, ds);
  const auto res = c.results(id);
  std::cout << "loop through the service: " << res.runs_size() << " runs in "
            << analysis["loop"]["batches"] << " batches, verdict " << report["verdict"]
            << ", fitted " << report["fitted"].dump() << " (data: " << kTrueRollingResistance
            << ")\n";
  EXPECT_EQ(res.runs_size(), ref.runs);
  EXPECT_EQ(done.runs_total(), ref.runs);
  EXPECT_EQ(stored_purposes(res), ref.purposes);
  for (const auto& r : res.runs()) {
    EXPECT_EQ(r.state(), v1::RUN_STATE_SUCCEEDED) << r.run_id();
    EXPECT_EQ(r.summary().fidelity(), "synthetic");
  }
  // Bit-identical inputs give the identical report (every number, every decision).
  EXPECT_EQ(report, json::parse(loop::to_json(ref.report)));

  // The CLI: `loop report` prints the stored Markdown (or JSON); the HTML report (the dashboard's
  // study page as one file) carries the study's analysis, whose loop section the page draws.
  const std::string cli =
      (build_dir() / "client" / "furrow").string() + " --server=" + server.address();
  const auto [rc, md] = run_command(cli + " loop report " + id);
  EXPECT_EQ(rc, 0) << md;
  EXPECT_EQ(md, analysis["loop"]["markdown"].get<std::string>());
  const auto [jrc, js] = run_command(cli + " loop report --json " + id);
  EXPECT_EQ(jrc, 0) << js;
  EXPECT_EQ(json::parse(js), report);
  const auto html_path = dir.path() / "loop.html";
  const auto [hrc, hout] = run_command(cli + " report " + id + " -o " + html_path.string());
  ASSERT_EQ(hrc, 0) << hout;
  const json embed = standalone_embed(slurp(html_path));
  ASSERT_TRUE(embed.is_object()) << "the report has no embedded answers";
  const json& study = embed.at("answers").at("/api/studies/" + id).at("study");
  EXPECT_EQ(json::parse(study.at("analysis_json").get<std::string>())["loop"]["report"], report);
  // A study that is not a loop: one clear line, non-zero exit.
  const auto [brc, bout] = run_command(cli + " loop report st-nope");
  EXPECT_NE(brc, 0);
}

// The sequential design (loop.design "sequential", docs/loop.md) and the confirmation at a finer
// fidelity (loop.confirm_fidelity) through the queue: the screen's runs are stored with purpose
// "screen", the confirmation's with purpose "confirm" at the confirmation fidelity, and the
// study's report is the in-process planner's to the last number, as for the full design.
TEST(ServiceLoop, SequentialDesignScreenAndConfirmationRunThroughTheQueueAsThePlannerInProcess) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=5"});
  Client c(server);
  const v1::Dataset ds = c.upload(measured_dataset());
  v1::StudySpec spec = loop_spec(ds.dataset_id());
  spec.mutable_loop()->set_design("sequential");
  spec.mutable_loop()->set_confirm_fidelity(v1::FIDELITY_PAPER);
  spec.mutable_loop()->set_screen_fidelity(v1::FIDELITY_MINI);
  Process w1(worker_argv(server.address(), "w1"), dir.path() / "w1.log");
  std::string id;
  const auto st = c.submit(spec, &id);
  ASSERT_TRUE(st.ok()) << st.error_message();
  const auto done = wait_study(*c.studies, id, 90);
  ASSERT_EQ(done.state(), v1::STUDY_STATE_SUCCEEDED)
      << done.analysis_json() << server.process().log();
  const json report = json::parse(done.analysis_json())["loop"]["report"];
  EXPECT_EQ(report["options"]["design"], "sequential");
  const InProcess ref = drive_in_process(spec, ds);
  const auto res = c.results(id);
  EXPECT_EQ(res.runs_size(), ref.runs);
  EXPECT_EQ(stored_purposes(res), ref.purposes);
  EXPECT_GT(ref.purposes.count("screen"), 0u);
  EXPECT_EQ(report, json::parse(loop::to_json(ref.report)));
  // The synthetic worker's response does not depend on the fidelity: the effect it explained
  // holds at the confirmation fidelity too.
  EXPECT_EQ(report["verdict"], "explained") << report.dump(2);
  EXPECT_EQ(report["confirmation"]["confirmed"], true) << report.dump(2);
  // Each run at the fidelity its purpose asks for: the screen at the screen fidelity (its
  // correction factors 1: the synthetic worker's response does not depend on the fidelity).
  int confirm_runs = 0, screen_runs = 0;
  for (const auto& r : res.runs())
    if (r.loop_purpose() == "confirm") {
      ++confirm_runs;
      EXPECT_EQ(r.spec().fidelity(), v1::FIDELITY_PAPER) << r.run_id();
    } else if (r.loop_purpose() == "screen") {
      ++screen_runs;
      EXPECT_EQ(r.spec().fidelity(), v1::FIDELITY_MINI) << r.run_id();
    } else {
      EXPECT_EQ(r.spec().fidelity(), v1::FIDELITY_TEST) << r.run_id();
    }
  EXPECT_EQ(confirm_runs, ref.purposes.at("confirm"));
  EXPECT_EQ(screen_runs, ref.purposes.at("screen"));
  EXPECT_EQ(report["screen_fidelity"], "mini");
  ASSERT_FALSE(report["fidelity_corrections"].empty());
  for (const auto& f : report["fidelity_corrections"]) EXPECT_DOUBLE_EQ(f["gain"], 1.0) << f;
  // The same data, the full design: the same effect added, in more runs.
  v1::StudySpec full = spec;
  full.mutable_loop()->set_design("full");
  full.mutable_loop()->clear_screen_fidelity();
  const InProcess full_ref = drive_in_process(full, ds);
  EXPECT_EQ(report["added_effect"], json::parse(loop::to_json(full_ref.report))["added_effect"]);
  std::cout << "sequential design through the service: " << res.runs_size()
            << " runs (the full design in process: " << full_ref.runs << ")\n";
}

TEST(ServiceLoop, ServerKilledBetweenBatchesCarriesOnWithTheSameReportAndNoDuplicates) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=2"});
  Client c(server);
  const v1::Dataset ds = c.upload(measured_dataset());
  const v1::StudySpec spec = loop_spec(ds.dataset_id());
  std::string id;
  ASSERT_TRUE(c.submit(spec, &id).ok());
  const int first_batch = c.study(id).runs_total();
  Process w1(worker_argv(server.address(), "w1"), dir.path() / "w1.log");
  Process w2(worker_argv(server.address(), "w2"), dir.path() / "w2.log");
  // Between batches: the second batch is queued (the first one's results were submitted).
  ASSERT_TRUE(wait_for([&] { return c.study(id).runs_total() > first_batch; }, 30));
  const int port = server.port();
  server.process().stop(SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  server.start(port);
  Client c2(server);
  const auto done = wait_study(*c2.studies, id, 90);
  ASSERT_EQ(done.state(), v1::STUDY_STATE_SUCCEEDED)
      << done.analysis_json() << server.process().log();
  EXPECT_NE(server.process().log().find("planner rebuilt by replaying"), std::string::npos);
  const InProcess ref = drive_in_process(spec, ds);
  const auto res = c2.results(id);
  EXPECT_EQ(res.runs_size(), ref.runs);
  EXPECT_EQ(stored_purposes(res), ref.purposes);
  std::set<std::uint64_t> ids;
  for (const auto& r : res.runs()) ids.insert(r.loop_request_id());
  EXPECT_EQ(static_cast<int>(ids.size()), res.runs_size()) << "a loop request stored twice";
  const json analysis = json::parse(done.analysis_json());
  EXPECT_EQ(analysis["loop"]["report"], json::parse(loop::to_json(ref.report)));
}

// The run cache (docs/service.md, "Run reuse"): the synthetic runner's results carry its own
// model version, which the server is told to reuse.
const char* const kReuseSynthetic = "--reuse-model-version=synthetic-test-double";

int reused_runs(const v1::GetResultsResponse& res) {
  int n = 0;
  for (const auto& r : res.runs()) n += r.reused_from().empty() ? 0 : 1;
  return n;
}

TEST(ServiceLoop, ALoopStudyRunTwiceIsCompletedFromTheStoreWithTheSameReport) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=5", kReuseSynthetic});
  Client c(server);
  const v1::Dataset ds = c.upload(measured_dataset());
  const v1::StudySpec spec = loop_spec(ds.dataset_id());
  std::string first;
  ASSERT_TRUE(c.submit(spec, &first).ok());
  {
    Process w1(worker_argv(server.address(), "w1"), dir.path() / "w1.log");
    Process w2(worker_argv(server.address(), "w2"), dir.path() / "w2.log");
    ASSERT_EQ(wait_study(*c.studies, first, 90).state(), v1::STUDY_STATE_SUCCEEDED)
        << server.process().log();
  }  // no worker from here on
  const v1::Study one = c.study(first);
  const json loop1 = json::parse(one.analysis_json())["loop"];
  // Within one loop a request may repeat an earlier batch's simulation: that is reused too.
  EXPECT_EQ(loop1["simulations_run"].get<int>() + loop1["reused_from_store"].get<int>(),
            one.runs_total());
  EXPECT_EQ(loop1["reused_from_store"], one.runs_reused());
  EXPECT_GT(loop1["simulations_run"].get<int>(), 0);
  std::cout << "first loop: " << one.runs_total() << " runs, " << loop1["simulations_run"]
            << " simulated, " << loop1["reused_from_store"] << " reused\n";

  // The same loop again: every batch completed from the store, batch after batch, in the submit.
  std::string second;
  ASSERT_TRUE(c.submit(spec, &second).ok());
  const v1::Study two = c.study(second);
  ASSERT_EQ(two.state(), v1::STUDY_STATE_SUCCEEDED) << two.analysis_json();
  EXPECT_EQ(two.loop_stage(), "done");
  EXPECT_EQ(two.runs_total(), one.runs_total());
  EXPECT_EQ(two.runs_reused(), two.runs_total());
  const json loop2 = json::parse(two.analysis_json())["loop"];
  EXPECT_EQ(loop2["report"], loop1["report"]) << "the same numbers, the same decisions";
  EXPECT_EQ(loop2["batches"], loop1["batches"]);
  EXPECT_EQ(loop2["simulations_run"], 0);
  EXPECT_EQ(loop2["reused_from_store"], two.runs_total());
  const auto res1 = c.results(first), res2 = c.results(second);
  EXPECT_EQ(stored_purposes(res2), stored_purposes(res1));
  EXPECT_EQ(reused_runs(res2), res2.runs_size());
  // And the report says how its evidence was obtained.
  const std::string line = "simulations run: 0, reused from the store: " +
                           std::to_string(two.runs_total());
  const std::string cli =
      (build_dir() / "client" / "furrow").string() + " --server=" + server.address();
  const auto [rc, md] = run_command(cli + " loop report " + second);
  EXPECT_EQ(rc, 0) << md;
  EXPECT_NE(md.find(line), std::string::npos) << md;
  const auto [rc1, md1] = run_command(cli + " loop report " + first);
  EXPECT_NE(md1.find("simulations run: " + loop1["simulations_run"].dump() +
                     ", reused from the store: " + loop1["reused_from_store"].dump()),
            std::string::npos)
      << md1;
  const auto [src, status] = run_command(cli + " status " + second);
  EXPECT_NE(status.find(std::to_string(two.runs_total()) + " reused from the store"),
            std::string::npos)
      << status;
  const auto html_path = dir.path() / "loop.html";
  ASSERT_EQ(run_command(cli + " report " + second + " -o " + html_path.string()).first, 0);
  // The report carries the study as stored: every run reused, and the loop's own count.
  const json embed = standalone_embed(slurp(html_path));
  ASSERT_TRUE(embed.is_object()) << "the report has no embedded answers";
  const json& study = embed.at("answers").at("/api/studies/" + second).at("study");
  EXPECT_EQ(study.at("runs_reused"), two.runs_total());
  const json stored_loop = json::parse(study.at("analysis_json").get<std::string>())["loop"];
  EXPECT_EQ(stored_loop["simulations_run"], 0);
  EXPECT_EQ(stored_loop["reused_from_store"], two.runs_total());
}

TEST(ServiceLoop, ALoopPartlyFromTheStoreAdvancesAtOnceAndSurvivesAKill) {
  TempDir dir;
  Server server(dir.path(), {"--lease-seconds=2", kReuseSynthetic});
  Client c(server);
  const v1::Dataset ds = c.upload(measured_dataset());
  const v1::StudySpec spec1 = loop_spec(ds.dataset_id());
  // The second loop probes the sensitivities on two beds: its baseline batch is the first's,
  // its later batches are not.
  v1::StudySpec spec2 = spec1;
  spec2.mutable_loop()->set_sensitivity_beds(2);
  {
    loop::LoopPlanner p1(furrow::spec::to_loop(ds), furrow::server::loop_options(spec1));
    loop::LoopPlanner p2(furrow::spec::to_loop(ds), furrow::server::loop_options(spec2));
    const auto b1 = p1.next_batch(), b2 = p2.next_batch();
    ASSERT_EQ(b1.size(), b2.size()) << "precondition: the same first batch";
    for (size_t i = 0; i < b1.size(); ++i)
      ASSERT_EQ(furrow::server::run_spec_for(spec1, ds, b1[i]).SerializeAsString(),
                furrow::server::run_spec_for(spec2, ds, b2[i]).SerializeAsString())
          << i;
  }
  std::string first;
  ASSERT_TRUE(c.submit(spec1, &first).ok());
  {
    Process w1(worker_argv(server.address(), "w1"), dir.path() / "w1.log");
    Process w2(worker_argv(server.address(), "w2"), dir.path() / "w2.log");
    ASSERT_EQ(wait_study(*c.studies, first, 90).state(), v1::STUDY_STATE_SUCCEEDED);
  }
  std::string id;
  ASSERT_TRUE(c.submit(spec2, &id).ok());
  // Batch 0 came from the store, so batch 1 was queued in the submit, without a worker.
  const auto res = c.results(id);
  int batch0 = 0, pending = 0;
  for (const auto& r : res.runs()) {
    if (r.loop_batch() == 0) {
      ++batch0;
      EXPECT_EQ(r.state(), v1::RUN_STATE_SUCCEEDED) << r.run_id();
      EXPECT_FALSE(r.reused_from().empty()) << r.run_id();
    }
    if (r.state() == v1::RUN_STATE_QUEUED) ++pending;
  }
  ASSERT_GT(batch0, 0);
  EXPECT_GT(res.runs_size(), batch0) << "the next batch is queued at once";
  ASSERT_GT(pending, 0) << "the second loop must need workers for this test";
  EXPECT_NE(c.study(id).loop_stage(), "baseline");

  // kill -9 with a finished batch of reused runs behind it: the replay goes through them.
  const int port = server.port();
  server.process().stop(SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  server.start(port);
  EXPECT_NE(server.process().log().find("planner rebuilt by replaying"), std::string::npos)
      << server.process().log();
  Client c2(server);
  Process w1(worker_argv(server.address(), "w1"), dir.path() / "w1b.log");
  Process w2(worker_argv(server.address(), "w2"), dir.path() / "w2b.log");
  const auto done = wait_study(*c2.studies, id, 90);
  ASSERT_EQ(done.state(), v1::STUDY_STATE_SUCCEEDED)
      << done.analysis_json() << server.process().log();
  const InProcess ref = drive_in_process(spec2, ds);
  const auto all = c2.results(id);
  EXPECT_EQ(all.runs_size(), ref.runs);
  EXPECT_EQ(stored_purposes(all), ref.purposes);
  std::set<std::uint64_t> ids;
  for (const auto& r : all.runs()) ids.insert(r.loop_request_id());
  EXPECT_EQ(static_cast<int>(ids.size()), all.runs_size()) << "a loop request stored twice";
  const json loop2 = json::parse(done.analysis_json())["loop"];
  EXPECT_EQ(loop2["report"], json::parse(loop::to_json(ref.report)));
  EXPECT_EQ(loop2["reused_from_store"], reused_runs(all));
  EXPECT_GE(loop2["reused_from_store"].get<int>(), batch0);
  std::cout << "second loop: " << all.runs_size() << " runs, batch 0 of " << batch0
            << " from the store, " << pending << " queued at the submit; "
            << loop2["simulations_run"] << " simulated, " << loop2["reused_from_store"]
            << " reused\n";
  EXPECT_EQ(loop2["simulations_run"].get<int>() + loop2["reused_from_store"].get<int>(),
            all.runs_size());
}

TEST(ServiceValidation, ValidationErrorsEqualTheValuesRecomputedFromStoredSummaries) {
  TempDir dir;
  Server server(dir.path(), {});
  Client c(server);
  v1::Dataset data = measured_dataset();
  // One row without an uncertainty: the stated default relative uncertainty applies.
  data.mutable_rows(0)->mutable_measurements(0)->set_standard_error(0);
  // And a row measured as the mean over two speeds: simulated as the mean of its two runs.
  {
    v1::DatasetRow mean = data.rows(1);
    mean.set_row_id("mean over speeds");
    mean.clear_point();
    for (double speed : {1.5, 3.0}) {
      auto* p = mean.add_mean_over();
      *p = data.rows(1).point();
      p->set_speed_m_s(speed);
    }
    *data.add_rows() = mean;
  }
  const v1::Dataset ds = c.upload(data);
  v1::StudySpec spec = loop_spec("");
  spec.clear_loop();
  spec.set_kind(v1::STUDY_KIND_VALIDATION);
  spec.set_validation_dataset_id(ds.dataset_id());
  Process w1(worker_argv(server.address(), "w1"), dir.path() / "w1.log");
  std::string id;
  ASSERT_TRUE(c.submit(spec, &id).ok());
  const auto done = wait_study(*c.studies, id, 60);
  ASSERT_EQ(done.state(), v1::STUDY_STATE_SUCCEEDED) << server.process().log();
  const json v = json::parse(done.analysis_json())["validation"];
  ASSERT_EQ(v["status"], "done") << v.dump(2);
  EXPECT_EQ(v["fidelity"], "test");
  EXPECT_EQ(v["seed"], 5);
  EXPECT_EQ(v["model_versions"], json::array({"synthetic-test-double"}));
  const auto res = c.results(id);
  ASSERT_EQ(res.runs_size(), ds.rows_size() + 1);  // the mean row's two points
  // Recompute from the stored summaries: a row's value is the mean of its runs (run i simulates
  // dataset_runs(ds)[i]), its se sqrt(sum se^2) / n.
  std::map<int, std::vector<const v1::RunSummary*>> of_row;
  const auto run_rows = furrow::spec::dataset_runs(ds);
  for (int i = 0; i < res.runs_size(); ++i)
    of_row[run_rows.at(static_cast<std::size_t>(res.runs(i).index())).row].push_back(
        &res.runs(i).summary());
  EXPECT_EQ(of_row.at(ds.rows_size() - 1).size(), 2u);
  struct Acc {
    int n = 0;
    double ss = 0, rel = 0, chi2 = 0;
  };
  std::map<std::string, Acc> acc;
  int defaulted = 0;
  for (int i = 0; i < ds.rows_size(); ++i) {
    for (const auto& m : ds.rows(i).measurements()) {
      double sim = 0, se = 0;
      const auto& runs = of_row.at(i);
      for (const v1::RunSummary* s : runs) {
        sim += (m.output() == "draft_n" ? s->draft_n().mean() : std::abs(s->vertical_n().mean())) /
               static_cast<double>(runs.size());
        const double e = m.output() == "draft_n" ? s->draft_n().standard_error()
                                                 : s->vertical_n().standard_error();
        se += e * e;
      }
      se = std::sqrt(se) / static_cast<double>(runs.size());
      double u = m.standard_error();
      if (u == 0) {
        u = 0.1 * std::abs(m.value());  // the stated default
        ++defaulted;
      }
      const double r = m.value() - sim;
      Acc& a = acc[m.output()];
      ++a.n;
      a.ss += r * r;
      a.rel += std::abs(r) / std::abs(m.value());
      a.chi2 += r * r / (u * u + se * se);
    }
  }
  EXPECT_EQ(defaulted, 1);
  int rows_defaulted = 0;
  for (const auto& row : v["rows"]) {
    if (row["uncertainty_source"] == "default_relative") ++rows_defaulted;
  }
  EXPECT_EQ(rows_defaulted, 1);
  int mean_rows = 0;
  for (const auto& row : v["rows"]) {
    if (row["row_id"] != "mean over speeds") continue;
    ++mean_rows;
    EXPECT_EQ(row["mean_over"].size(), 2u) << row.dump();
    EXPECT_EQ(row["run_ids"].size(), 2u) << row.dump();
    EXPECT_TRUE(row["simulated"].is_number()) << row.dump();
  }
  EXPECT_EQ(mean_rows, 2);  // draft and vertical
  ASSERT_EQ(v["outputs"].size(), 2u);
  for (const auto& o : v["outputs"]) {
    const Acc& a = acc.at(o["output"].get<std::string>());
    // Same formulas on the same doubles: only the summation order may differ (1e-12 relative).
    EXPECT_EQ(o["n"], a.n);
    EXPECT_NEAR(o["rmse"].get<double>(), std::sqrt(a.ss / a.n), 1e-12 * std::sqrt(a.ss / a.n));
    EXPECT_NEAR(o["mare"].get<double>(), a.rel / a.n, 1e-12 * a.rel / a.n);
    EXPECT_NEAR(o["chi2_per_dof"].get<double>(), a.chi2 / a.n, 1e-12 * a.chi2 / a.n);
  }
  const std::string cli =
      (build_dir() / "client" / "furrow").string() + " --server=" + server.address();
  const auto [rc, table] = run_command(cli + " results " + id);
  EXPECT_EQ(rc, 0) << table;
  EXPECT_NE(table.find("Error per output"), std::string::npos) << table;
  EXPECT_NE(table.find("default_relative"), std::string::npos) << table;
  const auto html_path = dir.path() / "validation.html";
  ASSERT_EQ(run_command(cli + " report " + id + " -o " + html_path.string()).first, 0);
  // The report carries the validation the page draws (its parity plots and tables).
  const json embed = standalone_embed(slurp(html_path));
  ASSERT_TRUE(embed.is_object()) << "the report has no embedded answers";
  const json& study = embed.at("answers").at("/api/studies/" + id).at("study");
  EXPECT_EQ(json::parse(study.at("analysis_json").get<std::string>())["validation"], v);
  // The data has rolling resistance the model lacks: draft is under-predicted everywhere.
  for (const auto& row : v["rows"]) {
    if (row["output"] == "draft_n") {
      EXPECT_GT(row["residual"].get<double>(), 0);
    }
  }
}

TEST(ServiceLoop, AFailedRunFailsTheLoopStudyWithTheReasonAndCancelsTheRest) {
  TempDir dir;
  Server server(dir.path(), {});
  Client c(server);
  const v1::Dataset ds = c.upload(measured_dataset());
  std::string id;
  ASSERT_TRUE(c.submit(loop_spec(ds.dataset_id()), &id).ok());
  // A worker (here the test itself, on the worker protocol) fails one run for good.
  auto workers = v1::WorkerService::NewStub(server.channel());
  v1::LeaseResponse lease;
  {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::LeaseRequest req = any_tool_lease();
    req.set_worker_name("failing");
    ASSERT_TRUE(workers->Lease(&ctx, req, &lease).ok());
    ASSERT_TRUE(lease.has_run());
  }
  {
    grpc::ClientContext ctx;
    with_token(ctx, "");
    v1::FailRequest req;
    req.set_lease_token(lease.lease_token());
    req.set_error("bed preparation exploded");
    req.set_retryable(false);
    v1::Ack ack;
    ASSERT_TRUE(workers->Fail(&ctx, req, &ack).ok());
  }
  const auto st = c.study(id);
  EXPECT_EQ(st.state(), v1::STUDY_STATE_FAILED);
  const json loop_section = json::parse(st.analysis_json())["loop"];
  EXPECT_EQ(loop_section["status"], "failed");
  const std::string reason = loop_section["reason"];
  EXPECT_NE(reason.find(lease.run_id()), std::string::npos) << reason;
  EXPECT_NE(reason.find("bed preparation exploded"), std::string::npos) << reason;
  EXPECT_NE(reason.find("baseline"), std::string::npos) << reason;
  // Nothing of the study is left in the queue.
  const auto res = c.results(id);
  for (const auto& r : res.runs()) {
    EXPECT_TRUE(r.state() == v1::RUN_STATE_FAILED || r.state() == v1::RUN_STATE_CANCELLED)
        << r.run_id();
  }
}

void exec_sql(const std::filesystem::path& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open(db_path.c_str(), &db);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

TEST(ServiceLoop, ARestartWhoseReplayDoesNotMatchTheStoredRunsFailsTheStudyLoudly) {
  TempDir dir;
  Server server(dir.path(), {});
  Client c(server);
  const v1::Dataset ds = c.upload(measured_dataset());
  std::string good, bad;
  ASSERT_TRUE(c.submit(loop_spec(ds.dataset_id()), &good).ok());
  ASSERT_TRUE(c.submit(loop_spec(ds.dataset_id()), &bad).ok());
  const int port = server.port();
  server.process().stop(SIGKILL);
  // The stored first batch of one study no longer is what the planner asks for.
  exec_sql(server.db(), "UPDATE runs SET loop_purpose = 'final' WHERE run_id = '" + bad + "-r0'");
  server.start(port);
  Client c2(server);
  const auto b = wait_study(*c2.studies, bad, 10);
  ASSERT_EQ(b.state(), v1::STUDY_STATE_FAILED);
  const std::string reason = json::parse(b.analysis_json())["loop"]["reason"];
  EXPECT_NE(reason.find("replay after restart"), std::string::npos) << reason;
  EXPECT_NE(reason.find(bad + "-r0"), std::string::npos) << reason;
  EXPECT_NE(server.process().log().find("replay after restart failed"), std::string::npos);
  // The untouched study was replayed and waits for workers as before.
  const auto g = c2.study(good);
  EXPECT_EQ(g.state(), v1::STUDY_STATE_QUEUED);
  EXPECT_EQ(g.loop_stage(), "baseline");
}

int count_studies(const std::filesystem::path& db_path) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "SELECT (SELECT COUNT(*) FROM studies) + (SELECT COUNT(*) FROM runs)", -1,
                     &st, nullptr);
  const int n = sqlite3_step(st) == SQLITE_ROW ? sqlite3_column_int(st, 0) : -1;
  sqlite3_finalize(st);
  sqlite3_close(db);
  return n;
}

TEST(ServiceLoop, BadLoopSpecsAreInvalidArgumentNamingTheFieldAndStoreNothing) {
  TempDir dir;
  Server server(dir.path(), {});
  Client c(server);
  const v1::Dataset ds = c.upload(measured_dataset());
  struct Case {
    std::string field;
    std::function<void(v1::StudySpec&)> edit;
  };
  const std::vector<Case> cases = {
      {"loop.dataset_id", [](v1::StudySpec& s) { s.mutable_loop()->set_dataset_id("ds-nope"); }},
      {"loop.replicate_seeds", [](v1::StudySpec& s) { s.mutable_loop()->set_replicate_seeds(9); }},
      {"loop.replicate_seeds", [](v1::StudySpec& s) { s.mutable_loop()->set_replicate_seeds(2); }},
      {"loop.max_effects", [](v1::StudySpec& s) { s.mutable_loop()->set_max_effects(4); }},
      {"loop.sensitivity_beds",
       [](v1::StudySpec& s) { s.mutable_loop()->set_sensitivity_beds(-1); }},
      {"loop.sensitivity_beds",  // more beds than the study has (loop_spec: 3)
       [](v1::StudySpec& s) { s.mutable_loop()->set_sensitivity_beds(5); }},
      {"loop.candidates[0]",
       [](v1::StudySpec& s) { s.mutable_loop()->set_candidates(0, static_cast<v1::Effect>(42)); }},
      {"loop.design", [](v1::StudySpec& s) { s.mutable_loop()->set_design("adaptive"); }},
      {"loop.confirm_fidelity",  // the study's own fidelity
       [](v1::StudySpec& s) { s.mutable_loop()->set_confirm_fidelity(s.fidelity()); }},
      {"loop.screen_fidelity",  // the study's own fidelity
       [](v1::StudySpec& s) {
         s.mutable_loop()->set_design("sequential");
         s.mutable_loop()->set_screen_fidelity(s.fidelity());
       }},
      {"loop.screen_fidelity",  // the full design has no screen
       [](v1::StudySpec& s) { s.mutable_loop()->set_screen_fidelity(v1::FIDELITY_MINI); }},
      {"loop.screen_beds",  // more beds than the study has (loop_spec: 3)
       [](v1::StudySpec& s) { s.mutable_loop()->set_screen_beds(4); }},
  };
  for (const auto& k : cases) {
    v1::StudySpec spec = loop_spec(ds.dataset_id());
    k.edit(spec);
    std::string id;
    const auto st = c.submit(spec, &id);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << k.field;
    EXPECT_NE(st.error_message().find(k.field), std::string::npos)
        << k.field << ": " << st.error_message();
  }
  EXPECT_EQ(count_studies(server.db()), 0);
}

}  // namespace
