// furrow: the command-line client (docs/service.md). One translation unit on purpose: CLI11 is
// slow to compile. Every error is one line on stderr and a non-zero exit code.
#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "export.h"
#include "furrow/spec/dataset.h"
#include "furrow/spec/expand.h"
#include "furrow/spec/spec_io.h"
#include "furrow/spec/validate.h"
#include "furrow/v1/dataset_service.grpc.pb.h"
#include "furrow/v1/study_service.grpc.pb.h"
#include "history_csv.h"
#include "html_escape.h"
#include "loop_report.h"
#include "pictures.h"
#include "terminal_text.h"

namespace v1 = furrow::v1;

namespace {

struct Failure {
  std::string message;
  int code = 1;
};

struct Conn {
  std::string server, token, tls_ca;
  std::shared_ptr<grpc::Channel> channel;

  void open() {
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
  void setup(grpc::ClientContext& ctx, int timeout_s = 30) const {
    if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
    if (timeout_s > 0)
      ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(timeout_s));
  }
};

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

void check(const grpc::Status& st, const Conn& c) {
  if (st.ok()) return;
  std::string msg = std::string(code_name(st.error_code())) + ": " + st.error_message();
  if (st.error_code() == grpc::StatusCode::UNAVAILABLE) msg += " (server " + c.server + ")";
  throw Failure{msg};
}

std::string num(double v) { return furrow::client::number_text(v); }

std::string state_name(v1::RunState s) {
  switch (s) {
    case v1::RUN_STATE_QUEUED:
      return "queued";
    case v1::RUN_STATE_LEASED:
      return "running";
    case v1::RUN_STATE_SUCCEEDED:
      return "succeeded";
    case v1::RUN_STATE_FAILED:
      return "failed";
    case v1::RUN_STATE_CANCELLED:
      return "cancelled";
    default:
      return "unknown";
  }
}
std::string state_name(v1::StudyState s) {
  switch (s) {
    case v1::STUDY_STATE_QUEUED:
      return "queued";
    case v1::STUDY_STATE_RUNNING:
      return "running";
    case v1::STUDY_STATE_SUCCEEDED:
      return "succeeded";
    case v1::STUDY_STATE_FAILED:
      return "failed";
    case v1::STUDY_STATE_CANCELLED:
      return "cancelled";
    default:
      return "unknown";
  }
}
bool terminal(v1::StudyState s) {
  return s == v1::STUDY_STATE_SUCCEEDED || s == v1::STUDY_STATE_FAILED ||
         s == v1::STUDY_STATE_CANCELLED;
}

void print_table(const std::vector<std::string>& head,
                 const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> w(head.size());
  for (size_t i = 0; i < head.size(); ++i) w[i] = head[i].size();
  // Every cell made inert for the terminal first (names, labels, notes come from the store).
  std::vector<std::vector<std::string>> safe;
  for (const auto& r : rows) {
    safe.emplace_back();
    for (const auto& cell : r) safe.back().push_back(furrow::client::terminal_safe(cell));
  }
  for (const auto& r : safe) {
    for (size_t i = 0; i < r.size() && i < w.size(); ++i) w[i] = std::max(w[i], r[i].size());
  }
  auto line = [&](const std::vector<std::string>& r) {
    std::string out;
    for (size_t i = 0; i < r.size(); ++i) {
      out += r[i];
      if (i + 1 < r.size()) out += std::string(w[i] - r[i].size() + 2, ' ');
    }
    std::cout << out << "\n";
  };
  line(head);
  for (const auto& r : safe) line(r);
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// --- watching ---------------------------------------------------------------------------------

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

// --- the report -------------------------------------------------------------------------------

struct Series {
  std::string name;
  std::vector<double> x, y, err;
};

using furrow::client::esc;

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                          "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string svg_plot(const std::string& title, const std::string& xl, const std::string& yl,
                     const std::vector<Series>& series, bool lines_only) {
  constexpr double W = 640, H = 360, L = 70, R = 150, T = 30, B = 50;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      const double e = i < s.err.size() ? s.err[i] : 0;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i] - e);
      y1 = std::max(y1, s.y[i] + e);
    }
  }
  if (!std::isfinite(x0)) return "<p>no data for " + esc(title) + "</p>";
  if (x1 == x0) {
    x0 -= 1;
    x1 += 1;
  }
  if (y1 == y0) {
    y0 -= 1;
    y1 += 1;
  }
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto py = [&](double y) { return H - B - (y - y0) / (y1 - y0) * (H - T - B); };
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='11'>";
  o << "<text x='" << W / 2 << "' y='18' text-anchor='middle' font-size='13'>" << esc(title)
    << "</text>";
  o << "<rect x='" << L << "' y='" << T << "' width='" << W - L - R << "' height='" << H - T - B
    << "' fill='none' stroke='#888'/>";
  for (int k = 0; k <= 4; ++k) {
    const double xv = x0 + (x1 - x0) * k / 4, yv = y0 + (y1 - y0) * k / 4;
    o << "<text x='" << px(xv) << "' y='" << H - B + 14 << "' text-anchor='middle'>" << num(xv)
      << "</text>";
    o << "<text x='" << L - 4 << "' y='" << py(yv) + 4 << "' text-anchor='end'>" << num(yv)
      << "</text>";
    o << "<line x1='" << L << "' x2='" << W - R << "' y1='" << py(yv) << "' y2='" << py(yv)
      << "' stroke='#eee'/>";
  }
  o << "<text x='" << (L + W - R) / 2 << "' y='" << H - 12 << "' text-anchor='middle'>" << esc(xl)
    << "</text>";
  o << "<text transform='translate(14," << (T + H - B) / 2 << ") rotate(-90)' text-anchor='middle'>"
    << esc(yl) << "</text>";
  for (size_t si = 0; si < series.size(); ++si) {
    const auto& s = series[si];
    const char* col = kColours[si % 8];
    o << "<polyline fill='none' stroke='" << col << "' stroke-width='1.5' points='";
    for (size_t i = 0; i < s.x.size(); ++i) o << px(s.x[i]) << "," << py(s.y[i]) << " ";
    o << "'/>";
    if (!lines_only) {
      for (size_t i = 0; i < s.x.size(); ++i) {
        o << "<circle cx='" << px(s.x[i]) << "' cy='" << py(s.y[i]) << "' r='3' fill='" << col
          << "'/>";
        if (i < s.err.size() && s.err[i] > 0) {
          o << "<line x1='" << px(s.x[i]) << "' x2='" << px(s.x[i]) << "' y1='"
            << py(s.y[i] - s.err[i]) << "' y2='" << py(s.y[i] + s.err[i]) << "' stroke='" << col
            << "'/>";
        }
      }
    }
    o << "<text x='" << W - R + 8 << "' y='" << T + 14 * (si + 1) << "' fill='" << col << "'>"
      << esc(s.name) << "</text>";
  }
  o << "</svg>";
  return o.str();
}

