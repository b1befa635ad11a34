// Neighbour rebuild: spatial sort into cell order, Verlet pairs within R_i + R_j + skin (plus
// every intact bond, whatever its gap), and contact history carried across by particle pairs.
#include <omp.h>

#include <algorithm>
#include <cstdint>

#include "core/resize_snug.h"
#include "core/state.h"
#include "neighbour/bucket.h"
#include "neighbour/cell_grid.h"

namespace furrow::dem::detail {
namespace {

// Reorders a per-particle array (stride values each) into the sorted order, through a reused
// scratch buffer; parallel (each output element is written once).
template <class T>
void permute(std::vector<T>& a, const std::vector<std::uint32_t>& order, int stride,
             std::vector<T>& tmp) {
  tmp.resize(a.size());
  const std::int64_t n = static_cast<std::int64_t>(order.size());
  const std::uint32_t* o = order.data();
  const T* src = a.data();
  T* dst = tmp.data();
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < n; ++k)
    for (int c = 0; c < stride; ++c) dst[stride * k + c] = src[stride * o[k] + c];
  a.swap(tmp);
}

}  // namespace

void Impl::rebuild(double extra_cutoff) {
  const std::size_t n = p.size();
  skin_ = skin();
  const double pad = std::max(skin_, extra_cutoff);
  RebuildScratch& S = scratch_;
  const bool roll_on = params.rolling.coefficient > 0;

  // 1. the old list kept as it is: its arrays swapped into the scratch (no copy), the new list
  // written into the buffers the list before it left there (their capacity reused). Step 5
  // reads the old pairs from there after the new list is made, by rows (its CSR `first`), so
  // its first pieces need not be kept.
  std::swap(pairs.first, S.old_first);
  std::swap(pairs.j, S.old_j);
  std::swap(pairs.bond, S.old_bond);
  std::swap(pairs.place, S.old_place);
  std::swap(pairs.roll, S.old_roll);
  const std::size_t old_rows = S.old_first.empty() ? 0 : S.old_first.size() - 1;
  const bool old_roll = !S.old_roll.empty();

  // 2. spatial sort (counting sort by cell: stable, so equal cells keep their order)
  double rmax = 0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  CellGrid grid;
  grid.fit(p.pos, n, 2 * rmax + pad);
  const std::int64_t ncell = grid.cells();
  std::vector<std::uint32_t>& cell = S.cell;
  cell.resize(n);
  const std::int64_t sn = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < sn; ++k)
    cell[k] = static_cast<std::uint32_t>(grid.cell_of(&p.pos[3 * k]));
  std::vector<std::uint32_t>& order = S.order;
  order.resize(n);
  {
    std::vector<std::uint32_t>& new_index = S.new_index;  // old index -> new, read in step 5
    stable_bucket(
        n, static_cast<std::size_t>(ncell), [&](std::size_t k) { return cell[k]; }, grid.start,
        new_index, S.bucket_counts);
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < sn; ++k) order[new_index[k]] = static_cast<std::uint32_t>(k);
  }
  permute(p.pos, order, 3, S.perm_d3);
  permute(p.vel, order, 3, S.perm_d3);
  permute(p.spin, order, 3, S.perm_d3);
  permute(p.applied, order, 3, S.perm_d3);
  permute(p.radius, order, 1, S.perm_d1);
  permute(p.mass, order, 1, S.perm_d1);
  permute(p.inv_mass, order, 1, S.perm_d1);
  permute(p.inv_inertia, order, 1, S.perm_d1);
  permute(p.id, order, 1, S.perm_u);
  permute(cell, order, 1, S.perm_u);
  // Sleeping soil: the state follows its ball; balls new since the last build start awake.
  sleep_on_ = params.sleep.enabled;
  if (p.asleep.size() == n) {
    permute(p.asleep, order, 1, S.perm_u8);
    permute(p.moving, order, 1, S.perm_u8);
    permute(p.quiet, order, 1, S.perm_u);
    permute(p.fsum, order, 3, S.perm_d3);
  } else {
    p.asleep.assign(n, 0);
    p.moving.assign(n, 1);
    p.quiet.assign(n, 0);
    p.fsum.assign(3 * n, 0.0);
  }
  p.stir.assign(n, 0);
  p.deep.assign(n, 0);  // recomputed after the first pass over the new list
  deep_all_stale_ = true;
  p.frozen.assign(sleep_on_ && params.sleep.wake_on_force ? 3 * n : 0, 0.0);
  p.index.resize(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < sn; ++k) p.index[p.id[k]] = static_cast<std::uint32_t>(k);
  uniform_ = n > 0;
  for (std::size_t k = 1; k < n && uniform_; ++k)
    uniform_ = p.radius[k] == p.radius[0] && p.mass[k] == p.mass[0];
  check_bond_consts();

  // 3. intact bonds, by the smaller new index (kept whatever the gap)
  std::vector<std::uint32_t>& xstart = S.xstart;
  std::vector<std::uint32_t>& xj = S.xj;
  xstart.assign(n + 1, 0);
  for (const Bond& b : bonds)
    if (b.state == 3) ++xstart[std::min(p.index[b.id_a], p.index[b.id_b]) + 1];
  for (std::size_t k = 0; k < n; ++k) xstart[k + 1] += xstart[k];
  xj.resize(xstart[n]);
  {
    S.fill.assign(xstart.begin(), xstart.end() - 1);
    for (const Bond& b : bonds) {
      if (b.state != 3) continue;
      const std::uint32_t a = p.index[b.id_a], c = p.index[b.id_b];
      xj[S.fill[std::min(a, c)]++] = std::max(a, c);
    }
  }

  // 4. Verlet pairs, each thread a contiguous range of i, concatenated in i order: the list
  // does not depend on the thread count.
  // The 13 forward cells (d2, d1, d0) > 0 as rows along grid axis 0, whose cells are contiguous
  // in the sorted order: the cell after i's own (with the rest of i's own, one range), then the
  // rows (d2, d1) below, each of the three cells d0 = -1, 0, 1: five ranges, not fourteen, and
  // the same candidates in the same order.
  static const int kFwdRows[4][2] = {{0, 1}, {1, -1}, {1, 0}, {1, 1}};  // (d2, d1)
  std::vector<std::uint32_t>& count = S.count;
  count.resize(n);
  std::vector<std::vector<std::uint32_t>>& local_j = S.local_j;
  std::vector<std::vector<std::uint32_t>>& local_cand = S.local_cand;
  std::vector<std::size_t> offset;
