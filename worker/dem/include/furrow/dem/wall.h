#pragma once
// Walls: rigid geometry that particles touch (planes, boxes, cylinders, the analytic disc,
// triangle meshes). A wall answers closest-point queries in its own body frame; the
// Simulation owns its pose and motion and turns the answers into contacts.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "furrow/dem/vec3.h"

namespace furrow::dem {

// One touching feature of a wall for one sphere, in the wall's BODY frame.
struct WallHit {
  Vec3 point;      // closest point on the surface
  Vec3 normal;     // unit, from the surface into the sphere centre
  double gap = 0;  // |centre - point| - radius (negative = overlap)
  // Which patch this is, stable while the sphere slides over one smooth region: contact history
  // is keyed by (particle, wall, patch). Meshes hand history across facets of one patch.
  std::uint32_t patch = 0;
};

struct Aabb {
  Vec3 lo, hi;
};

class Wall {
 public:
  virtual ~Wall() = default;
  // Append every feature within `range` of the sphere surface (gap < range) to `out`, with no
  // double counting at edges and corners (PHYSICS.md section 4). Body frame.
  virtual void query(const Vec3& centre, double radius, double range,
                     std::vector<WallHit>& out) const = 0;
  // Bounding box in the body frame.
  virtual Aabb body_bounds() const = 0;
  virtual std::string kind() const = 0;
};

// A closed, outward-oriented triangle mesh in the body frame (metres). make_mesh welds
// vertices (1e-9 m), checks that every edge has exactly two faces and that the signed volume
// is positive, and throws std::invalid_argument saying what is wrong otherwise.
struct Triangle {
  Vec3 a, b, c;
};
std::unique_ptr<Wall> make_mesh(std::vector<Triangle> triangles);

// Where a wall starts: body origin in the world and the body axes as world unit vectors
// (z = x cross y). x_world = origin + spin(t) * (R0 x_body).
struct WallPose {
  Vec3 origin;
  Vec3 axis_x{1, 0, 0};
  Vec3 axis_y{0, 1, 0};
};

// How a wall moves. Pose: x_world = origin + Q (x_body), Q from the accumulated spin angle about
// `spin_axis` through the origin (computed from the total angle, never compounded).
struct WallMotion {
  Vec3 velocity;            // m/s, of the origin
  Vec3 spin_axis{0, 0, 1};  // unit, world frame
  double spin_rate = 0;     // rad/s, right-hand rule about spin_axis (imposed)
  // Free spin about spin_axis: the spin is integrated from the soil torque about the axis
  // against a bearing friction torque (a ground-driven disc). spin_rate is the initial value.
  bool free_spin = false;
  double moment_of_inertia = 0;  // kg m^2 about spin_axis
  double bearing_torque = 0;     // N m, Coulomb-like: opposes spin, holds the wall at rest below it
};

// Force and moment that the particles exert ON the wall, for the last step.
struct WallLoad {
  Vec3 force;               // N
  Vec3 moment;              // N m about the requested reference point
  double axial_torque = 0;  // N m about the spin axis through the origin
  double spin_rate = 0;     // rad/s, current
  int contacts = 0;
};

// Factories for the analytic walls (body frame described with each).
// Infinite plane through the origin with unit normal `normal` (particles live on the + side).
std::unique_ptr<Wall> make_plane(const Vec3& normal);
// Open or closed box interior [lo, hi] (particles inside); `open_top` drops the +z face.
std::unique_ptr<Wall> make_box_interior(const Vec3& lo, const Vec3& hi, bool open_top);
// Solid rectangular block centred on the body origin with half extents along the body axes
// (particles outside): blades, plates, vane blades, hoe points. Orient it with WallPose.
std::unique_ptr<Wall> make_block(const Vec3& half_extents);
// Cylinder can interior, axis +z through the origin, radius, from z = 0 to height, with a
// bottom cap (particles inside).
std::unique_ptr<Wall> make_cylinder_interior(double radius, double height);
// Bevelled disc (PHYSICS.md section 4): cutting face in the plane z = 0, axis +z (into the back
// face), radius `face_radius` at z = 0, `back_radius` at z = thickness. Particles outside.
std::unique_ptr<Wall> make_disc(double face_radius, double back_radius, double thickness);
// The same disc's bevel alone, without its faces: the lateral surface of the truncated cone
// between z = 0 (radius face_radius) and z = thickness (back_radius), touched from either side.
// What PFC 5's "wall generate cone" makes when its caps are not asked for.
std::unique_ptr<Wall> make_cone_band(double face_radius, double back_radius, double thickness);

}  // namespace furrow::dem
