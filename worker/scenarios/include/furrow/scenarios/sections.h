#pragma once
// Particle sections (struct ParticleSection in scenario.h): the particles of a thin slab of the
// bin with their disturbed flag, and the tool's outline in the slab's mid-plane. The rules are
// in docs/measurements.md ("Pictures"). Frame as in bed.h: x lateral, y travel, z up.
#include <vector>

#include "furrow/dem/wall.h"
#include "furrow/scenarios/measure.h"
#include "furrow/scenarios/scenario.h"

namespace furrow::scenarios {

// Particles of `state` whose CENTRE lies within half_thickness_m of the plane (plane_axis 0:
// x = plane_m; 1: y = plane_m), in stable-id order; `moved[i]` is particle i's disturbed flag.
// Throws std::invalid_argument naming the bad argument (axis not 0 or 1, thickness <= 0,
// sizes that differ).
ParticleSection particle_section(const Snapshot& state, const std::vector<bool>& moved,
                                 int plane_axis, double plane_m, double half_thickness_m);

// Appends to section.tool_segments_m the segments where the plane cuts each world-frame
// triangle (triangles that only touch the plane at a vertex or lie in it add nothing).
void add_tool_outline(ParticleSection& section, const std::vector<dem::Triangle>& world_triangles);

// A closed triangle approximation of the bevelled disc of dem::make_disc (same body frame:
// cutting face in z = 0, axis +z), `segments` around the rim, for drawing only: the engine's
// disc is exact.
std::vector<dem::Triangle> disc_outline_triangles(double face_radius_m, double back_radius_m,
                                                  double thickness_m, int segments = 72);

}  // namespace furrow::scenarios
