#pragma once
// How the CLI prints values on stdout: numbers, run and study states, aligned tables.
#include <string>
#include <vector>

#include "furrow/v1/study_service.pb.h"

namespace furrow::client {

// The CLI's one number format (history_csv.h's number_text).
std::string num(double v);

// "queued", "running", "succeeded", "failed", "cancelled" ("unknown" otherwise).
std::string state_name(furrow::v1::RunState s);
std::string state_name(furrow::v1::StudyState s);

// A header and rows as left-aligned columns two spaces apart. Every row cell is made terminal-safe
// first (names, labels, notes come from the store).
void print_table(const std::vector<std::string>& head,
                 const std::vector<std::vector<std::string>>& rows);

}  // namespace furrow::client
