// Run commands: history (the force history as CSV) and export (a run's artefacts as files).
#include <iostream>

#include "commands.h"
#include "export.h"
#include "history_csv.h"

namespace furrow::client::commands {

int history(const Conn& c, const std::string& run_id) {
  const auto samples = fetch_history(c, run_id);
  std::cout << history_csv_header();
  for (const auto& h : samples) std::cout << history_csv_line(h);
  return 0;
}

int export_files(const Conn& c, const std::string& run_id, const std::string& output_dir) {
  const std::string dir = output_dir.empty() ? run_id : output_dir;
  export_run(
      c.channel, [&c](grpc::ClientContext& ctx, int timeout_s) { c.setup(ctx, timeout_s); }, run_id,
      dir);
  std::cout << dir << "\n";
  return 0;
}

}  // namespace furrow::client::commands
