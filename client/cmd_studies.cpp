// Study commands: submit, list, status, watch, results, cancel and report.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <stdexcept>
#include <thread>

#include "cli_text.h"
#include "commands.h"
#include "furrow/spec/expand.h"
#include "furrow/spec/spec_io.h"
#include "furrow/spec/validate.h"
#include "loop_report.h"
#include "report_html.h"
#include "terminal_text.h"

namespace furrow::client::commands {

namespace v1 = furrow::v1;

namespace {

bool terminal(v1::StudyState s) {
  return s == v1::STUDY_STATE_SUCCEEDED || s == v1::STUDY_STATE_FAILED ||
         s == v1::STUDY_STATE_CANCELLED;
}

// Follows a study until it ends; `on_event` sees every event. Reconnects when dropped.
void follow(const Conn& c, const std::string& study_id, bool samples,
            const std::function<void(const v1::StudyEvent&)>& on_event, v1::Study* final_study) {
  auto stub = v1::StudyService::NewStub(c.channel);
  while (true) {
    grpc::ClientContext ctx;
    c.setup(ctx, 0);
    v1::WatchStudyRequest req;
    req.set_study_id(study_id);
    req.set_include_samples(samples);
    auto reader = stub->WatchStudy(&ctx, req);
    v1::StudyEvent e;
    bool ended = false;
    while (reader->Read(&e)) {
      on_event(e);
      if (e.has_study()) {
        *final_study = e.study();
        if (terminal(e.study().state())) ended = true;
      }
    }
    const grpc::Status st = reader->Finish();
    if (ended) return;
    if (st.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED ||
        st.error_code() == grpc::StatusCode::UNAVAILABLE) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));  // dropped or restarting
      continue;
    }
    check(st, c);
    return;
  }
}

int study_total(const Conn& c, const std::string& study_id) {
  auto stub = v1::StudyService::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.setup(ctx);
  v1::GetStudyRequest req;
  req.set_study_id(study_id);
  v1::Study st;
  check(stub->GetStudy(&ctx, req, &st), c);
  return st.runs_total();
}

