// The compact contact state's free places (core/state.h, PlaceArray and Pairs): taken serially,
// or handed to the contact pass's threads in pools before each pass.
#include <algorithm>

#include "core/resize_snug.h"
#include "core/state.h"

namespace furrow::dem::detail {

void PlaceArray::grow_spare(std::size_t more) {
  if (values.empty()) resize_snug(values, kPlaceSize);  // place 0, the zero place
  const std::size_t first = count();
  resize_snug(values, values.size() + kPlaceSize * more);
  for (std::size_t k = more; k-- > 0;)  // the low ones at the back, taken first
    spare.push_back(static_cast<std::uint32_t>(first + k));
}

std::uint32_t PlaceArray::take_serial() {
  if (spare.empty()) grow_spare(std::max<std::size_t>(64, count() / 64));
  const std::uint32_t c = spare.back();
  spare.pop_back();
  std::fill_n(at(c), kPlaceSize, 0.0);
  return c;
}

void PlaceArray::fill_pools(int nt, std::size_t reserve) {
  const std::size_t threads = static_cast<std::size_t>(nt);
  for (std::size_t t = threads; t < pools.size(); ++t) {
    spare.insert(spare.end(), pools[t].begin(), pools[t].end());
    pools[t].clear();
  }
  pools.resize(threads);
  std::size_t need = 0;
  for (auto& pool : pools) {
    while (pool.size() > 4 * reserve) {  // a thread that freed many gives them back
      spare.push_back(pool.back());
      pool.pop_back();
    }
    need += pool.size() < reserve ? reserve - pool.size() : 0;
  }
  if (spare.size() < need) grow_spare(need - spare.size() + need / 2);
  for (auto& pool : pools)
    while (pool.size() < reserve) {
      pool.push_back(spare.back());
      spare.pop_back();
    }
}

void Pairs::take_places_serial(std::size_t q) {
  place[q] = history.take_serial();
  slot[q] = slots.take_serial();
  second_slot[second_pos[q]] = slot[q];
}

void Pairs::fill_pools(int nt) {
  // a 64th of each thread's share of the list, far more than start touching in one step (the
  // pass's overflow is the fallback)
  const std::size_t reserve = 64 + size() / (64 * static_cast<std::size_t>(nt));
  history.fill_pools(nt, reserve);
  slots.fill_pools(nt, reserve);
  overflow_pair.resize(static_cast<std::size_t>(nt));
  overflow_values.resize(static_cast<std::size_t>(nt));
}

}  // namespace furrow::dem::detail
