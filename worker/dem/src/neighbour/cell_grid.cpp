#include "neighbour/cell_grid.h"

#include <algorithm>
#include <cmath>

namespace furrow::dem::detail {

void CellGrid::fit(const std::vector<double>& pos, std::size_t count, double cell_size) {
  double hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = count ? pos[k] : 0.0;
    hi[k] = lo[k];
  }
  for (std::size_t i = 0; i < count; ++i)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], pos[3 * i + k]);
      hi[k] = std::max(hi[k], pos[3 * i + k]);
    }
  double h = cell_size;
  const double cap = 2.0 * static_cast<double>(count) + 64.0;
  for (;;) {
    double total = 1;
    for (int k = 0; k < 3; ++k) total *= std::floor((hi[k] - lo[k]) / h) + 1;
    if (total <= cap) break;
    h *= 1.25;
  }
  inv_h = 1.0 / h;
  std::int64_t along[3];
  for (int k = 0; k < 3; ++k)
    along[k] = static_cast<std::int64_t>(std::floor((hi[k] - lo[k]) * inv_h)) + 1;
  // fewest cells fastest; ties keep x, y, z order (stable), so the order is a function of the
  // positions only
  std::stable_sort(axis, axis + 3, [&](int a, int b) { return along[a] < along[b]; });
  for (int k = 0; k < 3; ++k) n[k] = along[axis[k]];
}

std::int64_t CellGrid::cell_of(const double* x) const {
  std::int64_t c[3];
  for (int k = 0; k < 3; ++k) {
    const int a = axis[k];
    c[k] = static_cast<std::int64_t>((x[a] - lo[a]) * inv_h);
    c[k] = std::clamp<std::int64_t>(c[k], 0, n[k] - 1);
  }
  return (c[2] * n[1] + c[1]) * n[0] + c[0];
}

}  // namespace furrow::dem::detail
