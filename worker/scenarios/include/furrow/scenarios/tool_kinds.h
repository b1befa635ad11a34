#pragma once
// The tool kinds by their contract names ("disc", "hoe", "blade", "vane", "mesh"): the RunSpec's
// Tool oneof fields, the runs' tool_kind column the scheduler matches, and the capabilities a
// worker announces. One home for the list: validation and its messages, the lease's check and a
// worker's default capabilities read it here.
#include <string>
#include <vector>

#include "furrow/scenarios/scenario.h"

namespace furrow::scenarios {

std::string tool_kind_name(ToolKind kind);
std::vector<std::string> tool_kind_names();  // in ToolKind order
std::string tool_kind_names_text();          // "disc, hoe, blade, vane, mesh"

}  // namespace furrow::scenarios
