#include "mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace furrow::dem::mesh {
namespace {

// Concave edges sharper than this are inactive. Flatter edges stay active: the adjacent-facet
// rule suppresses them whenever a face contact exists, and an almost-flat convex edge counted as
// flat would leave a strip where a sphere gets no contact at all (see mesh_wall.cpp).
constexpr double kFlatAngleRad = 1e-4;

std::string fmt(const Vec3& p) {
  std::ostringstream s;
  s.precision(9);
  s << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return s.str();
}

// Welding on a hash of cells of the tolerance size: a vertex joins the first earlier vertex
// within tolerance found in its own or a neighbouring cell (deterministic: input order).
std::vector<std::uint32_t> weld(const std::vector<Vec3>& corners, double tol,
                                std::vector<Vec3>& positions) {
  using Key = std::tuple<long long, long long, long long>;
  std::map<Key, std::vector<std::uint32_t>> cells;
  std::vector<std::uint32_t> id(corners.size());
  double max_abs = 1.0;
  for (const Vec3& p : corners)
    max_abs = std::max({max_abs, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  // Cells no finer than 1e-12 of the coordinates, so that the integer cell keys cannot overflow.
  const double h = std::max(tol, 1e-12 * max_abs);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Vec3& p = corners[i];
    const long long cx = static_cast<long long>(std::floor(p.x / h));
    const long long cy = static_cast<long long>(std::floor(p.y / h));
    const long long cz = static_cast<long long>(std::floor(p.z / h));
    std::uint32_t found = UINT32_MAX;
    for (long long dx = -1; dx <= 1 && found == UINT32_MAX; ++dx)
      for (long long dy = -1; dy <= 1 && found == UINT32_MAX; ++dy)
        for (long long dz = -1; dz <= 1 && found == UINT32_MAX; ++dz) {
          auto it = cells.find({cx + dx, cy + dy, cz + dz});
          if (it == cells.end()) continue;
          for (std::uint32_t v : it->second)
            if (norm(positions[v] - p) <= tol) {
              found = v;
              break;
            }
        }
    if (found == UINT32_MAX) {
      found = static_cast<std::uint32_t>(positions.size());
      positions.push_back(p);
      cells[{cx, cy, cz}].push_back(found);
    }
    id[i] = found;
  }
  return id;
}

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(norm(cross(a, b)), dot(a, b));
}

}  // namespace