#pragma omp parallel
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
#pragma omp single
    {
      local_j.resize(nt);
      local_cand.resize(nt);
      offset.assign(nt + 1, 0);
    }
    const std::size_t b0 = n * t / nt, b1 = n * (t + 1) / nt;
    std::vector<std::uint32_t>& out = local_j[t];
    std::vector<std::uint32_t>& cand = local_cand[t];
    out.clear();
    // room for this range's share of the last list and a sixteenth, so that insert seldom doubles
    const std::size_t share = pairs.size() * (b1 - b0) / std::max<std::size_t>(n, 1);
    if (out.capacity() < share) out.reserve(share + share / 16);
    const double* pos = p.pos.data();
    const double* rad = p.radius.data();
    // the stencil's ranges, the same for every particle of a cell (the sort keeps them together)
    std::uint32_t lo[5], hi[5];
    int ranges = 0;
    std::size_t row_bound = 0;  // candidates in the rows 1..ranges-1
    std::int64_t stencil_cell = -1;
    for (std::size_t i = b0; i < b1; ++i) {
      const double* xi = &pos[3 * i];
      const double ri = rad[i];
      const std::size_t begin = out.size();
      const std::int64_t c = cell[i];
      if (c != stencil_cell) {
        stencil_cell = c;
        // grid axes (CellGrid::axis maps them to physical ones), axis 0 fastest
        const std::int64_t n0 = grid.n[0], c0 = c % n0, c1 = (c / n0) % grid.n[1],
                           c2 = c / (n0 * grid.n[1]);
        const std::int64_t d0_lo = c0 > 0 ? -1 : 0, d0_hi = c0 + 1 < n0 ? 1 : 0;
        ranges = 1;
        hi[0] = grid.start[c + 1 + d0_hi];
        row_bound = 0;
        for (const auto& o : kFwdRows) {
          const std::int64_t k2 = c2 + o[0], k1 = c1 + o[1];
          if (k2 >= grid.n[2] || k1 < 0 || k1 >= grid.n[1]) continue;
          const std::int64_t row = (k2 * grid.n[1] + k1) * n0 + c0;
          lo[ranges] = grid.start[row + d0_lo];
          hi[ranges] = grid.start[row + d0_hi + 1];
          row_bound += hi[ranges] - lo[ranges];
          ++ranges;
        }
      }
      lo[0] = static_cast<std::uint32_t>(i) + 1;  // the rest of i's own cell onwards
      const std::size_t bound = row_bound + (hi[0] - lo[0]);
      // Every candidate written, the count advanced only for those within the cut: no branch to
      // mispredict on the ~1 in 20 that is kept; the kept ones in the same order as before.
      if (cand.size() < bound) cand.resize(2 * bound);
      std::uint32_t* kept = cand.data();
      std::size_t nk = 0;
      for (int r = 0; r < ranges; ++r)
        for (std::uint32_t j = lo[r]; j < hi[r]; ++j) {
          const double dx = pos[3 * j] - xi[0], dy = pos[3 * j + 1] - xi[1],
                       dz = pos[3 * j + 2] - xi[2];
          const double cut = ri + rad[j] + pad;
          kept[nk] = j;
          nk += dx * dx + dy * dy + dz * dz < cut * cut ? 1 : 0;
        }
      out.insert(out.end(), kept, kept + nk);
      if (xstart[i + 1] > xstart[i]) {  // bonded partners beyond the cutoff
        for (std::uint32_t k = xstart[i]; k < xstart[i + 1]; ++k)
          if (std::find(out.begin() + begin, out.end(), xj[k]) == out.end()) out.push_back(xj[k]);
        std::sort(out.begin() + begin, out.end());
      }
      count[i] = static_cast<std::uint32_t>(out.size() - begin);
    }
