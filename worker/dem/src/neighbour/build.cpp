// Neighbour rebuild: spatial sort into cell order, Verlet pairs within R_i + R_j + skin (plus
// every intact bond, whatever its gap), and contact history carried across by stable id pairs.
#include <omp.h>

#include <algorithm>
#include <cstdint>

#include "core/state.h"
#include "neighbour/cell_grid.h"

namespace furrow::dem::detail {
namespace {

template <class T>
void permute(std::vector<T>& a, const std::vector<std::uint32_t>& order, int stride) {
  std::vector<T> out(a.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    for (int c = 0; c < stride; ++c) out[stride * k + c] = a[stride * order[k] + c];
  a.swap(out);
}

struct OldEntry {
  std::uint32_t other, pair;
};

}  // namespace

void Impl::rebuild(double extra_cutoff) {
  const std::size_t n = p.size();
  skin_ = skin();
  const double pad = std::max(skin_, extra_cutoff);

  // 1. live history of the old list, keyed by the smaller stable id
  Pairs old = std::move(pairs);
  pairs = Pairs{};
  std::vector<std::uint32_t> head(n + 1, 0);
  auto live = [&](std::size_t q) {
    return old.active[q] || (old.bond[q] >= 0 && bonds[old.bond[q]].state == 3);
  };
  for (std::size_t q = 0; q < old.size(); ++q)
    if (live(q)) ++head[std::min(p.id[old.i[q]], p.id[old.j[q]]) + 1];
  for (std::size_t k = 0; k < n; ++k) head[k + 1] += head[k];
  std::vector<OldEntry> entries(head[n]);
  {
    std::vector<std::uint32_t> fill(head.begin(), head.end() - 1);
    for (std::size_t q = 0; q < old.size(); ++q) {
      if (!live(q)) continue;
      const std::uint32_t a = p.id[old.i[q]], b = p.id[old.j[q]];
      entries[fill[std::min(a, b)]++] = {std::max(a, b), static_cast<std::uint32_t>(q)};
    }
  }

  // 2. spatial sort (counting sort by cell: stable, so equal cells keep their order)
  double rmax = 0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  CellGrid grid;
  grid.fit(p.pos, n, 2 * rmax + pad);
  const std::int64_t ncell = grid.cells();
  std::vector<std::uint32_t> cell(n);
  grid.start.assign(ncell + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    cell[k] = static_cast<std::uint32_t>(grid.cell_of(&p.pos[3 * k]));
    ++grid.start[cell[k] + 1];
  }
  for (std::int64_t c = 0; c < ncell; ++c) grid.start[c + 1] += grid.start[c];
  std::vector<std::uint32_t> order(n);
  {
    std::vector<std::uint32_t> fill(grid.start.begin(), grid.start.end() - 1);
    for (std::size_t k = 0; k < n; ++k) order[fill[cell[k]]++] = static_cast<std::uint32_t>(k);
  }
  permute(p.pos, order, 3);
  permute(p.vel, order, 3);
  permute(p.spin, order, 3);
  permute(p.applied, order, 3);
  permute(p.radius, order, 1);
  permute(p.mass, order, 1);
  permute(p.inv_mass, order, 1);
  permute(p.inv_inertia, order, 1);
  permute(p.id, order, 1);
  permute(cell, order, 1);
  p.index.resize(n);
  for (std::size_t k = 0; k < n; ++k) p.index[p.id[k]] = static_cast<std::uint32_t>(k);

  // 3. intact bonds, by the smaller new index (kept whatever the gap)
  std::vector<std::uint32_t> xstart(n + 1, 0), xj;
  for (const Bond& b : bonds)
    if (b.state == 3) ++xstart[std::min(p.index[b.id_a], p.index[b.id_b]) + 1];
  for (std::size_t k = 0; k < n; ++k) xstart[k + 1] += xstart[k];
  xj.resize(xstart[n]);
  {
    std::vector<std::uint32_t> fill(xstart.begin(), xstart.end() - 1);
    for (const Bond& b : bonds) {
      if (b.state != 3) continue;
      const std::uint32_t a = p.index[b.id_a], c = p.index[b.id_b];
      xj[fill[std::min(a, c)]++] = std::max(a, c);
    }
  }

  // 4. Verlet pairs, each thread a contiguous range of i, concatenated in i order: the list
  // does not depend on the thread count.
  static const int kFwd[13][3] = {{0, 0, 1},  {0, 1, -1},  {0, 1, 0},  {0, 1, 1},  {1, -1, -1},
                                  {1, -1, 0}, {1, -1, 1},  {1, 0, -1}, {1, 0, 0},  {1, 0, 1},
                                  {1, 1, -1}, {1, 1, 0},   {1, 1, 1}};  // (dz, dy, dx) > 0
  std::vector<std::uint32_t> count(n, 0);
  std::vector<std::vector<std::uint32_t>> local_j;
#pragma omp parallel
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
#pragma omp single
    local_j.resize(nt);
    const std::size_t b0 = n * t / nt, b1 = n * (t + 1) / nt;
    std::vector<std::uint32_t>& out = local_j[t];
    out.reserve((b1 - b0) * 8);
    for (std::size_t i = b0; i < b1; ++i) {
      const double* xi = &p.pos[3 * i];
      const double ri = p.radius[i];
      const std::size_t begin = out.size();
      auto consider = [&](std::uint32_t j) {
        const double dx = p.pos[3 * j] - xi[0], dy = p.pos[3 * j + 1] - xi[1],
                     dz = p.pos[3 * j + 2] - xi[2];
        const double cut = ri + p.radius[j] + pad;
        if (dx * dx + dy * dy + dz * dz < cut * cut) out.push_back(j);
      };
      const std::int64_t c = cell[i];
      const std::int64_t cx = c % grid.n[0], cy = (c / grid.n[0]) % grid.n[1],
                         cz = c / (grid.n[0] * grid.n[1]);
      for (std::uint32_t j = static_cast<std::uint32_t>(i) + 1; j < grid.start[c + 1]; ++j) consider(j);
      for (const auto& o : kFwd) {
        const std::int64_t zz = cz + o[0], yy = cy + o[1], xx = cx + o[2];
        if (zz < 0 || zz >= grid.n[2] || yy < 0 || yy >= grid.n[1] || xx < 0 || xx >= grid.n[0])
          continue;
        const std::int64_t cc = (zz * grid.n[1] + yy) * grid.n[0] + xx;
        for (std::uint32_t j = grid.start[cc]; j < grid.start[cc + 1]; ++j) consider(j);
      }
      if (xstart[i + 1] > xstart[i]) {  // bonded partners beyond the cutoff
        for (std::uint32_t k = xstart[i]; k < xstart[i + 1]; ++k)
          if (std::find(out.begin() + begin, out.end(), xj[k]) == out.end()) out.push_back(xj[k]);
        std::sort(out.begin() + begin, out.end());
      }
      count[i] = static_cast<std::uint32_t>(out.size() - begin);
    }
  }
  pairs.first.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) pairs.first[i + 1] = pairs.first[i] + count[i];
  const std::size_t np = pairs.first[n];
  pairs.i.resize(np);
  pairs.j.resize(np);
  {
    std::size_t off = 0;
    for (auto& v : local_j) {
      std::copy(v.begin(), v.end(), pairs.j.begin() + off);
      off += v.size();
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    std::fill(pairs.i.begin() + pairs.first[i], pairs.i.begin() + pairs.first[i + 1],
              static_cast<std::uint32_t>(i));

  // 5. history carried over by stable ids
  const bool roll_on = params.rolling.coefficient > 0;
  pairs.shear.assign(3 * np, 0.0);
  pairs.normal.assign(3 * np, 0.0);
  if (roll_on) pairs.roll.assign(3 * np, 0.0);
  pairs.bond.assign(np, -1);
  pairs.active.assign(np, 0);
  pairs.f.resize(3 * np);
  pairs.ti.resize(3 * np);
  pairs.tj.resize(3 * np);
  if (params.track_energy) {
    pairs.e_fric.assign(np, 0.0);
    pairs.e_dash.assign(np, 0.0);
  }
  const bool old_roll = !old.roll.empty();
  const std::int64_t snp = static_cast<std::int64_t>(np);
#pragma omp parallel for schedule(static)
  for (std::int64_t q = 0; q < snp; ++q) {
    const std::uint32_t a = p.id[pairs.i[q]], b = p.id[pairs.j[q]];
    const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
    for (std::uint32_t e = head[lo]; e < head[lo + 1]; ++e) {
      if (entries[e].other != hi) continue;
      const std::uint32_t o = entries[e].pair;
      for (int k = 0; k < 3; ++k) {
        pairs.shear[3 * q + k] = old.shear[3 * o + k];
        pairs.normal[3 * q + k] = old.normal[3 * o + k];
        if (roll_on && old_roll) pairs.roll[3 * q + k] = old.roll[3 * o + k];
      }
      pairs.bond[q] = old.bond[o];
      pairs.active[q] = old.active[o];
      break;
    }
  }

  // 6. CSR of the pairs in which a particle is the second piece (fixed order for the gather)
  pairs.second_start.assign(n + 1, 0);
  for (std::size_t q = 0; q < np; ++q) ++pairs.second_start[pairs.j[q] + 1];
  for (std::size_t k = 0; k < n; ++k) pairs.second_start[k + 1] += pairs.second_start[k];
  pairs.second_pair.resize(np);
  {
    std::vector<std::uint32_t> fill(pairs.second_start.begin(), pairs.second_start.end() - 1);
    for (std::size_t q = 0; q < np; ++q) pairs.second_pair[fill[pairs.j[q]]++] = static_cast<std::uint32_t>(q);
  }

  p.ref_pos = p.pos;
  build_wall_candidates(order);
  estimate_timestep();
  need_rebuild = false;
  built_once = true;
  ++stats.neighbour_rebuilds;
}

}  // namespace furrow::dem::detail
