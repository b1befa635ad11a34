// Top-view raster and before/after surface profiles (pictures.h; rules in docs/measurements.md).
#include "furrow/scenarios/pictures.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace furrow::scenarios {
namespace {

// Cap on raster size: a paper-fidelity bin at 5 mm cells is well under this; a bigger request
// is a mistake (cell_m in mm instead of m) rather than a picture.
constexpr long kMaxCells = 4'000'000;

int cells_along(double lo, double hi, double cell, const char* axis) {
  if (!(hi > lo)) throw std::invalid_argument(std::string("top_view: ") + axis + " range is empty");
  return std::max(1, static_cast<int>(std::ceil((hi - lo) / cell - 1e-9)));
}

// Index of the column holding (x, y), or -1 outside the raster.
long column(double x, double y, double x0, double y0, double cell, int nx, int ny) {
  const int ix = static_cast<int>(std::floor((x - x0) / cell));
  const int iy = static_cast<int>(std::floor((y - y0) / cell));
  if (ix < 0 || ix >= nx || iy < 0 || iy >= ny) return -1;
  return static_cast<long>(iy) * nx + ix;
}

}  // namespace

int TopView::disturbed_cells() const {
  return static_cast<int>(std::count(top_disturbed.begin(), top_disturbed.end(), 1));
}

TopView top_view(const Snapshot& before, const Snapshot& after, const std::vector<bool>& moved,
                 double x_lo, double x_hi, double y_lo, double y_hi, double cell_m) {
  if (!(cell_m > 0 && std::isfinite(cell_m)))
    throw std::invalid_argument("top_view: cell_m must be > 0 m");
  if (after.positions.size() != moved.size() || before.positions.size() != moved.size())
    throw std::invalid_argument("top_view: before, after and moved must have the same length");
  TopView t;
  t.x0_m = x_lo;
  t.y0_m = y_lo;
  t.cell_m = cell_m;
  t.nx = cells_along(x_lo, x_hi, cell_m, "x");
  t.ny = cells_along(y_lo, y_hi, cell_m, "y");
  const long n = static_cast<long>(t.nx) * t.ny;
  if (n > kMaxCells)
    throw std::invalid_argument("top_view: cell_m gives more than 4e6 cells; use larger cells");
  const auto un = static_cast<std::size_t>(n);
  std::vector<double> top_after(un, -INFINITY), top_before(un, -INFINITY);
  std::vector<int> count(un, 0), count_moved(un, 0);
  std::vector<std::uint8_t> top_moved(un, 0);
  for (std::size_t i = 0; i < after.positions.size(); ++i) {
    const dem::Vec3& q = after.positions[i];
    const long k = column(q.x, q.y, t.x0_m, t.y0_m, cell_m, t.nx, t.ny);
    if (k < 0) continue;
    const auto uk = static_cast<std::size_t>(k);
    ++count[uk];
    if (moved[i]) ++count_moved[uk];
    const double top = q.z + after.radii[i];
    if (top > top_after[uk]) {
      top_after[uk] = top;
      top_moved[uk] = moved[i] ? 1 : 0;
    }
  }
  for (std::size_t i = 0; i < before.positions.size(); ++i) {
    const dem::Vec3& q = before.positions[i];
    const long k = column(q.x, q.y, t.x0_m, t.y0_m, cell_m, t.nx, t.ny);
    if (k < 0) continue;
    const auto uk = static_cast<std::size_t>(k);
    top_before[uk] = std::max(top_before[uk], q.z + before.radii[i]);
  }
  t.top_disturbed = std::move(top_moved);
  t.disturbed_fraction.resize(un);
  t.surface_rise_m.resize(un);
  for (std::size_t k = 0; k < un; ++k) {
    t.disturbed_fraction[k] =
        count[k] > 0 ? static_cast<float>(count_moved[k]) / static_cast<float>(count[k]) : 0.0f;
    t.surface_rise_m[k] = std::isfinite(top_after[k]) && std::isfinite(top_before[k])
                              ? static_cast<float>(top_after[k] - top_before[k])
                              : 0.0f;
  }
  return t;
}

SurfaceProfiles surface_profiles(const Snapshot& before, const Snapshot& after, double x_lo,
                                 double x_hi, double y_lo, double y_hi, double bin_m) {
  if (!(bin_m > 0)) throw std::invalid_argument("surface_profiles: bin_m must be > 0 m");
  // Whole bins only; the epsilon keeps an exact multiple (0.06 / 0.005) from losing a bin.
  const int nx = std::max(1, static_cast<int>(std::floor((x_hi - x_lo) / bin_m + 1e-9)));
  const int ny = std::max(1, static_cast<int>(std::floor((y_hi - y_lo) / bin_m + 1e-9)));
  auto mean_tops = [&](const Snapshot& s) {
    std::vector<double> top(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), -INFINITY);
    for (std::size_t i = 0; i < s.positions.size(); ++i) {
      const long k = column(s.positions[i].x, s.positions[i].y, x_lo, y_lo, bin_m, nx, ny);
      if (k < 0) continue;
      double& t = top[static_cast<std::size_t>(k)];
      t = std::max(t, s.positions[i].z + s.radii[i]);
    }
    std::vector<double> out(static_cast<std::size_t>(nx), NAN);
    for (int ix = 0; ix < nx; ++ix) {
      double sum = 0;
      int cnt = 0;
      for (int iy = 0; iy < ny; ++iy) {
        const double t = top[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) +
                             static_cast<std::size_t>(ix)];
        if (std::isfinite(t)) {
          sum += t;
          ++cnt;
        }
      }
      if (cnt > 0) out[static_cast<std::size_t>(ix)] = sum / cnt;
    }
    return out;
  };
  SurfaceProfiles p;
  p.before_z_m = mean_tops(before);
  p.after_z_m = mean_tops(after);
  for (int ix = 0; ix < nx; ++ix) p.x_m.push_back(x_lo + (ix + 0.5) * bin_m);
  return p;
}

}  // namespace furrow::scenarios

namespace furrow::scenarios {

void add_pictures(const ScenarioSpec& spec, const Snapshot& before, const Snapshot& after,
                  const std::vector<bool>& moved, double time_s, ScenarioResult& res) {
  const Bed& bed = spec.bed;
  const double half_w = bed.bin_width_m / 2;
  // Cells no smaller than a particle: finer cells over coarse particles would show empty
  // columns between them as undisturbed soil.
  const double cell = std::max(spec.picture_cell_m, bed.soil.particle_diameter_m);
  res.top_view = top_view(before, after, moved, -half_w, half_w, 0.0, bed.bin_length_m, cell);
  res.surface_z_m = bed.bed_depth_m;
  res.disturbed_threshold_m = spec.disturbed_threshold_m;
  if (spec.snapshot) res.snapshot_vtp = snapshot_vtp(before, after, moved, time_s);
}

}  // namespace furrow::scenarios
