// `furrow report STUDY`: the dashboard's study page as one file (report_html.h).
#include "report_html.h"

#include <fstream>

#include "standalone_page.h"

namespace furrow::client {

namespace v1 = furrow::v1;
using nlohmann::json;

namespace {

// Runs whose force history and pictures the report carries: the first succeeded ones, as many as
// fit beside each other on a page (a loop study has hundreds of runs; each has its run page).
constexpr int kRunsShown = 8;

// The summary's pictures (the run page draws them): left out of the runs the report does not
// show, as dashboard/src/api.js leaves them out of the live study page, so that the file stays
// small. A picture field missing here only makes the file bigger.
void strip_pictures(v1::RunSummary& s) {
  s.clear_top_view();
  s.clear_running_section();
  s.clear_after_section();
  s.clear_furrow_profile_x_m();
  s.clear_furrow_profile_z_m();
  s.clear_furrow_profile_before_z_m();
  s.clear_furrow_profile_after_z_m();
}

// GetHistory's answer as the pages read it (dashboard/src/api.js, `history`).
json history_answer(const Conn& c, const std::string& run_id) {
  json chunks = json::array();
  for (const auto& chunk : fetch_history_chunks(c, run_id)) chunks.push_back(message_json(chunk));
  return {{"run_id", run_id}, {"chunks", chunks}};
}

}  // namespace

void write_report(const Conn& c, const std::string& study_id, const std::string& path) {
  auto res = fetch_results(c, study_id);
  Embed embed;
  embed.made_by = "furrow report";
  embed.server = c.server;
  embed.params = {{"id", study_id}};
  embed.answers["/api/contract"] = contract_tables();
  int shown = 0;
  json runs = json::array();
  for (auto& r : *res.mutable_runs()) {
    if (r.state() == v1::RUN_STATE_SUCCEEDED && shown < kRunsShown) {
      ++shown;
      embed.answers["/api/runs/" + r.run_id() + "/history"] = history_answer(c, r.run_id());
    } else if (r.has_summary()) {
      strip_pictures(*r.mutable_summary());
    }
    runs.push_back(message_json(r));
  }
  json datasets = json::array();
  for (const auto& d : fetch_datasets(c)) datasets.push_back(message_json(d));
  embed.answers["/api/studies/" + study_id] = {
      {"study", message_json(res.study())}, {"runs", runs}, {"datasets", datasets}};
  const std::string name = res.study().spec().name().empty() ? study_id : res.study().spec().name();
  const std::string html =
      standalone_page("study.html", "furrow report · " + name + " (" + study_id + ")", embed);
  std::ofstream out(path, std::ios::binary);
  if (!out || !(out << html) || !out.flush()) throw Failure{"cannot write " + path};
}

}  // namespace furrow::client
