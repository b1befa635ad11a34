#pragma once
// `furrow report STUDY`: a study as one self-contained HTML file.
// Inline SVG plots, the validation and loop sections, the disturbance pictures per run, the runs
// table.
#include <string>

#include "conn.h"
#include "furrow/v1/study_service.pb.h"

namespace furrow::client {

// Fetches the study's results and the first runs' histories and writes the report to `path`.
// Throws Failure when the file cannot be written.
void write_report(const Conn& c, const std::string& study_id, const std::string& path);

// Per run: the top view of disturbed soil, the furrow cross-section and the particle sections
// (client/pictures.cpp); empty when no succeeded run has pictures.
std::string run_pictures_html(const furrow::v1::GetResultsResponse& res);

}  // namespace furrow::client
