#pragma once
// A travelling tool's start and its travel through the bin, from the spec alone (no bed, no
// engine): run_travel sets the tool up from it, and the run spec's validation calls it at submit
// so that a tool that does not fit its bin is refused before a bed is made (docs/service.md,
// "Checked at submit"). One home for the fit's rules and their messages.
#include <stdexcept>
#include <string>
#include <vector>

#include "furrow/dem/wall.h"
#include "furrow/scenarios/scenario.h"
#include "furrow/scenarios/tools.h"

namespace furrow::scenarios {

// The tool at depth on the furrow line (y = 0), before the travel's start shift.
struct PlacedTool {
  Placement place;
  std::vector<dem::Triangle> triangles;  // body frame: blade, hoe, mesh; empty for the disc
  std::vector<std::string> assumptions;  // the hoe's choices where geometry.md is silent
};

// Throws std::invalid_argument naming the field for a tool that cannot be placed (the depth
// outside the bed or the disc's radius, a hoe dimension out of range, a malformed STL). The vane
// is not a travelling tool: std::logic_error. `parsed_mesh`, when given, is spec.tool.mesh's STL
// already parsed (a study's runs share one mesh: the validation parses it once, not per point).
PlacedTool place_tool(const ScenarioSpec& spec,
                      const std::vector<dem::Triangle>* parsed_mesh = nullptr);

// The travel of the tool's reference point (its lowest point) along y and the steady window in
// which the forces are averaged (docs/scenarios.md, "Steady window").
struct TravelPlan {
  double y_start_m = 0;  // engaged front one particle diameter before the start wall
  double y_end_m = 0;    // engaged front one particle diameter before the far wall
  double window_start_m = 0, window_end_m = 0;
};

// The tool does not fit its bin; `bin_field` is the bin dimension to change ("bin_width_m" or
// "bin_length_m", a Bed member and the run spec's soil field of the same name).
class ToolDoesNotFit : public std::invalid_argument {
 public:
  ToolDoesNotFit(std::string bin_field, const std::string& message)
      : std::invalid_argument(message), bin_field_(std::move(bin_field)) {}
  const std::string& bin_field() const { return bin_field_; }

 private:
  std::string bin_field_;
};

// Shifts `place` to its start and plans the travel through `bed`; throws ToolDoesNotFit when the
// engaged part reaches the side walls or the bin is too short for a steady window.
TravelPlan plan_travel(const Bed& bed, Placement& place);

}  // namespace furrow::scenarios
