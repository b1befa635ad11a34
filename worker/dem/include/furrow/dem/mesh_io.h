#pragma once
// Triangle meshes: STL files (binary and ASCII) and mesh walls with options.
//
// Orientation: a facet's normal (right-hand rule on a, b, c) always points to the side where the
// particles are. A solid tool (blade, disc, hoe) is a closed mesh with outward normals (positive
// signed volume). A container (bin, box, can) is the inside of a solid: a closed mesh whose normals
// point INTO the cavity (negative signed volume); build it with MeshOptions::container = true.
// Facets are one-sided: a sphere whose centre is behind the surface (inside the solid) gets no
// contact from it.
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "furrow/dem/wall.h"

namespace furrow::dem {

struct MeshOptions {
  // false: a solid, normals outward, signed volume > 0 required.
  // true: a container, normals into the cavity, signed volume < 0 required.
  bool container = false;
  double weld_tolerance_m = 1e-9;  // vertices closer than this are one vertex
  // Facets joined across an edge whose normals differ by less than this angle form one smooth
  // region: one contact patch, so shear history hands over as a sphere slides across facets.
  double smooth_angle_deg = 10.0;
};

// make_mesh(triangles) of wall.h is make_mesh(triangles, MeshOptions{}).
std::unique_ptr<Wall> make_mesh(std::vector<Triangle> triangles, const MeshOptions& options);

// STL. The unit is explicit: metres per file unit (0.001 for a file in millimetres); no
// guessing. Binary or ASCII is detected from the content (a binary file's size is exactly
// 84 + 50 n for its triangle count n). Stored facet normals are ignored: orientation comes from
// the vertex order. Throws std::runtime_error (cannot open) or std::invalid_argument (malformed:
// truncated, count mismatch, zero triangles, non-finite coordinates), naming the file.
std::vector<Triangle> read_stl(const std::string& path, double metres_per_unit);
std::vector<Triangle> parse_stl(const std::string& bytes, double metres_per_unit,
                                const std::string& name = "<memory>");

enum class StlFormat { kBinary, kAscii };
// Writes triangles given in metres as file units of `metres_per_unit` (1 = metres).
void write_stl(const std::string& path, const std::vector<Triangle>& triangles, StlFormat format,
               double metres_per_unit = 1.0, const std::string& solid_name = "furrow");
std::string format_stl(const std::vector<Triangle>& triangles, StlFormat format,
                       double metres_per_unit = 1.0, const std::string& solid_name = "furrow");

// The 12 triangles of the axis-aligned box [lo, hi]: outward normals (a solid block) or, with
// `inward`, normals into the box (a closed container).
std::vector<Triangle> box_triangles(const Vec3& lo, const Vec3& hi, bool inward);

}  // namespace furrow::dem
