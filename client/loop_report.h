#pragma once
// The CLI's views of a validation study's errors and a loop study's report, from the study's
// stored analysis JSON (docs/service.md): kept apart from client/main.cpp so the two evolve
// separately.
#include <string>

namespace furrow::client {

// `furrow loop report STUDY`: the stored Markdown report (or, with json, the stored report JSON).
// Throws std::runtime_error with one clear line when the study has no finished loop report.
std::string loop_report_text(const std::string& analysis_json, bool json);

// `furrow results STUDY` for a validation study: the per-row and per-output error tables as
// plain text; empty when the analysis has no validation section.
std::string validation_text(const std::string& analysis_json);

}  // namespace furrow::client