std::string svg_bars(const std::string& title, const std::string& yl,
                     const std::vector<std::pair<std::string, std::pair<double, double>>>& bars) {
  constexpr double W = 640, H = 320, L = 70, T = 30, B = 70;
  double ymax = 0;
  for (const auto& [n, v] : bars) ymax = std::max(ymax, std::abs(v.first) + v.second);
  if (ymax == 0) ymax = 1;
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='11'>";
  o << "<text x='" << W / 2 << "' y='18' text-anchor='middle' font-size='13'>" << esc(title)
    << "</text>";
  const double bw = (W - L - 20) / std::max<size_t>(1, bars.size());
  for (size_t i = 0; i < bars.size(); ++i) {
    const double v = std::abs(bars[i].second.first);
    const double h = v / ymax * (H - T - B);
    const double x = L + i * bw + bw * 0.15;
    o << "<rect x='" << x << "' y='" << H - B - h << "' width='" << bw * 0.7 << "' height='" << h
      << "' fill='" << kColours[i % 8] << "'/>";
    o << "<text x='" << x + bw * 0.35 << "' y='" << H - B + 14 << "' text-anchor='middle'>"
      << esc(bars[i].first) << "</text>";
    o << "<text x='" << x + bw * 0.35 << "' y='" << H - B - h - 4 << "' text-anchor='middle'>"
      << num(bars[i].second.first) << "</text>";
  }
  o << "<text transform='translate(14," << (T + H - B) / 2 << ") rotate(-90)' text-anchor='middle'>"
    << esc(yl) << "</text>";
  o << "</svg>";
  return o.str();
}

