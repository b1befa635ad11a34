#pragma once
// Sizing the engine's large arrays without the standard library's doubling.
#include <cstddef>

namespace furrow::dem::detail {

// v.resize(n), but when v must grow it reserves n plus a sixteenth instead of letting resize
// double the capacity. The Verlet list grows by a fraction of a per cent between rebuilds, and
// the first such growth had doubled every pair array for the rest of the run: 4.4 pairs a
// particle held in room for 8.8 (the small plate, 25 December; bench/engine/README.md).
template <class V>
void resize_snug(V& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(n + n / 16);
  v.resize(n);
}

}  // namespace furrow::dem::detail
