#pragma once
// A dashboard page as one file that opens offline (`furrow report`, `furrow export`): the page's
// own HTML (dashboard/public) with every script and stylesheet it loads inlined, and the server's
// answers embedded as window.FURROW_EMBED.answers, keyed by the path the live page would fetch
// (dashboard/public/js/common.js, `api`). The page then draws with the dashboard's own code:
// one plotting for the dashboard, the report and the export (docs/dashboards.md).
#include <google/protobuf/message.h>

#include <nlohmann/json.hpp>
#include <string>

namespace furrow::client {

// A message as the pages read it (contract.js): protobuf's JSON with the proto's field names and
// every default field.
nlohmann::json message_json(const google::protobuf::Message& message);

// Every message and enum of the furrow.v1 package, the `/api/contract` answer (contract.js,
// `schemaOf`): { messages: { Name: [{ name, type, message, repeated }] }, enums: { Name: [...] } }.
nlohmann::json contract_tables();

// What a standalone file carries besides the answers: who made it, from which server, and the
// page's URL parameters (`id`, `study`).
struct Embed {
  std::string made_by, server;
  nlohmann::json params = nlohmann::json::object();
  nlohmann::json answers = nlohmann::json::object();
};

// `page` is a page's file name ("study.html", "run.html"). Throws std::invalid_argument when the
// page or one of its assets is not embedded in the CLI.
std::string standalone_page(const std::string& page, const std::string& title, const Embed& embed);

}  // namespace furrow::client
