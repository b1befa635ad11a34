// The triangle-mesh wall: closest features per facet, then the no-double-counting rules of
// PHYSICS.md section 4, then patch ids for contact history.
//
// Rules, applied to the candidate features (one per facet within range of the sphere):
//  0. A facet whose closest point is on its boundary but where the centre's foot on the facet
//     plane coincides with that point (to 1e-9 of the mesh size) is a FACE contact: a sphere
//     exactly over a shared edge or vertex of a flat region sees faces, not edges.
//  1. Face contacts are kept.
//  2. An edge contact is kept only if the edge is active (not concave) and neither facet sharing
//     the edge has a face contact. Flat edges count as active: with rule 0 the adjacent-face test
//     already removes them wherever a face contact exists, and dropping almost-flat convex edges
//     outright would leave a thin strip where a sphere gets no contact at all.
//  3. A vertex contact is kept only if the vertex is active (some incident edge not concave),
//     no incident facet has a face contact and no incident edge kept an edge contact.
//  4. Contacts whose points differ by less than 1e-8 of the mesh size are merged (first kept).
// One-sided: a feature is skipped when the centre is behind it, judged with the angle-weighted
// pseudo-normal (Baerentzen and Aanaes 2005), which decides inside/outside correctly at edges
// and vertices too.
//
// Patches: facets joined across edges with normals within MeshOptions::smooth_angle_deg form a
// smooth region; a face, edge or vertex inside one region carries the region id, so history
// hands over between facets of one region (a flat face, a finely tessellated curved rim). A
// feature between regions (a sharp edge or corner) has its own id. If two kept contacts of one
// query would share an id (a sphere in a shallow concave crease), the later ones take their
// feature's own id, so that every contact of one query has a distinct patch.
#include <algorithm>
#include <memory>
#include <stdexcept>

#include "closest_point.h"
#include "facet_grid.h"
#include "furrow/dem/mesh_io.h"
#include "mesh_topology.h"

namespace furrow::dem {
namespace {

using mesh::Feature;

enum class Kind { kFace, kEdge, kVertex };

struct Candidate {
  Kind kind;
  std::uint32_t id;     // facet, edge or vertex id
  std::uint32_t facet;  // the facet that produced it
  WallHit hit;
};

class MeshWall final : public Wall {
 public:
  MeshWall(std::vector<Triangle> triangles, const MeshOptions& options)
      : topo_(mesh::build_topology(triangles, options)),
        grid_(topo_),
        container_(options.container) {}