Topology build_topology(const std::vector<Triangle>& triangles, const MeshOptions& options) {
  if (triangles.empty()) throw std::invalid_argument("mesh has no triangles");
  if (!(options.weld_tolerance_m >= 0) || !std::isfinite(options.weld_tolerance_m))
    throw std::invalid_argument("mesh weld_tolerance_m must be finite and >= 0");
  if (!(options.smooth_angle_deg >= 0 && options.smooth_angle_deg < 180))
    throw std::invalid_argument("mesh smooth_angle_deg must be in [0, 180)");

  Topology t;
  std::vector<Vec3> corners;
  corners.reserve(3 * triangles.size());
  Aabb box{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    for (const Vec3& p : {triangles[i].a, triangles[i].b, triangles[i].c}) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw std::invalid_argument("mesh triangle " + std::to_string(i) +
                                    " has a non-finite coordinate");
      corners.push_back(p);
      box.lo = {std::min(box.lo.x, p.x), std::min(box.lo.y, p.y), std::min(box.lo.z, p.z)};
      box.hi = {std::max(box.hi.x, p.x), std::max(box.hi.y, p.y), std::max(box.hi.z, p.z)};
    }
  }
  t.bounds = box;
  t.length_tolerance_m = 1e-9 * norm(box.hi - box.lo);
  const std::vector<std::uint32_t> id = weld(corners, options.weld_tolerance_m, t.positions);

  // Facets; drop those collapsed by welding (two corners one vertex: no area, and their edges
  // cancel in the edge pairing). A facet with three distinct but collinear corners is an error.
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const std::array<std::uint32_t, 3> f{id[3 * i], id[3 * i + 1], id[3 * i + 2]};
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) {
      ++t.dropped_degenerate;
      continue;
    }
    const Vec3& a = t.positions[f[0]];
    const Vec3 n = cross(t.positions[f[1]] - a, t.positions[f[2]] - a);
    const double twice_area = norm(n);
    const double longest = std::max({norm(t.positions[f[1]] - a), norm(t.positions[f[2]] - a),
                                     norm(t.positions[f[2]] - t.positions[f[1]])});
    if (!(twice_area > 1e-12 * longest * longest))
      throw std::invalid_argument("mesh triangle " + std::to_string(i) + " has zero area (" +
                                  fmt(a) + ", " + fmt(t.positions[f[1]]) + ", " +
                                  fmt(t.positions[f[2]]) + " are collinear)");
    t.faces.push_back(f);
    t.normals.push_back(n / twice_area);
    t.signed_volume_m3 += dot(a, cross(t.positions[f[1]], t.positions[f[2]])) / 6.0;
  }
  const std::size_t nf = t.faces.size();
  if (nf == 0) throw std::invalid_argument("mesh has no triangles with area after welding");

  // Edges: sort the 3 nf directed half-edges by their undirected key.
  struct HalfEdge {
    std::uint64_t key;
    std::uint32_t face;
    std::uint32_t corner;
    bool forward;  // traversed from the smaller to the larger vertex id
  };
  std::vector<HalfEdge> half;
  half.reserve(3 * nf);
  for (std::uint32_t f = 0; f < nf; ++f)
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t a = t.faces[f][k], b = t.faces[f][(k + 1) % 3];
      const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
      half.push_back({(std::uint64_t{lo} << 32) | hi, f, k, a < b});
    }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return std::tie(x.key, x.face, x.corner) < std::tie(y.key, y.face, y.corner);
  });
  t.face_edges.assign(nf, {0, 0, 0});
  std::size_t open_edges = 0;
  std::string first_open;
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i;
    while (j < half.size() && half[j].key == half[i].key) ++j;
    const std::uint32_t v0 = static_cast<std::uint32_t>(half[i].key >> 32);
    const std::uint32_t v1 = static_cast<std::uint32_t>(half[i].key & 0xffffffffu);
    const std::string where = fmt(t.positions[v0]) + "-" + fmt(t.positions[v1]);
    if (j - i == 1) {
      if (open_edges == 0)
        first_open =
            "edge " + where + " has only one facet (facet " + std::to_string(half[i].face) + ")";
      ++open_edges;
      i = j;
      continue;
    }
    if (j - i > 2)
      throw std::invalid_argument("mesh is not manifold: edge " + where + " is shared by " +
                                  std::to_string(j - i) + " facets (each edge needs exactly 2)");
    if (half[i].forward == half[i + 1].forward)
      throw std::invalid_argument("mesh is not consistently oriented: facets " +
                                  std::to_string(half[i].face) + " and " +
                                  std::to_string(half[i + 1].face) + " traverse edge " + where +
                                  " in the same direction (one of them is flipped)");
    Edge e;
    e.v0 = v0;
    e.v1 = v1;
    e.faces = {half[i].face, half[i + 1].face};
    const auto eid = static_cast<std::uint32_t>(t.edges.size());
    t.face_edges[half[i].face][half[i].corner] = eid;
    t.face_edges[half[i + 1].face][half[i + 1].corner] = eid;
    t.edges.push_back(e);
    i = j;
  }
  if (open_edges > 0)
    throw std::invalid_argument("mesh is not closed: " + first_open + "; " +
                                std::to_string(open_edges) + " open edge(s) in total, " +
                                std::to_string(nf) + " facets");

  if (!options.container && !(t.signed_volume_m3 > 0))
    throw std::invalid_argument(
        "mesh has negative signed volume " + std::to_string(t.signed_volume_m3) +
        " m^3: its normals point inward. A solid needs outward normals (reverse the vertex "
        "order); a container (particles inside) must be declared as one (container: true)");
  if (options.container && !(t.signed_volume_m3 < 0))
    throw std::invalid_argument(
        "container mesh has positive signed volume " + std::to_string(t.signed_volume_m3) +
        " m^3: a container's normals must point into the cavity (reverse the vertex order)");

  // Edge convexity and pseudo-normals. Convex (seen from the particle side): the far corner of
  // the second facet lies behind the first facet's plane.
  for (Edge& e : t.edges) {
    const Vec3& n0 = t.normals[e.faces[0]];
    const Vec3& n1 = t.normals[e.faces[1]];
    std::uint32_t far = 0;
    for (std::uint32_t v : t.faces[e.faces[1]])
      if (v != e.v0 && v != e.v1) far = v;
    const double side = dot(n0, t.positions[far] - t.positions[e.v0]);
    const bool concave = side > 0 && angle_between(n0, n1) > kFlatAngleRad;
    e.active = !concave;
    const Vec3 s = n0 + n1;
    e.pseudo_normal = norm(s) > 0 ? normalized(s) : n0;
  }

  // Vertex adjacency (CSR, ascending ids: deterministic).
  const std::size_t nv = t.positions.size();
  auto build_csr = [nv](const auto& items, std::vector<std::uint32_t>& start,
                        std::vector<std::uint32_t>& list, auto&& vertices_of) {
    start.assign(nv + 1, 0);
    for (std::size_t i = 0; i < items.size(); ++i)
      for (std::uint32_t v : vertices_of(items[i])) ++start[v + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    list.assign(start.back(), 0);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < items.size(); ++i)
      for (std::uint32_t v : vertices_of(items[i])) list[fill[v]++] = static_cast<std::uint32_t>(i);
  };
  build_csr(t.faces, t.vertex_face_start, t.vertex_faces,
            [](const std::array<std::uint32_t, 3>& f) { return f; });
  build_csr(t.edges, t.vertex_edge_start, t.vertex_edges, [](const Edge& e) {
    return std::array<std::uint32_t, 2>{e.v0, e.v1};
  });

  t.vertex_active.assign(nv, false);
  t.vertex_pseudo_normal.assign(nv, Vec3{});
  for (std::uint32_t v = 0; v < nv; ++v) {
    for (std::uint32_t k = t.vertex_edge_start[v]; k < t.vertex_edge_start[v + 1]; ++k)
      if (t.edges[t.vertex_edges[k]].active) t.vertex_active[v] = true;
    Vec3 s;
    for (std::uint32_t k = t.vertex_face_start[v]; k < t.vertex_face_start[v + 1]; ++k) {
      const std::uint32_t f = t.vertex_faces[k];
      int c = 0;
      while (t.faces[f][c] != v) ++c;
      const Vec3 a = t.positions[t.faces[f][(c + 1) % 3]] - t.positions[v];
      const Vec3 b = t.positions[t.faces[f][(c + 2) % 3]] - t.positions[v];
      s += t.normals[f] * angle_between(a, b);
    }
    t.vertex_pseudo_normal[v] = norm(s) > 0 ? normalized(s) : Vec3{0, 0, 1};
  }

  // Smooth regions: union of facets across edges whose normals differ by < smooth angle.
  // Region ids are numbered in order of each region's lowest facet id (deterministic).
  const double smooth_rad = options.smooth_angle_deg * std::numbers::pi / 180.0;
  std::vector<std::uint32_t> parent(nf);
  std::iota(parent.begin(), parent.end(), 0u);
  for (const Edge& e : t.edges)
    if (angle_between(t.normals[e.faces[0]], t.normals[e.faces[1]]) < smooth_rad) {
      const std::uint32_t a = find_root(parent, e.faces[0]), b = find_root(parent, e.faces[1]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<std::uint32_t> region_of_root(nf, UINT32_MAX);
  t.face_patch.resize(nf);
  for (std::uint32_t f = 0; f < nf; ++f) {
    const std::uint32_t r = find_root(parent, f);
    if (region_of_root[r] == UINT32_MAX) region_of_root[r] = t.region_count++;
    t.face_patch[f] = region_of_root[r];
  }
  for (std::uint32_t e = 0; e < t.edges.size(); ++e) {
    Edge& edge = t.edges[e];
    edge.patch = t.face_patch[edge.faces[0]] == t.face_patch[edge.faces[1]]
                     ? t.face_patch[edge.faces[0]]
                     : t.edge_feature_id(e);
  }
  t.vertex_patch.resize(nv);
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (t.vertex_face_start[v] == t.vertex_face_start[v + 1]) {  // only in dropped facets
      t.vertex_patch[v] = t.vertex_feature_id(v);
      continue;
    }
    const std::uint32_t first = t.face_patch[t.vertex_faces[t.vertex_face_start[v]]];
    bool same = true;
    for (std::uint32_t k = t.vertex_face_start[v]; k < t.vertex_face_start[v + 1]; ++k)
      same = same && t.face_patch[t.vertex_faces[k]] == first;
    t.vertex_patch[v] = same ? first : t.vertex_feature_id(v);
  }
  return t;
}

}  // namespace furrow::dem::mesh
