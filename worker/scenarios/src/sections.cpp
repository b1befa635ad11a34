// Particle sections and the tool's outline in them (sections.h; rules in docs/measurements.md).
#include "furrow/scenarios/sections.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace furrow::scenarios {
namespace {

using dem::Vec3;

double normal_coord(const Vec3& p, int axis) { return axis == 0 ? p.x : p.y; }
double plane_coord(const Vec3& p, int axis) { return axis == 0 ? p.y : p.x; }

}  // namespace

ParticleSection particle_section(const Snapshot& state, const std::vector<bool>& moved,
                                 int plane_axis, double plane_m, double half_thickness_m) {
  if (plane_axis != 0 && plane_axis != 1)
    throw std::invalid_argument("particle_section: plane_axis must be 0 (x) or 1 (y)");
  if (!(half_thickness_m > 0 && std::isfinite(half_thickness_m)))
    throw std::invalid_argument("particle_section: half_thickness_m must be > 0 m");
  if (state.positions.size() != moved.size() || state.radii.size() != moved.size())
    throw std::invalid_argument("particle_section: state and moved must have the same length");
  ParticleSection s;
  s.plane_axis = plane_axis;
  s.plane_m = plane_m;
  s.half_thickness_m = half_thickness_m;
  for (std::size_t i = 0; i < moved.size(); ++i) {
    const Vec3& q = state.positions[i];
    if (std::abs(normal_coord(q, plane_axis) - plane_m) > half_thickness_m) continue;
    s.u_m.push_back(static_cast<float>(plane_coord(q, plane_axis)));
    s.z_m.push_back(static_cast<float>(q.z));
    s.r_m.push_back(static_cast<float>(state.radii[i]));
    s.disturbed.push_back(moved[i] ? 1 : 0);
  }
  return s;
}

void add_tool_outline(ParticleSection& section, const std::vector<dem::Triangle>& world_triangles) {
  const int axis = section.plane_axis;
  for (const dem::Triangle& t : world_triangles) {
    const Vec3 v[3] = {t.a, t.b, t.c};
    double d[3];
    for (int k = 0; k < 3; ++k) d[k] = normal_coord(v[k], axis) - section.plane_m;
    // Crossing points on the edges whose ends lie strictly on opposite sides; a vertex exactly
    // on the plane counts on the positive side, so a triangle through the plane gives 2 points.
    float pts[4];
    int n = 0;
    for (int k = 0; k < 3 && n < 4; ++k) {
      const int j = (k + 1) % 3;
      const bool ik = d[k] >= 0, ij = d[j] >= 0;
      if (ik == ij) continue;
      const double f = d[k] / (d[k] - d[j]);
      const Vec3 p = v[k] + (v[j] - v[k]) * f;
      pts[n++] = static_cast<float>(plane_coord(p, axis));
      pts[n++] = static_cast<float>(p.z);
    }
    if (n == 4) section.tool_segments_m.insert(section.tool_segments_m.end(), pts, pts + 4);
  }
}

std::vector<dem::Triangle> disc_outline_triangles(double face_radius_m, double back_radius_m,
                                                  double thickness_m, int segments) {
  if (!(face_radius_m > 0 && back_radius_m > 0 && thickness_m > 0 && segments >= 3))
    throw std::invalid_argument("disc_outline_triangles: radii and thickness must be > 0 m");
  std::vector<dem::Triangle> tris;
  const Vec3 face_c{0, 0, 0}, back_c{0, 0, thickness_m};
  auto rim = [&](double r, double z, int k) {
    const double a = 2 * std::numbers::pi * k / segments;
    return Vec3{r * std::cos(a), r * std::sin(a), z};
  };
  for (int k = 0; k < segments; ++k) {
    const Vec3 f0 = rim(face_radius_m, 0, k), f1 = rim(face_radius_m, 0, k + 1);
    const Vec3 b0 = rim(back_radius_m, thickness_m, k), b1 = rim(back_radius_m, thickness_m, k + 1);
    tris.push_back({face_c, f1, f0});  // cutting face, outward normal -z
    tris.push_back({back_c, b0, b1});  // back face, outward +z
    tris.push_back({f0, f1, b1});      // bevel band
    tris.push_back({f0, b1, b0});
  }
  return tris;
}

}  // namespace furrow::scenarios