  void query(const Vec3& centre, double radius, double range,
             std::vector<WallHit>& out) const override {
    const double reach = radius + std::max(range, 0.0);
    const Vec3 r{reach, reach, reach};
    thread_local std::vector<std::uint32_t> facets;
    thread_local std::vector<Candidate> cand;
    grid_.candidates(centre - r, centre + r, facets);
    cand.clear();
    const double tol = topo_.length_tolerance_m;
    for (std::uint32_t f : facets) {
      const auto& fv = topo_.faces[f];
      const Vec3& a = topo_.positions[fv[0]];
      const Vec3& n = topo_.normals[f];
      const double height = dot(centre - a, n);     // signed distance to the facet plane
      if (height < 0 || height >= reach) continue;  // behind the facet or out of range
      const mesh::ClosestPoint cp = mesh::closest_point_on_triangle(
          centre, a, topo_.positions[fv[1]], topo_.positions[fv[2]]);
      const Vec3 d = centre - cp.point;
      const double dist = norm(d);
      if (dist - radius >= range) continue;
      Candidate c{Kind::kFace, f, f, {}};
      if (cp.feature == Feature::kFace || norm(d - n * height) <= tol) {  // rules 0 and 1
        c.hit = {centre - n * height, n, height - radius, topo_.face_patch[f]};
      } else {
        if (!(dist > 0)) continue;  // centre on the boundary: the face of a neighbour holds it
        const Vec3 normal = d / dist;
        if (mesh::is_edge(cp.feature)) {
          c.kind = Kind::kEdge;
          c.id = topo_.face_edges[f][mesh::edge_index(cp.feature)];
          const mesh::Edge& e = topo_.edges[c.id];
          if (!e.active || dot(normal, e.pseudo_normal) <= 0) continue;
          c.hit = {cp.point, normal, dist - radius, e.patch};
        } else {
          c.kind = Kind::kVertex;
          c.id = fv[mesh::vertex_index(cp.feature)];
          if (!topo_.vertex_active[c.id] || dot(normal, topo_.vertex_pseudo_normal[c.id]) <= 0)
            continue;
          c.hit = {cp.point, normal, dist - radius, topo_.vertex_patch[c.id]};
        }
      }
      cand.push_back(c);
    }
    if (cand.empty()) return;

    auto has_face = [&](std::uint32_t f) {
      for (const Candidate& c : cand)
        if (c.kind == Kind::kFace && c.facet == f) return true;
      return false;
    };
    // Rule 2: edges (once each).
    thread_local std::vector<std::uint32_t> kept_edges;
    kept_edges.clear();
    std::vector<bool> keep(cand.size(), false);
    for (std::size_t i = 0; i < cand.size(); ++i) {
      const Candidate& c = cand[i];
      if (c.kind == Kind::kFace) {
        keep[i] = true;
      } else if (c.kind == Kind::kEdge) {
        const mesh::Edge& e = topo_.edges[c.id];
        if (std::find(kept_edges.begin(), kept_edges.end(), c.id) != kept_edges.end()) continue;
        if (has_face(e.faces[0]) || has_face(e.faces[1])) continue;
        kept_edges.push_back(c.id);
        keep[i] = true;
      }
    }
    // Rule 3: vertices (once each).
    thread_local std::vector<std::uint32_t> kept_vertices;
    kept_vertices.clear();
    for (std::size_t i = 0; i < cand.size(); ++i) {
      const Candidate& c = cand[i];
      if (c.kind != Kind::kVertex) continue;
      if (std::find(kept_vertices.begin(), kept_vertices.end(), c.id) != kept_vertices.end())
        continue;
      bool covered = false;
      for (std::uint32_t k = topo_.vertex_face_start[c.id];
           k < topo_.vertex_face_start[c.id + 1] && !covered; ++k)
        covered = has_face(topo_.vertex_faces[k]);
      for (std::uint32_t k = topo_.vertex_edge_start[c.id];
           k < topo_.vertex_edge_start[c.id + 1] && !covered; ++k)
        covered = std::find(kept_edges.begin(), kept_edges.end(), topo_.vertex_edges[k]) !=
                  kept_edges.end();
      if (covered) continue;
      kept_vertices.push_back(c.id);
      keep[i] = true;
    }
    // Rule 4 and distinct patches.
    const std::size_t first = out.size();
    const double merge = 10 * tol;
    for (std::size_t i = 0; i < cand.size(); ++i) {
      if (!keep[i]) continue;
      WallHit h = cand[i].hit;
      bool duplicate = false;
      bool patch_taken = false;
      for (std::size_t j = first; j < out.size(); ++j) {
        if (norm(out[j].point - h.point) < merge) duplicate = true;
        if (out[j].patch == h.patch) patch_taken = true;
      }
      if (duplicate) continue;
      if (patch_taken) h.patch = feature_id(cand[i]);
      out.push_back(h);
    }
  }

  Aabb body_bounds() const override { return topo_.bounds; }
  std::string kind() const override { return container_ ? "mesh-container" : "mesh"; }

 private:
  std::uint32_t feature_id(const Candidate& c) const {
    switch (c.kind) {
      case Kind::kFace:
        return topo_.face_feature_id(c.id);
      case Kind::kEdge:
        return topo_.edge_feature_id(c.id);
      case Kind::kVertex:
        return topo_.vertex_feature_id(c.id);
    }
    return 0;
  }

  mesh::Topology topo_;
  mesh::FacetGrid grid_;
  bool container_;
};

}  // namespace

std::unique_ptr<Wall> make_mesh(std::vector<Triangle> triangles, const MeshOptions& options) {
  return std::make_unique<MeshWall>(std::move(triangles), options);
}

std::unique_ptr<Wall> make_mesh(std::vector<Triangle> triangles) {
  return make_mesh(std::move(triangles), MeshOptions{});
}

}  // namespace furrow::dem
