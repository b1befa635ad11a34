#include "facet_grid.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace furrow::dem::mesh {
namespace {
double coord(const Vec3& v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }
constexpr double kMaxCells = 1 << 18;
}  // namespace

FacetGrid::FacetGrid(const Topology& t) {
  const Vec3 ext = t.bounds.hi - t.bounds.lo;
  // Cell size: the mean facet bounding-box size (a query then touches O(1) cells per facet),
  // coarsened until the grid has at most 2^18 cells.
  double mean = 0;
  for (const auto& f : t.faces) {
    const Vec3& a = t.positions[f[0]];
    const Vec3& b = t.positions[f[1]];
    const Vec3& c = t.positions[f[2]];
    const double dx = std::max({a.x, b.x, c.x}) - std::min({a.x, b.x, c.x});
    const double dy = std::max({a.y, b.y, c.y}) - std::min({a.y, b.y, c.y});
    const double dz = std::max({a.z, b.z, c.z}) - std::min({a.z, b.z, c.z});
    mean += std::max({dx, dy, dz});
  }
  mean /= static_cast<double>(t.faces.size());
  const double diag = norm(ext);
  cell_ = std::max(mean, 1e-6 * diag);
  if (!(cell_ > 0)) cell_ = 1;
  for (;;) {
    double cells = 1;
    for (int a = 0; a < 3; ++a) {
      n_[a] = std::max(1, static_cast<int>(std::ceil(coord(ext, a) / cell_)));
      cells *= n_[a];
    }
    if (cells <= kMaxCells) break;
    cell_ *= 1.5;
  }
  lo_ = t.bounds.lo;

  const std::size_t ncell = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];
  std::vector<std::array<int, 6>> range(t.faces.size());
  start_.assign(ncell + 1, 0);
  const double pad = t.length_tolerance_m;
  for (std::size_t f = 0; f < t.faces.size(); ++f) {
    for (int a = 0; a < 3; ++a) {
      double lo = 1e300, hi = -1e300;
      for (std::uint32_t v : t.faces[f]) {
        lo = std::min(lo, coord(t.positions[v], a));
        hi = std::max(hi, coord(t.positions[v], a));
      }
      range[f][a] = clamp_index(lo - pad, a);
      range[f][a + 3] = clamp_index(hi + pad, a);
    }
  }
  auto for_cells = [&](std::size_t f, auto&& fn) {
    for (int i = range[f][0]; i <= range[f][3]; ++i)
      for (int j = range[f][1]; j <= range[f][4]; ++j)
        for (int k = range[f][2]; k <= range[f][5]; ++k)
          fn((static_cast<std::size_t>(k) * n_[1] + j) * n_[0] + i);
  };
  for (std::size_t f = 0; f < t.faces.size(); ++f)
    for_cells(f, [&](std::size_t c) { ++start_[c + 1]; });
  std::partial_sum(start_.begin(), start_.end(), start_.begin());
  facets_.resize(start_.back());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t f = 0; f < t.faces.size(); ++f)
    for_cells(f, [&](std::size_t c) { facets_[fill[c]++] = static_cast<std::uint32_t>(f); });
}

int FacetGrid::clamp_index(double x, int axis) const {
  const double i = std::floor((x - coord(lo_, axis)) / cell_);
  return static_cast<int>(std::clamp(i, 0.0, static_cast<double>(n_[axis] - 1)));
}

void FacetGrid::candidates(const Vec3& lo, const Vec3& hi, std::vector<std::uint32_t>& out) const {
  out.clear();
  int r[6];
  for (int a = 0; a < 3; ++a) {
    const double glo = coord(lo_, a), ghi = glo + n_[a] * cell_;
    if (coord(hi, a) < glo || coord(lo, a) > ghi) return;  // box misses the mesh entirely
    r[a] = clamp_index(coord(lo, a), a);
    r[a + 3] = clamp_index(coord(hi, a), a);
  }
  for (int k = r[2]; k <= r[5]; ++k)
    for (int j = r[1]; j <= r[4]; ++j)
      for (int i = r[0]; i <= r[3]; ++i) {
        const std::size_t c = (static_cast<std::size_t>(k) * n_[1] + j) * n_[0] + i;
        out.insert(out.end(), facets_.begin() + start_[c], facets_.begin() + start_[c + 1]);
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace furrow::dem::mesh
