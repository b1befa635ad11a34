#pragma once
// Tool geometry and placement (docs/scenarios.md has the pictures). Frame of the bed: x lateral
// (bin centre line x = 0, throw side of the disc = +x), y travel, z up, surface at z_s.
#include <vector>

#include "furrow/dem/wall.h"
#include "furrow/scenarios/scenario.h"

namespace furrow::scenarios {

// A tool's geometry in the world at its start position, with its engaged extents.
struct Placement {
  dem::WallPose pose;      // start pose (body frame of the wall factory)
  dem::Vec3 spin_axis;     // world unit vector (disc: -n_face)
  dem::Vec3 furrow_point;  // lowest point of the tool at the start (furrow centre line x)
  // Extents along travel of the soil-engaging part (below z_s + one particle diameter),
  // relative to furrow_point.y: from -behind_m to +ahead_m.
  double behind_m = 0, ahead_m = 0;
  double x_lo_m = 0, x_hi_m = 0;  // lateral extent of the engaged part (world x)
};

// Outward unit normal of the disc's flat cutting face (the working face that meets the soil
// being thrown): n = (cos g cos t, sin g cos t, -sin t). Positive gang turns the face forward
// towards +x; positive tilt makes the face look down (top of the disc leaning to +x).
dem::Vec3 disc_face_normal(double gang_deg, double tilt_deg);

// The disc at depth below z_s, its lowest rim point at (x_furrow, y_furrow). Pose: body z =
// -n (from the cutting face into the back face), body x = forward diameter d.
Placement place_disc(const DiscTool& disc, const OperatingPoint& op, double surface_z,
                     double x_furrow, double y_furrow, double particle_diameter);

// Flat blade (oriented block): width along x, rake alpha from horizontal (front face facing
// forward and up), bottom front edge at depth; length up the blade to 2 x depth + 50 mm above.
// Returns the block half extents through `half_extents`.
Placement place_blade(const BladeTool& blade, const OperatingPoint& op, double surface_z,
                      double x_furrow, double y_front, double particle_diameter,
                      dem::Vec3& half_extents);

}  // namespace furrow::scenarios
