#pragma once
// Linked cells over the particles' bounding box: particles sorted by cell (the spatial sort),
// so a cell's particles are contiguous and cells later in the linear order hold higher indices.
// The grid's axes are the physical axes reordered by cell count, fewest first (grid axis 0 is
// the fastest in the linear order): a soil bed (0.6 x 0.4 x 0.11 m: 96 x 64 x 18 cells at 5 mm)
// then runs along its longest axis in slabs of 18 x 64 cells, so a particle's neighbours in the
// next slab are ~1,700 particles away in memory rather than the ~8,000 of a z-slowest order
// (the contact pass's loads of their positions, velocities and spins stay in L2).
#include <cstdint>
#include <vector>

namespace furrow::dem::detail {

struct CellGrid {
  double lo[3] = {0, 0, 0};  // per physical axis
  double inv_h = 1;
  int axis[3] = {0, 1, 2};            // grid axis k is physical axis axis[k]
  std::int64_t n[3] = {1, 1, 1};      // cells along grid axis k
  std::vector<std::uint32_t> start;  // start[c]..start[c+1]: sorted particles in cell c

  // Sets the grid for cells no smaller than `cell_size` over the positions' bounding box,
  // capping the cell count near 2 per particle (a sparse scene gets larger cells).
  void fit(const std::vector<double>& pos, std::size_t count, double cell_size);
  std::int64_t cell_of(const double* x) const;
  std::int64_t cells() const { return n[0] * n[1] * n[2]; }
};

}  // namespace furrow::dem::detail
