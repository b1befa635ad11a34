#include "auth.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace furrow::server {
namespace {
const char* role_name(Role r) {
  switch (r) {
    case Role::kClient:
      return "client";
    case Role::kReader:
      return "reader";
    case Role::kWorker:
      return "worker";
    default:
      return "admin";
  }
}
// The calls a reader token may make: those that change nothing.
bool is_read_call(const std::string& method) {
  static const char* const kReads[] = {
      "StudyService.GetStudy",    "StudyService.ListStudies",  "StudyService.WatchStudy",
      "StudyService.GetResults",  "StudyService.GetHistory",   "StudyService.GetSnapshot",
      "StudyService.ListWorkers", "DatasetService.ListDatasets", "DatasetService.GetDataset"};
  for (const char* r : kReads)
    if (method == r) return true;
  return false;
}
}  // namespace

Auth Auth::from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read token file " + path);
  Auth a;
  a.open_ = false;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    std::istringstream ls(line);
    std::string token, role;
    if (!(ls >> token) || token[0] == '#') continue;
    if (!(ls >> role)) {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": expected TOKEN ROLE [NAME]");
    }
    // A bearer token is the whole secret: short ones can be guessed over the network.
    if (token.size() < kMinTokenLength) {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": the token is " +
                               std::to_string(token.size()) + " characters; at least " +
                               std::to_string(kMinTokenLength) +
                               " (for example the output of `openssl rand -hex 16`)");
    }
    std::string name;
    ls >> name;
    if (name.empty()) name = role + "-line-" + std::to_string(n);
    if (role == "client") {
      a.tokens_[token] = {Role::kClient, name};
    } else if (role == "reader") {
      a.tokens_[token] = {Role::kReader, name};
    } else if (role == "worker") {
      a.tokens_[token] = {Role::kWorker, name};
    } else if (role == "admin") {
      a.tokens_[token] = {Role::kAdmin, name};
    } else {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": unknown role '" + role +
                               "'; allowed: client, reader, worker, admin");
    }
  }
  if (a.tokens_.empty()) throw std::runtime_error("token file " + path + " holds no tokens");
  return a;
}

grpc::Status Auth::check(const grpc::ServerContext* ctx, Role needed, const char* method) const {
  if (open_) return grpc::Status::OK;
  const auto& md = ctx->client_metadata();
  auto it = md.find("authorization");
  if (it == md.end()) {
    return {grpc::StatusCode::UNAUTHENTICATED,
            "missing bearer token (metadata 'authorization: Bearer TOKEN')"};
  }
  const std::string value(it->second.data(), it->second.size());
  const std::string prefix = "Bearer ";
  if (value.rfind(prefix, 0) != 0) {
    return {grpc::StatusCode::UNAUTHENTICATED, "authorization metadata must be 'Bearer TOKEN'"};
  }
  auto t = tokens_.find(value.substr(prefix.size()));
  if (t == tokens_.end()) return {grpc::StatusCode::UNAUTHENTICATED, "unknown token"};
  const Role have = t->second.role;
  const std::string m(method);
  const bool allowed = have == Role::kAdmin || have == needed ||
                       (needed == Role::kClient && m == "DatasetService.GetDataset" &&
                        have == Role::kWorker) ||
                       (needed == Role::kClient && have == Role::kReader && is_read_call(m));
  if (!allowed) {
    return {grpc::StatusCode::PERMISSION_DENIED, std::string("role '") + role_name(have) +
                                                     "' may not call " + method + "; it needs '" +
                                                     role_name(needed) + "' or 'admin'"};
  }
  return grpc::Status::OK;
}

std::string Auth::worker_token() const {
  for (const auto& [token, holder] : tokens_) {
    if (holder.role == Role::kWorker) return token;
  }
  for (const auto& [token, holder] : tokens_) {
    if (holder.role == Role::kAdmin) return token;
  }
  return "";
}

const Auth::Holder* Auth::holder(const grpc::ServerContext* ctx) const {
  if (open_) return nullptr;
  const auto& md = ctx->client_metadata();
  const auto it = md.find("authorization");
  if (it == md.end()) return nullptr;
  const std::string value(it->second.data(), it->second.size());
  const std::string prefix = "Bearer ";
  if (value.rfind(prefix, 0) != 0) return nullptr;
  const auto t = tokens_.find(value.substr(prefix.size()));
  return t == tokens_.end() ? nullptr : &t->second;
}

std::string Auth::identity(const grpc::ServerContext* ctx) const {
  const Holder* h = holder(ctx);
  return h ? h->name : "";
}

Caller Auth::caller(const grpc::ServerContext* ctx) const {
  if (open_) return {"", true};
  const Holder* h = holder(ctx);
  if (!h) return {"", false};  // check() has refused such a call already
  return {h->name, h->role == Role::kAdmin};
}

}  // namespace furrow::server
