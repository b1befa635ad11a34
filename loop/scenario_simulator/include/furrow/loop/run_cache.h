#pragma once
// Finished loop runs kept on disk, so that a loop stopped by a crash or the end of a session
// resumes where it stopped and never simulates the same run twice (the local driver,
// furrow_loop_run --run-cache). The service keeps its runs in its store instead.
#include <map>
#include <string>

#include "furrow/loop/outputs.h"
#include "furrow/loop/sim_request.h"

namespace furrow::loop {

// What makes a run: the engine's model version, fidelity, bed seed, tool, soil, point and every
// effect field, numbers written exactly. Two requests with the same key are the same simulation
// (the engine is deterministic); a new Effects field must be added here.
std::string run_key(const SimRequest& request);

// One line per finished run, "key<TAB> output=value ...", appended and flushed as each run ends.
// A last line cut short by a crash (no newline) is ignored on reading.
class RunCache {
 public:
  explicit RunCache(std::string path);  // "" = in memory only
  const Outputs* find(const std::string& key) const;
  void add(const std::string& key, const Outputs& outputs);
  std::size_t size() const { return runs_.size(); }

 private:
  std::string path_;
  std::map<std::string, Outputs> runs_;
};

}  // namespace furrow::loop
