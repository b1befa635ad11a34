#pragma once
// Text printed to a terminal by the CLI: whatever a stored name or note holds, what reaches the
// terminal is inert. Control characters (C0, DEL, C1: the ANSI / OSC escapes), bidirectional
// overrides and isolates, and bytes that are not valid UTF-8 are shown as visible escapes
// (\x1b, \u{202e}); printable UTF-8 passes unchanged. The server refuses such names at submit
// (spec/src/validate.cpp); this covers what older stores or other fields still hold.
#include <cstdint>
#include <cstdio>
#include <string>

namespace furrow::client {

inline std::string terminal_safe(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  auto hex = [&out](const char* fmt, unsigned v) {
    char b[16];
    std::snprintf(b, sizeof b, fmt, v);
    out += b;
  };
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    bool valid = len > 0 && i + static_cast<std::size_t>(len) <= s.size();
    std::uint32_t cp = valid && len > 1 ? (c & (0x7fu >> len)) : c;
    for (int k = 1; valid && k < len; ++k) {
      const auto d = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
      valid = (d >> 6) == 2;
      cp = (cp << 6) | (d & 0x3fu);
    }
    valid =
        valid && !((len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) ||
                   (len == 4 && cp < 0x10000) || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff));
    if (!valid) {
      hex("\\x%02x", c);
      ++i;
      continue;
    }
    const bool control = cp < 0x20 || (cp >= 0x7f && cp <= 0x9f);
    const bool bidi = cp == 0x061c || cp == 0x200e || cp == 0x200f ||
                      (cp >= 0x202a && cp <= 0x202e) || (cp >= 0x2066 && cp <= 0x2069);
    if (control && cp < 0x80)
      hex("\\x%02x", cp);
    else if (control || bidi)
      hex("\\u{%04x}", cp);
    else
      out.append(s, i, static_cast<std::size_t>(len));
    i += static_cast<std::size_t>(len);
  }
  return out;
}

}  // namespace furrow::client