double axis_value(const v1::OperatingPoint& p, const std::string& axis) {
  if (axis == "gang_angle_deg") return p.gang_angle_deg();
  if (axis == "tilt_angle_deg") return p.tilt_angle_deg();
  if (axis == "depth_m") return p.depth_m();
  return p.speed_m_s();
}

std::vector<v1::HistorySample> fetch_history(const Conn& c, const std::string& run_id) {
  auto stub = v1::StudyService::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.setup(ctx, 120);
  v1::GetHistoryRequest req;
  req.set_run_id(run_id);
  auto reader = stub->GetHistory(&ctx, req);
  std::vector<v1::HistorySample> out;
  v1::HistoryChunk chunk;
  while (reader->Read(&chunk)) {
    for (const auto& s : chunk.samples()) out.push_back(s);
  }
  check(reader->Finish(), c);
  return out;
}

// The study and all its runs, fetched a page at a time (a loop study's runs do not fit one
// message).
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

// Per run: the top view of disturbed soil, the furrow cross-section and the particle sections
// (client/pictures.cpp).
std::string run_pictures_html(const v1::GetResultsResponse& res) {
  std::ostringstream h;
  bool any = false;
  for (const auto& r : res.runs()) {
    if (r.state() != v1::RUN_STATE_SUCCEEDED) continue;
    if (!furrow::client::has_top_view(r) && !furrow::client::has_cross_section(r)) continue;
    if (!any) h << "<h2>Disturbance pictures per run</h2>";
    any = true;
    h << "<h3>" << esc(r.spec().label()) << "</h3><p>" << esc(furrow::client::provenance(r))
      << "</p>";
    if (furrow::client::has_top_view(r)) h << furrow::client::top_view_svg(r);
    if (furrow::client::has_cross_section(r)) h << furrow::client::cross_section_svg(r);
    for (auto which : {furrow::client::Section::kAfter, furrow::client::Section::kRunning})
      if (furrow::client::has_section(r, which))
        h << furrow::client::particle_section_svg(r, which);
  }
  return h.str();
}

