#pragma once
// The CLI's subcommands as plain functions, one per `furrow ...` command (docs/service.md).
// main.cpp parses the command line with CLI11 and calls one of these. Each prints its output on
// stdout and returns the exit code; a failure throws Failure (conn.h) or std::exception with one
// line for main to print.
#include <string>

#include "conn.h"

namespace furrow::client::commands {

// Studies (cmd_studies.cpp).
// `furrow submit FILE`: prints the study's id; with `wait`, follows it with a progress bar and
// returns 0 only when it succeeded.
int submit(const Conn& c, const std::string& file, const std::string& idempotency_key, bool wait);
// `furrow list`: `state` is empty or a state's name in any case; `name_contains` may be empty.
int list(const Conn& c, const std::string& state, const std::string& name_contains, int limit);
// `furrow status STUDY`.
int status(const Conn& c, const std::string& study_id);
// `furrow watch STUDY`: one line per event until the study ends; 0 only when it succeeded.
int watch(const Conn& c, const std::string& study_id, bool samples);
// `furrow watch STUDY --progress`: a progress bar with ETA on stderr instead of event lines.
int watch_progress(const Conn& c, const std::string& study_id);
// `furrow results STUDY`: `format` is table, csv or json.
int results(const Conn& c, const std::string& study_id, const std::string& format);
// `furrow cancel STUDY`.
int cancel(const Conn& c, const std::string& study_id);
// `furrow report STUDY`: the HTML report (report_html.h) into `output` (empty: STUDY.html).
int report(const Conn& c, const std::string& study_id, const std::string& output);

// Runs (cmd_runs.cpp).
// `furrow history RUN`: the stored force history as CSV.
int history(const Conn& c, const std::string& run_id);
// `furrow export RUN`: the run's artefacts (export.h) into `output_dir` (empty: the run id).
int export_files(const Conn& c, const std::string& run_id, const std::string& output_dir);

// Workers (cmd_workers.cpp).
// `furrow workers`: every worker the server has heard from, its runs (other owners' counted).
int workers(const Conn& c);

// Measured datasets (cmd_datasets.cpp).
// `furrow dataset add FILE`: empty `name` or `soil_preset` keep the file's.
int dataset_add(const Conn& c, const std::string& file, const std::string& name,
                const std::string& description, const std::string& soil_preset);
int dataset_list(const Conn& c);
int dataset_show(const Conn& c, const std::string& dataset_id);

// Loop studies (cmd_loop.cpp).
// `furrow loop report STUDY`: the stored Markdown report, or with `json` the report JSON.
int loop_report(const Conn& c, const std::string& study_id, bool json);

}  // namespace furrow::client::commands
