#pragma once
// Names people read (studies, datasets, meshes) as the contract and the CLI see them, in one
// place: the server refuses what these find at submit (validate.cpp check_text) and the CLI shows
// it as visible escapes (client/terminal_text.h), so the two cannot disagree on what a valid
// character or a dangerous one is. Header only: the CLI's test uses it without the library.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace furrow::spec::text {

// The code point at s[i] and its length in bytes; length 0 when the bytes there are not valid
// UTF-8 (a bad lead byte, a sequence cut short, a bad continuation byte, an overlong form, a
// surrogate, or beyond U+10FFFF).
struct CodePoint {
  std::uint32_t value = 0;
  int length = 0;
};

inline CodePoint decode_utf8(std::string_view s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  const int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
  if (len == 0 || i + static_cast<std::size_t>(len) > s.size()) return {};
  std::uint32_t cp = len == 1 ? c : (c & (0x7fu >> len));
  for (int k = 1; k < len; ++k) {
    const auto d = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
    if ((d >> 6) != 2) return {};
    cp = (cp << 6) | (d & 0x3fu);
  }
  const bool invalid = (len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) ||
                       (len == 4 && cp < 0x10000) || cp > 0x10ffff ||
                       (cp >= 0xd800 && cp <= 0xdfff);
  return invalid ? CodePoint{} : CodePoint{cp, len};
}

// C0 controls, DEL and C1 controls: the ANSI and OSC escapes live here.
inline bool is_control(std::uint32_t cp) { return cp < 0x20 || (cp >= 0x7f && cp <= 0x9f); }

// Bidirectional marks, overrides and isolates: they let a name reorder what is printed after it.
inline bool is_bidi_control(std::uint32_t cp) {
  return cp == 0x061c || cp == 0x200e || cp == 0x200f || (cp >= 0x202a && cp <= 0x202e) ||
         (cp >= 0x2066 && cp <= 0x2069);
}

}  // namespace furrow::spec::text