void write_report(const Conn& c, const std::string& study_id, const std::string& path) {
  const auto res = fetch_results(c, study_id);
  const auto& spec = res.study().spec();
  std::ostringstream h;
  h << "<!DOCTYPE html><html><head><meta charset='utf-8'><title>furrow study " << esc(study_id)
    << "</"
       "title><style>body{font-family:sans-serif;max-width:1000px;margin:auto}table{border-"
       "collapse:collapse}"
       "td,th{border:1px solid #ccc;padding:2px 6px;font-size:12px}</style></head><body>";
  h << "<h1>" << esc(spec.name().empty() ? study_id : spec.name()) << "</h1>";
  h << "<p>Study " << esc(study_id) << ": " << esc(v1::StudyKind_Name(spec.kind())) << ", "
    << res.study().runs_total() << " runs, state " << state_name(res.study().state())
    << ", requested fidelity " << furrow::spec::fidelity_name(spec.fidelity()) << ", seed "
    << spec.seed() << ".</p>";
  std::set<std::string> models;
  for (const auto& r : res.runs()) {
    if (r.has_summary())
      models.insert(r.summary().model_version() + " (fidelity " + r.summary().fidelity() + ")");
  }
  h << "<p>Numbers produced by: ";
  for (const auto& m : models) h << esc(m) << "; ";
  h << "</p>";

  const auto axes = furrow::spec::swept_axes(spec);
  if (!axes.empty()) {
    const std::string axis = axes.front();
    const char* outputs[] = {"draft_n", "vertical_n", "lateral_n"};
    for (const char* out : outputs) {
      std::map<std::string, Series> by_tool;
      for (const auto& r : res.runs()) {
        if (r.state() != v1::RUN_STATE_SUCCEEDED) continue;
        // Other axes at their first value: one line per tool.
        bool on_slice = true;
        for (size_t k = 1; k < axes.size(); ++k) {
          const auto& g = spec.grid();
          const double first = axes[k] == "gang_angle_deg"   ? g.gang_angle_deg(0)
                               : axes[k] == "tilt_angle_deg" ? g.tilt_angle_deg(0)
                               : axes[k] == "depth_m"        ? g.depth_m(0)
                                                             : g.speed_m_s(0);
          on_slice = on_slice && axis_value(r.spec().point(), axes[k]) == first;
        }
        if (!on_slice) continue;
        const auto& m = r.summary();
        const v1::Stat& st = std::string(out) == "draft_n"      ? m.draft_n()
                             : std::string(out) == "vertical_n" ? m.vertical_n()
                                                                : m.lateral_n();
        auto& s = by_tool[furrow::spec::tool_name(r.spec().tool())];
        s.name = furrow::spec::tool_name(r.spec().tool());
        s.x.push_back(axis_value(r.spec().point(), axis));
        s.y.push_back(st.mean());
        s.err.push_back(st.standard_error());
      }
      std::vector<Series> series;
      for (auto& [n, s] : by_tool) series.push_back(s);
      h << svg_plot(std::string(out) + " against " + axis + " (mean +- standard error)", axis, out,
                    series, false);
    }
  }
  if (spec.kind() == v1::STUDY_KIND_COMPARISON) {
    std::vector<std::pair<std::string, std::pair<double, double>>> bars;
    for (const auto& r : res.runs()) {
      if (r.state() != v1::RUN_STATE_SUCCEEDED) continue;
      if (!axes.empty() &&
          r.spec().point().SerializeAsString() != res.runs(0).spec().point().SerializeAsString())
        continue;
      bars.push_back({furrow::spec::tool_name(r.spec().tool()),
                      {r.summary().draft_n().mean(), r.summary().draft_n().standard_error()}});
    }
    h << svg_bars("Mean draft by opener", "draft_n", bars);
  }
  std::vector<Series> hist;
  for (const auto& r : res.runs()) {
    if (r.state() != v1::RUN_STATE_SUCCEEDED || hist.size() >= 8) continue;
    const auto samples = fetch_history(c, r.run_id());
    Series s;
    s.name = r.spec().label();
    const size_t stride = std::max<size_t>(1, samples.size() / 400);  // keep the file small
    for (size_t i = 0; i < samples.size(); i += stride) {
      s.x.push_back(samples[i].time_s());
      s.y.push_back(samples[i].draft_n());
    }
    hist.push_back(std::move(s));
  }
  h << svg_plot("Draft force histories (first runs)", "time_s", "draft_n", hist, true);
  std::vector<Series> profiles;  // the furrow cross-section each run left behind
  for (const auto& r : res.runs()) {
    const auto& m = r.summary();
    if (m.furrow_profile_x_m_size() == 0 || profiles.size() >= 8) continue;
    Series s;
    s.name = r.spec().label();
    s.x.assign(m.furrow_profile_x_m().begin(), m.furrow_profile_x_m().end());
    s.y.assign(m.furrow_profile_z_m().begin(), m.furrow_profile_z_m().end());
    s.y.resize(s.x.size());
    profiles.push_back(std::move(s));
  }
  if (!profiles.empty()) {
    h << svg_plot("Furrow profiles at mid-bin (soil surface after the pass)", "x_m", "z_m",
                  profiles, true);
  }
  h << furrow::client::validation_html(res.study().analysis_json());
  h << furrow::client::loop_html(res.study().analysis_json());
  h << run_pictures_html(res);
  h << "<h2>Runs</h2><table><tr><th>run</th><th>label</th><th>state</th><th>draft_n</"
       "th><th>vertical_n</th>"
       "<th>lateral_n</th><th>fidelity</th><th>seed</th><th>model</th></tr>";
  for (const auto& r : res.runs()) {
    const auto& m = r.summary();
    h << "<tr><td>" << esc(r.run_id()) << "</td><td>" << esc(r.spec().label()) << "</td><td>"
      << state_name(r.state()) << "</td><td>" << num(m.draft_n().mean()) << " &plusmn; "
      << num(m.draft_n().standard_error()) << "</td><td>" << num(m.vertical_n().mean())
      << "</td><td>" << num(m.lateral_n().mean()) << "</td><td>" << esc(m.fidelity()) << "</td><td>"
      << m.seed() << "</td><td>" << esc(m.model_version()) << "</td></tr>";
  }
  h << "</table><h2>Analysis</h2><pre>" << esc(res.study().analysis_json())
    << "</pre></body></html>\n";
  std::ofstream out(path);
  if (!out) throw Failure{"cannot write " + path};
  out << h.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"furrow: submit and inspect DEM studies on a furrow-server"};
  app.require_subcommand(1);
  Conn c;
  c.server = std::getenv("FURROW_SERVER") ? std::getenv("FURROW_SERVER") : "127.0.0.1:50551";
  c.token = std::getenv("FURROW_TOKEN") ? std::getenv("FURROW_TOKEN") : "";
  app.add_option("--server", c.server, "HOST:PORT (env FURROW_SERVER)");
  app.add_option("--token", c.token, "bearer token (env FURROW_TOKEN)");
  app.add_option("--tls-ca", c.tls_ca, "PEM CA or server certificate: use TLS");

  std::string file, study_id, run_id, format = "table", key, output, state, name, description,
                                      soil_preset;
  bool wait = false, samples = false;
  int limit = 50;

  auto* submit = app.add_subcommand("submit", "submit a study (YAML or JSON); prints its id");
  submit->add_option("FILE", file)->required();
  submit->add_flag("--wait", wait, "follow the study with a progress bar until it ends");
  submit->add_option("--idempotency-key", key,
                     "a resubmit with the same key returns the same study");
  auto* list = app.add_subcommand("list", "list studies, newest first");
  list->add_option("--state", state, "queued, running, succeeded, failed, cancelled");
  list->add_option("--name", name, "name contains");
  list->add_option("--limit", limit, "at most this many")->check(CLI::Range(1, 1000));
  auto* status = app.add_subcommand("status", "a study's state and its runs");
  status->add_option("STUDY", study_id)->required();
  auto* watch = app.add_subcommand("watch", "follow a study's events until it ends");
  watch->add_option("STUDY", study_id)->required();
  watch->add_flag("--samples", samples, "also print live force-history samples");
  bool progress = false;
  watch->add_flag("--progress", progress, "a progress bar with ETA instead of event lines");
  auto* results = app.add_subcommand("results", "per-run results");
  results->add_option("STUDY", study_id)->required();
  results->add_option("--format", format, "table, csv or json")
      ->check(CLI::IsMember({"table", "csv", "json"}));
  auto* history = app.add_subcommand("history", "a run's stored force history as CSV");
  history->add_option("RUN", run_id)->required();
  auto* exp = app.add_subcommand(
      "export",
      "write a run's history (CSV), summary and spec (JSON), disturbance pictures (SVG) and VTK "
      "snapshot into a directory");
  exp->add_option("RUN", run_id)->required();
  exp->add_option("-o,--output,--dir", output, "directory (default: the run id)");
  auto* cancel = app.add_subcommand("cancel", "cancel a study's queued and running runs");
  cancel->add_option("STUDY", study_id)->required();
  auto* dataset = app.add_subcommand("dataset", "measured datasets");
  dataset->require_subcommand(1);
  auto* dadd = dataset->add_subcommand("add", "upload a CSV dataset (docs/datasets.md)");
  dadd->add_option("FILE", file)->required();
  dadd->add_option("--name", name, "dataset name (default: the file's name without .csv)");
  dadd->add_option("--description", description);
  dadd->add_option("--soil-preset", soil_preset, "soil of the measurements (sandy_loam, clay)");
  auto* dlist = dataset->add_subcommand("list", "list datasets");
  std::string dataset_id;
  auto* dshow = dataset->add_subcommand("show", "a dataset's rows: point and measured outputs");
  dshow->add_option("DATASET", dataset_id)->required();
  auto* loop_cmd = app.add_subcommand("loop", "loop studies (closing the loop with data)");
  loop_cmd->require_subcommand(1);
  auto* loop_report = loop_cmd->add_subcommand("report", "a loop study's report (Markdown)");
  loop_report->add_option("STUDY", study_id)->required();
  bool loop_json = false;
  loop_report->add_flag("--json", loop_json, "the stored report JSON instead");
  auto* report = app.add_subcommand("report", "write one self-contained HTML report");
  report->add_option("STUDY", study_id)->required();
  report->add_option("-o,--output", output, "file (default STUDY.html)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    c.open();
    auto studies = v1::StudyService::NewStub(c.channel);
    if (*submit) {
      v1::SubmitStudyRequest req;
      try {
        *req.mutable_spec() = furrow::spec::parse_study_file(file);
        furrow::spec::check_message_size(req.spec(), "");
      } catch (const std::invalid_argument& e) {
        throw Failure{file + ": " + e.what()};
      }
      req.set_idempotency_key(key);
      v1::SubmitStudyResponse resp;
      grpc::ClientContext ctx;
      c.setup(ctx);
      check(studies->SubmitStudy(&ctx, req, &resp), c);
      std::cout << resp.study_id() << std::endl;
      if (!wait) return 0;
      std::map<std::string, v1::Run> runs;
      v1::Study fin;
      const auto start = std::chrono::steady_clock::now();
      int total = study_total(c, resp.study_id());
      follow(
          c, resp.study_id(), false,
          [&](const v1::StudyEvent& e) {
            if (e.has_run()) runs[e.run().run_id()] = e.run();
            if (e.has_study()) total = e.study().runs_total();
            total = std::max(total, static_cast<int>(runs.size()));
            progress_bar(runs, total, start);
          },
          &fin);
      std::fprintf(stderr, "\nstudy %s %s: %d runs, %d failed\n", resp.study_id().c_str(),
                   state_name(fin.state()).c_str(), fin.runs_total(), fin.runs_failed());
      return fin.state() == v1::STUDY_STATE_SUCCEEDED ? 0 : 1;
    }
    if (*list) {
      v1::ListStudiesRequest req;
      if (!state.empty()) {
        std::string s = "STUDY_STATE_" + state;
        std::transform(s.begin(), s.end(), s.begin(), ::toupper);
        v1::StudyState st;
        if (!v1::StudyState_Parse(s, &st)) throw Failure{"--state: unknown state '" + state + "'"};
        req.set_state(st);
      }
      req.set_name_contains(name);
      req.set_page_size(limit);
      v1::ListStudiesResponse resp;
      grpc::ClientContext ctx;
      c.setup(ctx);
      check(studies->ListStudies(&ctx, req, &resp), c);
      std::vector<std::vector<std::string>> rows;
      for (const auto& s : resp.studies()) {
        rows.push_back({s.study_id(), s.spec().name(), s.owner().empty() ? "-" : s.owner(),
                        state_name(s.state()),
                        std::to_string(s.runs_done()) + "/" + std::to_string(s.runs_total()),
                        std::to_string(s.runs_failed()),
                        furrow::spec::fidelity_name(s.spec().fidelity())});
      }
      print_table({"study", "name", "owner", "state", "done", "failed", "fidelity"}, rows);
      return 0;
    }
    if (*status) {
      const auto res = fetch_results(c, study_id);
      const auto& s = res.study();
      std::cout << s.study_id() << "  " << furrow::client::terminal_safe(s.spec().name()) << "  "
                << state_name(s.state()) << "  " << s.runs_done() << "/" << s.runs_total()
                << " done, " << s.runs_failed() << " failed\n";
      if (!s.loop_stage().empty()) std::cout << "loop stage: " << s.loop_stage() << "\n";
      std::vector<std::vector<std::string>> rows;
      for (const auto& r : res.runs()) {
        rows.push_back({r.run_id(), r.spec().label(), state_name(r.state()),
                        std::to_string(r.attempts()), num(std::round(r.progress() * 100)) + "%",
                        r.worker(), r.error()});
      }
      print_table({"run", "label", "state", "attempts", "progress", "worker", "note"}, rows);
      return 0;
    }
    if (*watch && progress) {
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
      std::fprintf(stderr, "\nstudy %s %s: %d runs, %d failed\n", study_id.c_str(),
                   state_name(fin.state()).c_str(), fin.runs_total(), fin.runs_failed());
      return fin.state() == v1::STUDY_STATE_SUCCEEDED ? 0 : 1;
    }
    if (*watch) {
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
                std::cout << "sample " << e.samples().run_id() << " step " << h.step()
                          << " draft_n " << num(h.draft_n()) << "\n";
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
    if (*results) {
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
        rows.push_back(
            {r.run_id(), r.spec().label(), furrow::spec::tool_name(r.spec().tool()),
             num(p.gang_angle_deg()), num(p.tilt_angle_deg()), num(p.depth_m()), num(p.speed_m_s()),
             state_name(r.state()), v(m.draft_n().mean()), v(m.draft_n().standard_error()),
             v(m.vertical_n().mean()), v(m.vertical_n().standard_error()), v(m.lateral_n().mean()),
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
        std::cout << furrow::client::validation_text(res.study().analysis_json());
      }
      return 0;
    }
    if (*history) {
      const auto samples_v = fetch_history(c, run_id);
      std::cout << furrow::client::history_csv_header();
      for (const auto& h : samples_v) std::cout << furrow::client::history_csv_line(h);
      return 0;
    }
    if (*exp) {
      if (output.empty()) output = run_id;
      furrow::client::export_run(
          c.channel, [&c](grpc::ClientContext& ctx, int timeout_s) { c.setup(ctx, timeout_s); },
          run_id, output);
      std::cout << output << "\n";
      return 0;
    }
    if (*cancel) {
      v1::CancelStudyRequest req;
      req.set_study_id(study_id);
      v1::CancelStudyResponse resp;
      grpc::ClientContext ctx;
      c.setup(ctx);
      check(studies->CancelStudy(&ctx, req, &resp), c);
      std::cout << "cancelled " << resp.runs_cancelled() << " runs of " << study_id << "\n";
      return 0;
    }
    if (*dshow) {
      auto ds = v1::DatasetService::NewStub(c.channel);
      grpc::ClientContext ctx;
      c.setup(ctx);
      v1::GetDatasetRequest req;
      req.set_dataset_id(dataset_id);
      v1::Dataset d;
      check(ds->GetDataset(&ctx, req, &d), c);
      std::cout << d.dataset_id() << "  " << furrow::client::terminal_safe(d.name()) << "  soil "
                << (d.soil().preset().empty() ? "-" : furrow::client::terminal_safe(d.soil().preset()))
                << "  " << d.rows_size() << " rows\n";
      if (!d.description().empty())
        std::cout << furrow::client::terminal_safe(d.description()) << "\n";
      std::vector<std::vector<std::string>> rows;
      auto g = [](double v) {
        std::ostringstream os;
        os << v;
        return os.str();
      };
      for (const auto& line : d.comments()) std::cout << "# " << furrow::client::terminal_safe(line) << "\n";
      for (int i = 0; i < d.rows_size(); ++i) {
        const auto& r = d.rows(i);
        // A mean row's operating columns list its points, as the CSV does ("0;10;20").
        std::string gang, tilt, depth, speed;
        for (const auto& p : furrow::spec::row_points(r)) {
          const char* sep = gang.empty() ? "" : ";";
          gang += sep + g(p.gang_angle_deg());
          tilt += sep + g(p.tilt_angle_deg());
          depth += sep + g(p.depth_m());
          speed += sep + g(p.speed_m_s());
        }
        const std::string id = r.row_id().empty() ? std::to_string(i) : r.row_id();
        for (const auto& m : r.measurements()) {
          rows.push_back({furrow::client::terminal_safe(id), furrow::client::terminal_safe(r.tool()),
                          r.soil().empty() ? "-" : furrow::client::terminal_safe(r.soil()), gang,
                          tilt, depth, speed, m.output(), g(m.value()),
                          m.sd() > 0 ? g(m.sd()) : "-",
                          m.standard_error() > 0 ? g(m.standard_error()) : "-",
                          m.count() > 0 ? std::to_string(m.count()) : "-",
                          furrow::client::terminal_safe(m.note())});
        }
      }
      print_table({"row", "tool", "soil", "gang (deg)", "tilt (deg)", "depth (m)", "speed (m/s)",
                   "output", "value (SI)", "sd", "se", "count", "note"},
                  rows);
      return 0;
    }
    if (*dadd || *dlist) {
      auto ds = v1::DatasetService::NewStub(c.channel);
      grpc::ClientContext ctx;
      c.setup(ctx);
      if (*dadd) {
        v1::AddDatasetRequest req;
        try {
          *req.mutable_dataset() = furrow::spec::read_dataset_file(file);
          furrow::spec::check_message_size(req.dataset(), "dataset");
        } catch (const furrow::loop::DatasetError& e) {
          throw Failure{e.what()};  // names the file, line and column
        } catch (const std::invalid_argument& e) {
          throw Failure{file + ": " + e.what()};
        }
        if (!name.empty()) req.mutable_dataset()->set_name(name);
        req.mutable_dataset()->set_description(description);
        if (!soil_preset.empty()) req.mutable_dataset()->mutable_soil()->set_preset(soil_preset);
        v1::AddDatasetResponse resp;
        check(ds->AddDataset(&ctx, req, &resp), c);
        std::cout << resp.dataset_id() << "\n";
      } else {
        v1::ListDatasetsResponse resp;
        check(ds->ListDatasets(&ctx, v1::ListDatasetsRequest(), &resp), c);
        std::vector<std::vector<std::string>> rows;
        for (const auto& d : resp.datasets())
          rows.push_back({d.dataset_id(), d.name(), d.description()});
        print_table({"dataset", "name", "description"}, rows);
      }
      return 0;
    }
    if (*loop_report) {
      const auto res = fetch_results(c, study_id);
      try {
        std::cout << furrow::client::loop_report_text(res.study().analysis_json(), loop_json);
      } catch (const std::runtime_error& e) {
        throw Failure{study_id + ": " + e.what()};
      }
      return 0;
    }
    if (*report) {
      if (output.empty()) output = study_id + ".html";
      write_report(c, study_id, output);
      std::cout << output << "\n";
      return 0;
    }
  } catch (const Failure& f) {
    std::fprintf(stderr, "furrow: %s\n", f.message.c_str());
    return f.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow: %s\n", e.what());
    return 1;
  }
  return 0;
}