#pragma omp barrier
#pragma omp single
    {
      for (int k = 0; k < nt; ++k) offset[k + 1] = offset[k] + local_j[k].size();
      pairs.first.resize(n + 1);
      pairs.first[0] = 0;
      for (std::size_t i = 0; i < n; ++i) pairs.first[i + 1] = pairs.first[i] + count[i];
      const std::size_t np = pairs.first[n];
      // sized in place: the capacity of the last list is reused (and grown by a sixteenth, not
      // doubled: resize_snug); every slot is written below
      resize_snug(pairs.i, np);
      resize_snug(pairs.j, np);
      resize_snug(pairs.roll, roll_on ? 3 * np : 0);
      resize_snug(pairs.bond, np);
      resize_snug(pairs.bonded, np);
      resize_snug(pairs.place, np);
      resize_snug(pairs.slot, np);
      resize_snug(pairs.second_slot, np);
      resize_snug(pairs.second_pos, np);
      resize_snug(pairs.second_pair, np);
      pairs.acc.resize(6 * n);
      if (params.track_energy) {
        pairs.e_fric.assign(np, 0.0);
        pairs.e_dash.assign(np, 0.0);
      } else {
        pairs.e_fric.clear();
        pairs.e_dash.clear();
      }
    }
    // each thread copies its own j range, fills i for its particles and starts its pairs with
    // no history (first touch by the thread that uses the range in the contact pass); step 5
    // then gives the pairs of the old list theirs
    std::copy(out.begin(), out.end(), pairs.j.begin() + static_cast<std::ptrdiff_t>(offset[t]));
    for (std::size_t i = b0; i < b1; ++i)
      std::fill(pairs.i.begin() + pairs.first[i], pairs.i.begin() + pairs.first[i + 1],
                static_cast<std::uint32_t>(i));
    const std::size_t q0 = pairs.first[b0], q1 = pairs.first[b1];
    std::fill(pairs.place.begin() + q0, pairs.place.begin() + q1, kNoPlace);
    std::fill(pairs.bond.begin() + q0, pairs.bond.begin() + q1, -1);
    std::fill(pairs.bonded.begin() + q0, pairs.bonded.begin() + q1, std::uint8_t{0});
    if (roll_on) std::fill(pairs.roll.begin() + 3 * q0, pairs.roll.begin() + 3 * q1, 0.0);
  }
  const std::size_t np = pairs.first[n];

  // 5. history carried over: each live pair of the old list (touching or bonded) finds itself
  // in the new one (its pieces' new indices; the smaller one's row, a few pairs, holds it) and
  // gives it its bond and the place of its history, which is then moved to the pair's new
  // place. The old list is in the order of its first pieces and the new one nearly so (the sort
  // moves few balls far), so this walks both nearly in order; each new pair is written by at
  // most one old pair (a pair is listed once). With no live history at all (the first build)
  // the pairs touching now take places too, so that the first contact pass does not start
  // every contact from its threads' small pools.
  const std::int64_t snp = static_cast<std::int64_t>(np);
  const std::uint32_t* new_index = S.new_index.data();
  const std::uint32_t* first = pairs.first.data();
  const std::uint32_t* pj = pairs.j.data();
  std::int64_t live_old = 0;
