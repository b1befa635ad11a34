#include "furrow/spec/spec_io.h"

#include <google/protobuf/util/json_util.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace furrow::spec {
namespace {

using nlohmann::json;

// A plain (unquoted) YAML scalar becomes a JSON bool, null or number where it looks like one;
// a quoted scalar stays a string.
json scalar(const YAML::Node& n) {
  const std::string& v = n.Scalar();
  if (n.Tag() != "!") {
    if (v == "true" || v == "True") return true;
    if (v == "false" || v == "False") return false;
    if (v == "~" || v == "null") return nullptr;
    if (!v.empty()) {
      char* end = nullptr;
      const long long i = std::strtoll(v.c_str(), &end, 10);
      if (*end == '\0') return i;
      const double d = std::strtod(v.c_str(), &end);
      if (*end == '\0') return d;
      // YAML spells non-finite numbers .nan / .inf; keep them so validation can name the field.
      if (v == ".nan" || v == ".NaN" || v == "nan" || v == "NaN") return "NaN";
      if (v == ".inf" || v == "inf") return "Infinity";
      if (v == "-.inf" || v == "-inf") return "-Infinity";
    }
  }
  return v;
}

json to_json_node(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      json o = json::object();
      for (const auto& kv : n) o[kv.first.as<std::string>()] = to_json_node(kv.second);
      return o;
    }
    case YAML::NodeType::Sequence: {
      json a = json::array();
      for (const auto& e : n) a.push_back(to_json_node(e));
      return a;
    }
    case YAML::NodeType::Scalar:
      return scalar(n);
    default:
      return nullptr;
  }
}

// Short enum spellings: "sweep" -> "STUDY_KIND_SWEEP" for the fields that hold enums.
void normalise_enums(json& j) {
  static const std::map<std::string, std::string> kPrefix = {{"kind", "STUDY_KIND_"},
                                                             {"fidelity", "FIDELITY_"},
                                                             {"screen_fidelity", "FIDELITY_"},
                                                             {"confirm_fidelity", "FIDELITY_"},
                                                             {"effect", "EFFECT_"},
                                                             {"candidates", "EFFECT_"}};
  auto fix = [](json& v, const std::string& prefix) {
    if (!v.is_string()) return;
    std::string s = v.get<std::string>();
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
    if (s.rfind(prefix, 0) != 0) s = prefix + s;
    v = s;
  };
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      auto p = kPrefix.find(it.key());
      if (p != kPrefix.end()) {
        if (it->is_array()) {
          for (auto& e : *it) fix(e, p->second);
        } else {
          fix(*it, p->second);
        }
      } else {
        normalise_enums(*it);
      }
    }
  } else if (j.is_array()) {
    for (auto& e : j) normalise_enums(e);
  }
}

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) |
                       (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (i < in.size()) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// mesh: {stl_file: part.stl} -> mesh: {stl: <base64 of the file>}
void inline_stl_files(json& j, const std::filesystem::path& dir) {
  if (j.is_object()) {
    if (j.contains("stl_file")) {
      const std::filesystem::path p = dir / j["stl_file"].get<std::string>();
      std::ifstream in(p, std::ios::binary);
      if (!in) throw std::invalid_argument("stl_file: cannot read " + p.string());
      std::ostringstream s;
      s << in.rdbuf();
      j["stl"] = base64(s.str());
      j.erase("stl_file");
    }
    for (auto& [k, v] : j.items()) inline_stl_files(v, dir);
  } else if (j.is_array()) {
    for (auto& e : j) inline_stl_files(e, dir);
  }
}

json parse_tree(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && text[first] == '{') {
    try {
      return json::parse(text);
    } catch (const json::exception& e) {
      throw std::invalid_argument(std::string("malformed JSON: ") + e.what());
    }
  }
  try {
    return to_json_node(YAML::Load(std::string(text)));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("malformed YAML: ") + e.what());
  }
}

template <class M>
M from_tree(json tree) {
  if (!tree.is_object()) throw std::invalid_argument("the file must hold a mapping of fields");
  normalise_enums(tree);
  M message;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;  // a typo must not be silently dropped
  const auto status = google::protobuf::util::JsonStringToMessage(tree.dump(), &message, options);
  if (!status.ok()) {
    throw std::invalid_argument("invalid field: " + std::string(status.message()));
  }
  return message;
}

}  // namespace

furrow::v1::StudySpec parse_study(std::string_view text) {
  return from_tree<furrow::v1::StudySpec>(parse_tree(text));
}

furrow::v1::StudySpec parse_study_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  json tree = parse_tree(s.str());
  inline_stl_files(tree, std::filesystem::path(path).parent_path());
  return from_tree<furrow::v1::StudySpec>(std::move(tree));
}

std::string to_json(const google::protobuf::Message& message, bool pretty, bool with_defaults) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = pretty;
  options.always_print_primitive_fields = with_defaults;
  options.preserve_proto_field_names = true;
  std::string out;
  (void)google::protobuf::util::MessageToJsonString(message, &out, options);
  return out;
}

}  // namespace furrow::spec
