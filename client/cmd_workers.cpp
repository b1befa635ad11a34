// `furrow workers`: every worker the server has heard from, with the runs it holds.
#include <chrono>
#include <sstream>
#include <string>
#include <vector>

#include "cli_text.h"
#include "commands.h"

namespace furrow::client::commands {

namespace v1 = furrow::v1;

namespace {
std::string joined(const std::vector<std::string>& parts, const char* sep) {
  std::string out;
  for (const auto& p : parts) {
    if (!out.empty()) out.append(sep);
    out.append(p);
  }
  return out;
}
}  // namespace

int workers(const Conn& c) {
  auto stub = v1::StudyService::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.setup(ctx);
  v1::ListWorkersResponse res;
  check(stub->ListWorkers(&ctx, v1::ListWorkersRequest(), &res), c);
  const auto now = std::chrono::duration_cast<std::chrono::milliseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();
  std::vector<std::vector<std::string>> rows;
  for (const auto& w : res.workers()) {
    std::vector<std::string> held(w.run_ids().begin(), w.run_ids().end());
    if (w.hidden_runs() > 0) {
      std::ostringstream hidden;  // (string + literal trips GCC 12's -Wrestrict here)
      hidden << '+' << w.hidden_runs() << " of other owners";
      held.push_back(hidden.str());
    }
    const std::string kinds = joined({w.capabilities().begin(), w.capabilities().end()}, ","),
                      runs = joined(held, " ");
    rows.push_back({w.name(), w.threads() > 0 ? std::to_string(w.threads()) : "default", kinds,
                    num((now - w.last_seen_unix_ms()) / 1000.0), runs.empty() ? "idle" : runs});
  }
  print_table({"worker", "threads", "tool kinds", "last heard (s ago)", "runs"}, rows);
  return 0;
}

}  // namespace furrow::client::commands
