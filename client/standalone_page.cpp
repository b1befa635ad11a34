#include "standalone_page.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>

#include <chrono>
#include <set>
#include <stdexcept>

#include "dashboard_assets.h"
#include "furrow/spec/spec_io.h"
#include "furrow/v1/dataset_service.pb.h"
#include "furrow/v1/study_service.pb.h"

namespace furrow::client {

namespace pb = google::protobuf;
using nlohmann::json;

namespace {

constexpr std::string_view kPackage = "furrow.v1.";

// A name within the package, as proto-loader keys its definitions ("RunSummary", "Outer.Inner").
std::string package_name(const std::string& full) {
  return full.compare(0, kPackage.size(), kPackage) == 0 ? full.substr(kPackage.size()) : full;
}

void add_enum(const pb::EnumDescriptor* e, json& enums) {
  json values = json::array();
  for (int i = 0; i < e->value_count(); ++i) values.push_back(e->value(i)->name());
  enums[package_name(e->full_name())] = values;
}

void add_message(const pb::Descriptor* d, json& messages, json& enums) {
  json fields = json::array();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    fields.push_back(
        {{"name", f->name()},
         {"type", pb::FieldDescriptorProto::Type_Name(
                      static_cast<pb::FieldDescriptorProto::Type>(f->type()))},
         {"message", f->message_type() != nullptr ? f->message_type()->name() : ""},
         {"repeated", f->is_repeated()}});
  }
  messages[package_name(d->full_name())] = fields;
  for (int i = 0; i < d->nested_type_count(); ++i) add_message(d->nested_type(i), messages, enums);
  for (int i = 0; i < d->enum_type_count(); ++i) add_enum(d->enum_type(i), enums);
}

// The file and the package's files it imports.
void collect(const pb::FileDescriptor* f, std::set<const pb::FileDescriptor*>& files) {
  if (f->package() + "." != kPackage || !files.insert(f).second) return;
  for (int i = 0; i < f->dependency_count(); ++i) collect(f->dependency(i), files);
}

// A script inside <script>: no "</script" in it may close the element early ("<\/script" is the
// same string or regex to JavaScript).
std::string script_safe(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 7 < text.size() && text[i + 1] == '/' &&
        (text.substr(i + 2, 6) == "script" || text.substr(i + 2, 6) == "SCRIPT"))
      out += '\\';
  }
  return out;
}

// JSON inside <script>: no "<" at all ("\u003c" in its strings), so nothing can close or confuse
// the element.
std::string json_script_safe(const json& value) {
  std::string out;
  for (char c : value.dump()) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

// Replaces each `open PATH close` of the page by `before ASSET after`.
std::string inline_assets(const std::string& html, const std::string& open,
                          const std::string& close, const std::string& before,
                          const std::string& after, bool script) {
  std::string out;
  std::size_t at = 0;
  for (std::size_t start; (start = html.find(open, at)) != std::string::npos;) {
    const std::size_t path_at = start + open.size();
    const std::size_t end = html.find(close, path_at);
    if (end == std::string::npos) throw std::invalid_argument("page: unterminated " + open);
    const std::string_view asset = dashboard_asset(html.substr(path_at, end - path_at));
    out += html.substr(at, start - at);
    out += before;
    out += script ? script_safe(asset) : std::string(asset);
    out += after;
    at = end + close.size();
  }
  return out + html.substr(at);
}

std::string html_escape(const std::string& t) {
  std::string out;
  for (char c : t) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

json message_json(const pb::Message& message) {
  return json::parse(furrow::spec::to_json(message, false, true));
}

json contract_tables() {
  std::set<const pb::FileDescriptor*> files;
  collect(furrow::v1::GetResultsResponse::descriptor()->file(), files);  // study_service.proto
  collect(furrow::v1::Dataset::descriptor()->file(), files);  // dataset_service.proto
  json messages = json::object(), enums = json::object();
  for (const pb::FileDescriptor* f : files) {
    for (int i = 0; i < f->message_type_count(); ++i) add_message(f->message_type(i), messages, enums);
    for (int i = 0; i < f->enum_type_count(); ++i) add_enum(f->enum_type(i), enums);
  }
  return {{"messages", messages}, {"enums", enums}};
}

std::string standalone_page(const std::string& page, const std::string& title, const Embed& embed) {
  std::string html(dashboard_asset(page));
  html = inline_assets(html, "<link rel=\"stylesheet\" href=\"", "\">", "<style>", "</style>", false);
  html = inline_assets(html, "<script src=\"", "\"></script>", "<script>", "</script>", true);
  const auto t0 = html.find("<title>"), t1 = html.find("</title>");
  if (t0 != std::string::npos && t1 != std::string::npos)
    html.replace(t0 + 7, t1 - t0 - 7, html_escape(title));
  const auto now_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
  const json e = {{"made_by", embed.made_by},
                  {"server", embed.server},
                  {"made_unix_ms", now_ms},
                  {"params", embed.params},
                  {"answers", embed.answers}};
  const std::string script = "<script>window.FURROW_EMBED = " + json_script_safe(e) + ";</script>\n";
  const auto head_end = html.find("</head>");
  if (head_end == std::string::npos) throw std::invalid_argument(page + ": no </head>");
  html.insert(head_end, script);
  return html;
}

}  // namespace furrow::client
