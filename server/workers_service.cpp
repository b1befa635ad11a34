// StudyService.ListWorkers: the workers the registry heard from, and those holding runs (a run
// leased before a restart names a worker that has not called Lease since), with the runs the
// caller may see named and the others counted.
#include <algorithm>
#include <map>

#include "services.h"

namespace furrow::server {

namespace v1 = furrow::v1;
using grpc::Status;

Status StudyServiceImpl::ListWorkers(grpc::ServerContext* ctx, const v1::ListWorkersRequest*,
                                     v1::ListWorkersResponse* resp) {
  if (auto a = s_.auth.check(ctx, Role::kClient, "StudyService.ListWorkers"); !a.ok()) return a;
  const Caller caller = s_.auth.caller(ctx);
  std::map<std::string, v1::Worker> by_name;
  for (const auto& e : s_.workers.entries()) {
    v1::Worker& w = by_name[e.name];
    w.set_name(e.name);
    w.set_threads(e.threads);
    for (const auto& c : e.capabilities) w.add_capabilities(c);
    w.set_last_seen_unix_ms(e.last_seen_unix_ms);
  }
  std::map<std::string, bool> may_see;  // study id -> visible to the caller
  for (const auto& r : s_.store.leased_runs()) {
    v1::Worker& w = by_name[r.worker];
    w.set_name(r.worker);
    w.set_last_seen_unix_ms(std::max(w.last_seen_unix_ms(), r.updated_unix_ms));
    auto seen = may_see.find(r.study_id);
    if (seen == may_see.end())
      seen = may_see.emplace(r.study_id, s_.visible_study(caller, r.study_id).has_value()).first;
    if (seen->second)
      w.add_run_ids(r.run_id);
    else
      w.set_hidden_runs(w.hidden_runs() + 1);
  }
  for (auto& [name, w] : by_name) *resp->add_workers() = std::move(w);
  return Status::OK;
}

}  // namespace furrow::server