#pragma omp parallel for schedule(static) reduction(+ : live_old)
  for (std::int64_t oi = 0; oi < static_cast<std::int64_t>(old_rows); ++oi) {
    const std::uint32_t a = new_index[oi];
    for (std::uint32_t q = S.old_first[oi]; q < S.old_first[oi + 1]; ++q) {
      const std::int32_t bond = S.old_bond[q];
      const bool bond_intact = bond >= 0 && bonds[bond].state == 3;
      if (S.old_place[q] == kNoPlace && !bond_intact) continue;
      ++live_old;
      const std::uint32_t b = new_index[S.old_j[q]];
      const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
      for (std::uint32_t k = first[lo]; k < first[lo + 1]; ++k) {
        if (pj[k] != hi) continue;
        pairs.place[k] = S.old_place[q];
        pairs.bond[k] = bond;
        pairs.bonded[k] = bond_intact ? 1 : 0;
        if (roll_on && old_roll) std::copy_n(&S.old_roll[3 * q], 3, &pairs.roll[3 * k]);
        break;
      }
    }
  }
  constexpr std::uint32_t kTouchingNew = 0xffffffffu;  // no history, but touching now
  if (live_old == 0) {
#pragma omp parallel for schedule(static)
    for (std::int64_t q = 0; q < snp; ++q) {
      const std::uint32_t i = pairs.i[q], j = pairs.j[q];
      const double dx = p.pos[3 * j] - p.pos[3 * i], dy = p.pos[3 * j + 1] - p.pos[3 * i + 1],
                   dz = p.pos[3 * j + 2] - p.pos[3 * i + 2], rs = p.radius[i] + p.radius[j];
      if (dx * dx + dy * dy + dz * dz < rs * rs) pairs.place[q] = kTouchingNew;
    }
  }
  {
    // The history places laid out again in pair order, moved in place (cycle by cycle: no second
    // array), so that the contact pass reads them nearly in order; then room for a sixteenth
    // more contacts (PlaceArray::fill_pools grows it further when a pass needs more).
    PlaceArray& H = pairs.history;
    if (H.values.empty()) resize_snug(H.values, kPlaceSize);
    const std::size_t old_count = H.count();
    std::vector<std::uint32_t>& dest = S.place_dest;  // per old place: its new one (0: none)
    dest.assign(old_count, 0);
    std::vector<std::uint32_t>& fresh = S.place_fresh;  // new places with no history to move
    fresh.clear();
    std::uint32_t next = 1;
    for (std::size_t q = 0; q < np; ++q) {
      const std::uint32_t c = pairs.place[q];
      if (c == kNoPlace) continue;
      const std::uint32_t to = next++;
      if (c == kTouchingNew)
        fresh.push_back(to);
      else
        dest[c] = to;
      pairs.place[q] = to;
    }
    const std::size_t used = next, room = used + used / 16 + 64;
    if (H.count() < room) resize_snug(H.values, kPlaceSize * room);
    for (std::size_t c = 1; c < old_count; ++c) {
      if (dest[c] == 0 || dest[c] == c) continue;
      // the cycle (or chain) through c: each place's history goes to its new place, whose own
      // history, if it still has to move, is carried on
      double carry[kPlaceSize], held[kPlaceSize];
      std::copy_n(H.at(static_cast<std::uint32_t>(c)), kPlaceSize, carry);
      std::uint32_t to = dest[c];
      dest[c] = 0;
      for (;;) {
        const bool more = to < old_count && dest[to] != 0;
        if (more) std::copy_n(H.at(to), kPlaceSize, held);
        std::copy_n(carry, kPlaceSize, H.at(to));
        if (!more) break;
        std::copy_n(held, kPlaceSize, carry);
        const std::uint32_t after = dest[to];
        dest[to] = 0;
        to = after;
      }
    }
    for (std::uint32_t c : fresh) std::fill_n(H.at(c), kPlaceSize, 0.0);
    for (auto& pool : H.pools) pool.clear();
    H.spare.clear();
    for (std::size_t c = H.count(); c-- > used;) H.spare.push_back(static_cast<std::uint32_t>(c));
  }

  // 6. CSR of the pairs in which a particle is the second piece (fixed order for the gather)
  stable_bucket(
      np, n, [&](std::size_t q) { return pairs.j[q]; }, pairs.second_start, pairs.second_pos,
      S.bucket_counts);