void progress_bar(const std::map<std::string, v1::Run>& runs, int total,
                  std::chrono::steady_clock::time_point start) {
  double sum = 0;
  int done = 0, failed = 0;
  for (const auto& [id, r] : runs) {
    const bool fin = r.state() == v1::RUN_STATE_SUCCEEDED || r.state() == v1::RUN_STATE_FAILED ||
                     r.state() == v1::RUN_STATE_CANCELLED;
    sum += fin ? 1 : r.progress();
    done += fin;
    failed += r.state() == v1::RUN_STATE_FAILED;
  }
  const double frac = total > 0 ? sum / total : 0;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string eta = "--";
  if (frac > 0.01 && frac < 1) eta = num(std::round(elapsed * (1 - frac) / frac)) + " s";
  if (frac >= 1) eta = "0 s";
  constexpr int kWidth = 30;
  const int fill = static_cast<int>(frac * kWidth);
  std::fprintf(stderr, "\r[%s%s] %3.0f%%  %d/%d runs%s  ETA %s   ",
               std::string(static_cast<size_t>(fill), '#').c_str(),
               std::string(static_cast<size_t>(kWidth - fill), '.').c_str(), frac * 100, done,
               total, failed ? (" (" + std::to_string(failed) + " failed)").c_str() : "",
               eta.c_str());
  std::fflush(stderr);
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

// Also `submit --wait`: the progress bar until the study ends, then one line.
int watch_progress(const Conn& c, const std::string& study_id) {
  std::map<std::string, v1::Run> runs;
  v1::Study fin;
  const auto start = std::chrono::steady_clock::now();
  int total = study_total(c, study_id);
  follow(
      c, study_id, false,
      [&](const v1::StudyEvent& e) {
        if (e.has_run()) runs[e.run().run_id()] = e.run();
        if (e.has_study()) total = e.study().runs_total();
        total = std::max(total, static_cast<int>(runs.size()));
        progress_bar(runs, total, start);
      },
      &fin);
  const std::string reused = fin.runs_reused() > 0 ? ", " + std::to_string(fin.runs_reused()) +
                                                         " reused from the store"
                                                   : "";
  std::fprintf(stderr, "\nstudy %s %s: %d runs, %d failed%s\n", study_id.c_str(),
               state_name(fin.state()).c_str(), fin.runs_total(), fin.runs_failed(),
               reused.c_str());
  return fin.state() == v1::STUDY_STATE_SUCCEEDED ? 0 : 1;
}

int submit(const Conn& c, const std::string& file, const std::string& idempotency_key, bool wait) {
  v1::SubmitStudyRequest req;
  try {
    *req.mutable_spec() = furrow::spec::parse_study_file(file);
    furrow::spec::check_message_size(req.spec(), "");
  } catch (const std::invalid_argument& e) {
    throw Failure{file + ": " + e.what()};
  }
  req.set_idempotency_key(idempotency_key);
  v1::SubmitStudyResponse resp;
  grpc::ClientContext ctx;
  c.setup(ctx);
  check(v1::StudyService::NewStub(c.channel)->SubmitStudy(&ctx, req, &resp), c);
  std::cout << resp.study_id() << std::endl;
  if (!wait) return 0;
  return watch_progress(c, resp.study_id());
}

int list(const Conn& c, const std::string& state, const std::string& name_contains, int limit) {
  v1::ListStudiesRequest req;
  if (!state.empty()) {
    std::string s = "STUDY_STATE_" + state;
    std::transform(s.begin(), s.end(), s.begin(), ::toupper);
    v1::StudyState st;
    if (!v1::StudyState_Parse(s, &st)) throw Failure{"--state: unknown state '" + state + "'"};
    req.set_state(st);
  }
  req.set_name_contains(name_contains);
  req.set_page_size(limit);
  v1::ListStudiesResponse resp;
  grpc::ClientContext ctx;
  c.setup(ctx);
  check(v1::StudyService::NewStub(c.channel)->ListStudies(&ctx, req, &resp), c);
  std::vector<std::vector<std::string>> rows;
  for (const auto& s : resp.studies()) {
    rows.push_back(
        {s.study_id(), s.spec().name(), s.owner().empty() ? "-" : s.owner(), state_name(s.state()),
         std::to_string(s.runs_done()) + "/" + std::to_string(s.runs_total()),
         std::to_string(s.runs_failed()), furrow::spec::fidelity_name(s.spec().fidelity())});
  }
  print_table({"study", "name", "owner", "state", "done", "failed", "fidelity"}, rows);
  return 0;
}

int status(const Conn& c, const std::string& study_id) {
  const auto res = fetch_results(c, study_id);
  const auto& s = res.study();
  std::cout << s.study_id() << "  " << terminal_safe(s.spec().name()) << "  "
            << state_name(s.state()) << "  " << s.runs_done() << "/" << s.runs_total() << " done, "
            << s.runs_failed() << " failed";
  // Runs completed from the store's results of identical earlier runs (docs/service.md, "Run
  // reuse"): done without a worker.
  if (s.runs_reused() > 0) std::cout << ", " << s.runs_reused() << " reused from the store";
  std::cout << "\n";
  if (!s.loop_stage().empty()) std::cout << "loop stage: " << s.loop_stage() << "\n";
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : res.runs()) {
    rows.push_back({r.run_id(), r.spec().label(), state_name(r.state()),
                    std::to_string(r.attempts()), num(std::round(r.progress() * 100)) + "%",
                    r.worker(),
                    r.reused_from().empty() ? r.error() : "reused from " + r.reused_from()});
  }
  print_table({"run", "label", "state", "attempts", "progress", "worker", "note"}, rows);
  return 0;
}

