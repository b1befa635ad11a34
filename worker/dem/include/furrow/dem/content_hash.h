#pragma once
// The project's one content hash: 64-bit FNV-1a over bytes, written as 16 hex digits. It keys
// the bed cache (furrow::scenarios::bed_hash) and the server's run cache (server/run_key.h).
// Not collision-proof: each user compares the content itself where a collision would matter
// (the run cache checks the canonical spec bytes of every candidate it finds by the hash).
// Header only and plain C++, so the server uses it without linking the engine.
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace furrow::dem {

inline std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

inline std::string fnv1a64_hex(std::string_view bytes) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a64(bytes)));
  return buf;
}

}  // namespace furrow::dem
