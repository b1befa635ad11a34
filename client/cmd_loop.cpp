// Loop-study commands: loop report (the report itself is built in loop_report.cpp).
#include <iostream>
#include <stdexcept>

#include "commands.h"
#include "loop_report.h"

namespace furrow::client::commands {

int loop_report(const Conn& c, const std::string& study_id, bool json) {
  const auto res = fetch_results(c, study_id);
  try {
    std::cout << loop_report_text(res.study().analysis_json(), json);
  } catch (const std::runtime_error& e) {
    throw Failure{study_id + ": " + e.what()};
  }
  return 0;
}

}  // namespace furrow::client::commands