int watch(const Conn& c, const std::string& study_id, bool samples) {
  v1::Study fin;
  follow(
      c, study_id, samples,
      [&](const v1::StudyEvent& e) {
        if (e.has_run()) {
          std::cout << "run " << e.run().run_id() << " " << state_name(e.run().state()) << " "
                    << num(std::round(e.run().progress() * 100)) << "%"
                    << (e.run().error().empty() ? "" : " (" + e.run().error() + ")") << "\n";
        } else if (e.has_samples()) {
          for (const auto& h : e.samples().samples()) {
            std::cout << "sample " << e.samples().run_id() << " step " << h.step() << " draft_n "
                      << num(h.draft_n()) << "\n";
          }
        } else if (e.has_study()) {
          std::cout << "study " << e.study().study_id() << " " << state_name(e.study().state())
                    << " " << e.study().runs_done() << "/" << e.study().runs_total() << "\n";
        } else if (!e.dropped().empty()) {
          std::cout << "dropped: " << e.dropped() << " (reconnecting)\n";
        }
        std::cout.flush();
      },
      &fin);
  return fin.state() == v1::STUDY_STATE_SUCCEEDED ? 0 : 1;
}

int results(const Conn& c, const std::string& study_id, const std::string& format) {
  const auto res = fetch_results(c, study_id);
  if (format == "json") {
    std::cout << furrow::spec::to_json(res) << "\n";
    return 0;
  }
  const std::vector<std::string> head = {
      "run_id",     "label",         "tool",         "gang_angle_deg", "tilt_angle_deg",
      "depth_m",    "speed_m_s",     "state",        "draft_n",        "draft_n_se",
      "vertical_n", "vertical_n_se", "lateral_n",    "lateral_n_se",   "throw_total_m",
      "fidelity",   "seed",          "model_version"};
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : res.runs()) {
    const auto& p = r.spec().point();
    const auto& m = r.summary();
    const bool ok = r.state() == v1::RUN_STATE_SUCCEEDED;
    auto v = [&](double x) { return ok ? num(x) : std::string(); };
    rows.push_back({r.run_id(), r.spec().label(), furrow::spec::tool_name(r.spec().tool()),
                    num(p.gang_angle_deg()), num(p.tilt_angle_deg()), num(p.depth_m()),
                    num(p.speed_m_s()), state_name(r.state()), v(m.draft_n().mean()),
                    v(m.draft_n().standard_error()), v(m.vertical_n().mean()),
                    v(m.vertical_n().standard_error()), v(m.lateral_n().mean()),
                    v(m.lateral_n().standard_error()), v(m.throw_total_m()), ok ? m.fidelity() : "",
                    ok ? std::to_string(m.seed()) : "", ok ? m.model_version() : ""});
  }
  if (format == "csv") {
    for (size_t i = 0; i < head.size(); ++i)
      std::cout << head[i] << (i + 1 < head.size() ? "," : "\n");
    for (const auto& r : rows) {
      for (size_t i = 0; i < r.size(); ++i)
        std::cout << csv_cell(r[i]) << (i + 1 < r.size() ? "," : "\n");
    }
  } else {
    print_table(head, rows);
    std::cout << validation_text(res.study().analysis_json());
  }
  return 0;
}

int cancel(const Conn& c, const std::string& study_id) {
  v1::CancelStudyRequest req;
  req.set_study_id(study_id);
  v1::CancelStudyResponse resp;
  grpc::ClientContext ctx;
  c.setup(ctx);
  check(v1::StudyService::NewStub(c.channel)->CancelStudy(&ctx, req, &resp), c);
  std::cout << "cancelled " << resp.runs_cancelled() << " runs of " << study_id << "\n";
  return 0;
}

int report(const Conn& c, const std::string& study_id, const std::string& output) {
  const std::string path = output.empty() ? study_id + ".html" : output;
  write_report(c, study_id, path);
  std::cout << path << "\n";
  return 0;
}

}  // namespace furrow::client::commands
