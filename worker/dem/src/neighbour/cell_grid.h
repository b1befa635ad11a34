#pragma once
// Linked cells over the particles' bounding box: particles sorted by cell (the spatial sort),
// so a cell's particles are contiguous and cells later in the linear order hold higher indices.
#include <cstdint>
#include <vector>

namespace furrow::dem::detail {

struct CellGrid {
  double lo[3] = {0, 0, 0};
  double inv_h = 1;
  std::int64_t n[3] = {1, 1, 1};
  std::vector<std::uint32_t> start;  // start[c]..start[c+1]: sorted particles in cell c

  // Sets the grid for cells no smaller than `cell_size` over the positions' bounding box,
  // capping the cell count near 2 per particle (a sparse scene gets larger cells).
  void fit(const std::vector<double>& pos, std::size_t count, double cell_size);
  std::int64_t cell_of(const double* x) const;
  std::int64_t cells() const { return n[0] * n[1] * n[2]; }
};

}  // namespace furrow::dem::detail
