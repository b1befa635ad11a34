#include "sql_states.h"

#include <cctype>
#include <stdexcept>

#include "furrow/v1/study_service.pb.h"

namespace furrow::server {
namespace {

bool identifier_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

int state_number(const std::string& name) {
  const google::protobuf::EnumValueDescriptor* v =
      name.rfind("RUN_STATE_", 0) == 0 ? furrow::v1::RunState_descriptor()->FindValueByName(name)
                                       : furrow::v1::StudyState_descriptor()->FindValueByName(name);
  if (!v) throw std::logic_error("SQL names an unknown state " + name);
  return v->number();
}

}  // namespace

std::string with_state_numbers(std::string_view sql) {
  std::string out;
  out.reserve(sql.size());
  for (std::size_t i = 0; i < sql.size();) {
    const bool starts = (i == 0 || !identifier_char(sql[i - 1])) &&
                        (sql.substr(i, 10) == "RUN_STATE_" || sql.substr(i, 12) == "STUDY_STATE_");
    if (!starts) {
      out += sql[i++];
      continue;
    }
    std::size_t j = i;
    while (j < sql.size() && identifier_char(sql[j])) ++j;
    out += std::to_string(state_number(std::string(sql.substr(i, j - i))));
    i = j;
  }
  return out;
}

}  // namespace furrow::server
