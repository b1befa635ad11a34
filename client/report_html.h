#pragma once
// `furrow report STUDY`: a study as one HTML file that opens offline: the dashboard's study page
// (its plots, tables and analysis sections, drawn by the dashboard's own scripts and uPlot) with
// the server's answers embedded (standalone_page.h), and the first runs' force histories and
// disturbance pictures.
#include <string>

#include "conn.h"

namespace furrow::client {

// Fetches the study's results, the visible datasets and the first runs' histories and writes the
// report to `path`. Throws Failure when the file cannot be written.
void write_report(const Conn& c, const std::string& study_id, const std::string& path);

}  // namespace furrow::client
