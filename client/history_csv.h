#pragma once
// A run's force history as CSV, one writer for `furrow history` (stdout) and `furrow export`'s
// history.csv: the same header and the same number format in both.
#include <string>

#include "furrow/v1/study_service.pb.h"

namespace furrow::client {

// "%.6g": six significant digits, the CLI's number format for values it prints.
std::string number_text(double v);

// The header line, newline included.
std::string history_csv_header();
// One sample as a line, newline included.
std::string history_csv_line(const furrow::v1::HistorySample& h);

}  // namespace furrow::client
