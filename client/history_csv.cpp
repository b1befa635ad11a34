#include "history_csv.h"

#include <cstdio>

namespace furrow::client {

std::string number_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string history_csv_header() {
  return "step,time_s,tool_travel_m,draft_n,vertical_n,lateral_n,torque_nm,spin_rad_s\n";
}

std::string history_csv_line(const furrow::v1::HistorySample& h) {
  return std::to_string(h.step()) + "," + number_text(h.time_s()) + "," +
         number_text(h.tool_travel_m()) + "," + number_text(h.draft_n()) + "," +
         number_text(h.vertical_n()) + "," + number_text(h.lateral_n()) + "," +
         number_text(h.torque_nm()) + "," + number_text(h.spin_rad_s()) + "\n";
}

}  // namespace furrow::client
