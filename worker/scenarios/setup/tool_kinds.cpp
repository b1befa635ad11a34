// The tool kinds' contract names (furrow/scenarios/tool_kinds.h).
#include "furrow/scenarios/tool_kinds.h"

namespace furrow::scenarios {

std::string tool_kind_name(ToolKind kind) {
  switch (kind) {
    case ToolKind::kDisc:
      return "disc";
    case ToolKind::kHoe:
      return "hoe";
    case ToolKind::kBlade:
      return "blade";
    case ToolKind::kVane:
      return "vane";
    case ToolKind::kMesh:
      return "mesh";
  }
  return "";
}

std::vector<std::string> tool_kind_names() {
  std::vector<std::string> names;
  for (ToolKind k : {ToolKind::kDisc, ToolKind::kHoe, ToolKind::kBlade, ToolKind::kVane,
                     ToolKind::kMesh})
    names.push_back(tool_kind_name(k));
  return names;
}

std::string tool_kind_names_text() {
  std::string text;
  for (const std::string& n : tool_kind_names()) text += (text.empty() ? "" : ", ") + n;
  return text;
}

}  // namespace furrow::scenarios