#pragma omp parallel for schedule(static)
  for (std::int64_t q = 0; q < snp; ++q)
    pairs.second_pair[pairs.second_pos[q]] = static_cast<std::uint32_t>(q);
  // the slots laid out in the gather's order, every one zero until the contact pass writes it
  // (zeroed by the thread that gathers them)
  {
    PlaceArray& L = pairs.slots;
    std::uint32_t next = 1;
    for (std::size_t k = 0; k < np; ++k) {
      const std::uint32_t q = pairs.second_pair[k];
      const std::uint32_t c = pairs.place[q] != kNoPlace ? next++ : kNoPlace;
      pairs.slot[q] = c;
      pairs.second_slot[k] = c;
    }
    const std::size_t used = next, room = used + used / 16 + 64;
    resize_snug(L.values, kPlaceSize * room);
    double* v = L.values.data();
    const std::int64_t su = static_cast<std::int64_t>(used);
#pragma omp parallel for schedule(static)
    for (std::int64_t c = 0; c < su; ++c) std::fill_n(v + kPlaceSize * c, kPlaceSize, 0.0);
    for (auto& pool : L.pools) pool.clear();
    L.spare.clear();
    for (std::size_t c = room; c-- > used;) L.spare.push_back(static_cast<std::uint32_t>(c));
  }

  p.ref_pos = p.pos;
  build_wall_candidates(order);
  // A fixed step needs no estimate at every rebuild (the plate bench rebuilds every ~30 steps);
  // the first build still reports the critical step it is checked against.
  if (params.fixed_timestep_s <= 0 || !built_once) estimate_timestep();
  if (sleep_on_) derive_sleep_thresholds();
  need_rebuild = false;
  need_wall_refresh = false;
  slots_zeroed_ = true;
  built_once = true;
  ++stats.neighbour_rebuilds;
}

}  // namespace furrow::dem::detail
