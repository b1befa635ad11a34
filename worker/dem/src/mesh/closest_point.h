#pragma once
// Closest point of a point on a triangle, classified by Voronoi region (Ericson, Real-Time
// Collision Detection, section 5.1.5). Internal to the mesh wall.
#include "furrow/dem/vec3.h"

namespace furrow::dem::mesh {

// Which feature of triangle (a, b, c) holds the closest point. Edge k joins corner k and corner
// (k + 1) % 3 (edge 0 = ab, edge 1 = bc, edge 2 = ca); vertex k is corner k.
enum class Feature { kFace, kEdge0, kEdge1, kEdge2, kVertex0, kVertex1, kVertex2 };

struct ClosestPoint {
  Vec3 point;
  Feature feature = Feature::kFace;
};

// Exact region test as in Ericson (boundaries go to the lower-dimensional feature).
ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

inline bool is_edge(Feature f) {
  return f == Feature::kEdge0 || f == Feature::kEdge1 || f == Feature::kEdge2;
}
inline int edge_index(Feature f) { return static_cast<int>(f) - static_cast<int>(Feature::kEdge0); }
inline int vertex_index(Feature f) {
  return static_cast<int>(f) - static_cast<int>(Feature::kVertex0);
}

}  // namespace furrow::dem::mesh
