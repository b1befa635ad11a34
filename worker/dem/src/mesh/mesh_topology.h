#pragma once
// Welded, validated topology of a closed triangle mesh: vertex/edge/facet adjacency, edge and
// vertex convexity (which features may carry a contact) and contact patches (which contacts
// share shear history). Internal to the mesh wall; built once, read-only afterwards.
#include <array>
#include <cstdint>
#include <vector>

#include "furrow/dem/mesh_io.h"
#include "furrow/dem/vec3.h"
#include "furrow/dem/wall.h"

namespace furrow::dem::mesh {

struct Edge {
  std::uint32_t v0 = 0, v1 = 0;          // welded vertex ids, v0 < v1
  std::array<std::uint32_t, 2> faces{};  // the two facets sharing the edge
  bool active = true;                    // false: concave beyond the flatness tolerance
  Vec3 pseudo_normal;                    // normalised sum of the two facet normals
  std::uint32_t patch = 0;
};

struct Topology {
  std::vector<Vec3> positions;                           // welded vertices, m
  std::vector<std::array<std::uint32_t, 3>> faces;       // vertex ids, counter-clockwise seen
                                                         // from the particle side
  std::vector<std::array<std::uint32_t, 3>> face_edges;  // edge k joins corner k and k+1
  std::vector<Vec3> normals;                             // unit, towards the particle side
  std::vector<std::uint32_t> face_patch;
  std::vector<Edge> edges;
  // Vertex adjacency as CSR: facets and edges incident to each vertex.
  std::vector<std::uint32_t> vertex_face_start, vertex_faces;
  std::vector<std::uint32_t> vertex_edge_start, vertex_edges;
  std::vector<bool> vertex_active;         // false when every incident edge is concave
  std::vector<Vec3> vertex_pseudo_normal;  // angle-weighted (Baerentzen and Aanaes 2005)
  std::vector<std::uint32_t> vertex_patch;
  std::uint32_t region_count = 0;  // smooth regions: patch ids [0, region_count)
  double signed_volume_m3 = 0;     // > 0 for a solid, < 0 for a container
  std::size_t dropped_degenerate = 0;
  double length_tolerance_m = 0;  // 1e-9 of the bounding-box diagonal
  Aabb bounds;

  // Ids that name one feature uniquely, used when two contacts of one query share a patch.
  std::uint32_t face_feature_id(std::uint32_t f) const { return region_count + f; }
  std::uint32_t edge_feature_id(std::uint32_t e) const {
    return region_count + static_cast<std::uint32_t>(faces.size()) + e;
  }
  std::uint32_t vertex_feature_id(std::uint32_t v) const {
    return region_count + static_cast<std::uint32_t>(faces.size() + edges.size()) + v;
  }
};

// Welds, validates (closed, manifold, consistently oriented, signed volume of the right sign)
// and classifies. Throws std::invalid_argument naming the defect.
Topology build_topology(const std::vector<Triangle>& triangles, const MeshOptions& options);

}  // namespace furrow::dem::mesh
