// How the CLI prints values on stdout: numbers, run and study states, aligned tables.
#include "cli_text.h"

#include <algorithm>
#include <iostream>

#include "history_csv.h"
#include "terminal_text.h"

namespace furrow::client {

namespace v1 = furrow::v1;

std::string num(double v) { return number_text(v); }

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

void print_table(const std::vector<std::string>& head,
                 const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> w(head.size());
  for (size_t i = 0; i < head.size(); ++i) w[i] = head[i].size();
  // Every cell made inert for the terminal first (names, labels, notes come from the store).
  std::vector<std::vector<std::string>> safe;
  for (const auto& r : rows) {
    safe.emplace_back();
    for (const auto& cell : r) safe.back().push_back(terminal_safe(cell));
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

}  // namespace furrow::client
