#pragma once
// Uniform grid over a mesh's bounding box, each cell listing the facets whose bounding box
// overlaps it, so that a sphere query visits only nearby facets. Read-only after construction
// (safe for concurrent queries).
#include <cstdint>
#include <vector>

#include "mesh_topology.h"

namespace furrow::dem::mesh {

class FacetGrid {
 public:
  explicit FacetGrid(const Topology& topology);
  // Facets whose cells overlap the box [lo, hi], ascending and unique, appended to `out`
  // (cleared first).
  void candidates(const Vec3& lo, const Vec3& hi, std::vector<std::uint32_t>& out) const;
  std::size_t cell_count() const { return start_.size() - 1; }

 private:
  Vec3 lo_;
  double cell_ = 1;
  int n_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_, facets_;  // CSR: cell -> facets
  int clamp_index(double x, int axis) const;
};

}  // namespace furrow::dem::mesh
