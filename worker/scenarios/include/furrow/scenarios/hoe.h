#pragma once
// Parametric hoe opener: a point (chisel) with rake, width and height, optional wings (width,
// sweep, tilt) in the plane of the point's bottom, and a boot above the point; as one closed,
// outward-oriented triangle mesh (union of convex parts, each closed; make_mesh accepts a
// triangle soup of several closed shells). Body frame: x lateral, y travel (forward), z up;
// origin at the bottom front edge (tip) of the point, centre of its width.
#include <string>
#include <vector>

#include "furrow/dem/wall.h"
#include "furrow/scenarios/scenario.h"

namespace furrow::scenarios {

struct OpenerGeometry {
  std::vector<dem::Triangle> triangles;  // metres, body frame
  std::vector<std::string> assumptions;  // choices where geometry.md is silent
  double point_height_m = 0;
  double working_width_m = 0;
};

// The study's four openers: "single_shoot_spread", "double_shoot_side_band",
// "double_shoot_paired_row", "triple_shoot". Throws std::invalid_argument listing the names.
HoeTool hoe_preset(const std::string& name);
std::vector<std::string> hoe_preset_names();

OpenerGeometry build_opener(const HoeTool& hoe);

// Mesh checks used by tests and by STL import: every edge shared by exactly two triangles of
// the same shell with opposite orientation, and positive signed volume per shell.
struct MeshCheck {
  bool closed = false;
  bool outward = false;
  double volume_m3 = 0;
  std::size_t open_edges = 0;
};
MeshCheck check_closed_outward(const std::vector<dem::Triangle>& triangles);

// ASCII STL (units: metres times 1/unit_m, e.g. unit_m = 0.001 writes millimetres).
std::string to_stl(const std::vector<dem::Triangle>& triangles, const std::string& name,
                   double unit_m = 0.001);

}  // namespace furrow::scenarios
