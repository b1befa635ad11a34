#pragma once
// Stable counting sort of items into buckets, in parallel, with the same result for any thread
// count: items 0..m-1 each go to bucket key(q) (or nowhere, kNoBucket), a bucket's items keep
// their increasing order. The rebuild uses it to transpose the pair list (pairs by their second
// piece, live history by stable id); serial, those passes were most of a rebuild's time.
#include <omp.h>

#include <cstdint>
#include <vector>

#include "core/resize_snug.h"

namespace furrow::dem::detail {

inline constexpr std::uint32_t kNoBucket = 0xffffffffu;

// On return start[k]..start[k+1] is bucket k's range and pos[q] item q's place in it (pos of a
// skipped item is kNoBucket). `counts` is scratch (threads x buckets).
template <class Key>
void stable_bucket(std::size_t m, std::size_t buckets, const Key& key,
                   std::vector<std::uint32_t>& start, std::vector<std::uint32_t>& pos,
                   std::vector<std::uint32_t>& counts) {
  start.assign(buckets + 1, 0);
  resize_snug(pos, m);
#pragma omp parallel
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
#pragma omp single
    counts.assign(static_cast<std::size_t>(nt) * buckets, 0);
    std::uint32_t* mine = counts.data() + static_cast<std::size_t>(t) * buckets;
    const std::size_t q0 = m * t / nt, q1 = m * (t + 1) / nt;
    for (std::size_t q = q0; q < q1; ++q) {
      const std::uint32_t k = key(q);
      if (k != kNoBucket) ++mine[k];
    }
#pragma omp barrier
    // per bucket: the total, and each thread's first place relative to the bucket's start
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < static_cast<std::int64_t>(buckets); ++k) {
      std::uint32_t sum = 0;
      for (int u = 0; u < nt; ++u) {
        std::uint32_t& c = counts[static_cast<std::size_t>(u) * buckets + k];
        const std::uint32_t here = c;
        c = sum;
        sum += here;
      }
      start[k + 1] = sum;
    }
#pragma omp single
    for (std::size_t k = 0; k < buckets; ++k) start[k + 1] += start[k];
    for (std::size_t q = q0; q < q1; ++q) {
      const std::uint32_t k = key(q);
      pos[q] = k == kNoBucket ? kNoBucket : start[k] + mine[k]++;
    }
  }
}

}  // namespace furrow::dem::detail
