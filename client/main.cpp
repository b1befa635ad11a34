// furrow, the command-line client (docs/service.md): its options and the dispatch to commands.h.
// CLI11 is included in this translation unit only: it is slow to compile. Every error is one line
// on stderr and a non-zero exit code.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "commands.h"

namespace {

using furrow::client::Conn;
using furrow::client::Failure;

// Every option's value: CLI11 writes them while parsing, the dispatch passes them on.
struct Args {
  std::string file, study_id, run_id, dataset_id, output;
  std::string format = "table", key, state, name, description, soil_preset;
  bool wait = false, samples = false, progress = false, loop_json = false;
  int limit = 50;
};

// The subcommands, to see which one was given.
struct Subcommands {
  CLI::App *submit, *list, *status, *watch, *results, *history, *exp, *cancel, *dataset_add,
      *dataset_list, *dataset_show, *loop_report, *report, *workers;
};

Subcommands add_subcommands(CLI::App& app, Args& a) {
  Subcommands s{};
  s.submit = app.add_subcommand("submit", "submit a study (YAML or JSON); prints its id");
  s.submit->add_option("FILE", a.file)->required();
  s.submit->add_flag("--wait", a.wait, "follow the study with a progress bar until it ends");
  s.submit->add_option("--idempotency-key", a.key,
                       "a resubmit with the same key returns the same study");
  s.list = app.add_subcommand("list", "list studies, newest first");
  s.list->add_option("--state", a.state, "queued, running, succeeded, failed, cancelled");
  s.list->add_option("--name", a.name, "name contains");
  s.list->add_option("--limit", a.limit, "at most this many")->check(CLI::Range(1, 1000));
  s.status = app.add_subcommand("status", "a study's state and its runs");
  s.status->add_option("STUDY", a.study_id)->required();
  s.watch = app.add_subcommand("watch", "follow a study's events until it ends");
  s.watch->add_option("STUDY", a.study_id)->required();
  s.watch->add_flag("--samples", a.samples, "also print live force-history samples");
  s.watch->add_flag("--progress", a.progress, "a progress bar with ETA instead of event lines");
  s.results = app.add_subcommand("results", "per-run results");
  s.results->add_option("STUDY", a.study_id)->required();
  s.results->add_option("--format", a.format, "table, csv or json")
      ->check(CLI::IsMember({"table", "csv", "json"}));
  s.history = app.add_subcommand("history", "a run's stored force history as CSV");
  s.history->add_option("RUN", a.run_id)->required();
  s.exp = app.add_subcommand(
      "export",
      "write a run's history (CSV), summary and spec (JSON), disturbance pictures (SVG) and VTK "
      "snapshot into a directory");
  s.exp->add_option("RUN", a.run_id)->required();
  s.exp->add_option("-o,--output,--dir", a.output, "directory (default: the run id)");
  s.cancel = app.add_subcommand("cancel", "cancel a study's queued and running runs");
  s.cancel->add_option("STUDY", a.study_id)->required();
  auto* dataset = app.add_subcommand("dataset", "measured datasets");
  dataset->require_subcommand(1);
  s.dataset_add = dataset->add_subcommand("add", "upload a CSV dataset (docs/datasets.md)");
  s.dataset_add->add_option("FILE", a.file)->required();
  s.dataset_add->add_option("--name", a.name,
                            "dataset name (default: the file's name without .csv)");
  s.dataset_add->add_option("--description", a.description);
  s.dataset_add->add_option("--soil-preset", a.soil_preset,
                            "soil of the measurements (sandy_loam, clay)");
  s.dataset_list = dataset->add_subcommand("list", "list datasets");
  s.dataset_show = dataset->add_subcommand("show", "a dataset's rows: point and measured outputs");
  s.dataset_show->add_option("DATASET", a.dataset_id)->required();
  auto* loop = app.add_subcommand("loop", "loop studies (closing the loop with data)");
  loop->require_subcommand(1);
  s.loop_report = loop->add_subcommand("report", "a loop study's report (Markdown)");
  s.loop_report->add_option("STUDY", a.study_id)->required();
  s.loop_report->add_flag("--json", a.loop_json, "the stored report JSON instead");
  s.workers = app.add_subcommand("workers", "the workers the server has heard from and their runs");
  s.report = app.add_subcommand("report", "write one self-contained HTML report");
  s.report->add_option("STUDY", a.study_id)->required();
  s.report->add_option("-o,--output", a.output, "file (default STUDY.html)");
  return s;
}

// Runs the one subcommand given; returns its exit code.
int dispatch(const Subcommands& s, const Args& a, const Conn& c) {
  namespace cmd = furrow::client::commands;
  if (*s.submit) return cmd::submit(c, a.file, a.key, a.wait);
  if (*s.list) return cmd::list(c, a.state, a.name, a.limit);
  if (*s.status) return cmd::status(c, a.study_id);
  if (*s.watch)
    return a.progress ? cmd::watch_progress(c, a.study_id) : cmd::watch(c, a.study_id, a.samples);
  if (*s.results) return cmd::results(c, a.study_id, a.format);
  if (*s.history) return cmd::history(c, a.run_id);
  if (*s.exp) return cmd::export_files(c, a.run_id, a.output);
  if (*s.cancel) return cmd::cancel(c, a.study_id);
  if (*s.dataset_show) return cmd::dataset_show(c, a.dataset_id);
  if (*s.dataset_add) return cmd::dataset_add(c, a.file, a.name, a.description, a.soil_preset);
  if (*s.dataset_list) return cmd::dataset_list(c);
  if (*s.loop_report) return cmd::loop_report(c, a.study_id, a.loop_json);
  if (*s.report) return cmd::report(c, a.study_id, a.output);
  if (*s.workers) return cmd::workers(c);
  return 0;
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
  Args args;
  const Subcommands commands = add_subcommands(app, args);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    c.open();
    return dispatch(commands, args, c);
  } catch (const Failure& f) {
    std::fprintf(stderr, "furrow: %s\n", f.message.c_str());
    return f.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow: %s\n", e.what());
    return 1;
  }
}
