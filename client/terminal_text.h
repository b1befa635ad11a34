#pragma once
// Text printed to a terminal by the CLI: whatever a stored name or note holds, what reaches the
// terminal is inert. Control characters (C0, DEL, C1: the ANSI / OSC escapes), bidirectional
// overrides and isolates, and bytes that are not valid UTF-8 are shown as visible escapes
// (\x1b, \u{202e}); printable UTF-8 passes unchanged. The server refuses such names at submit
// (spec/src/validate.cpp); this covers what older stores or other fields still hold. Both decode
// and classify with furrow/spec/text.h.
#include <cstdint>
#include <cstdio>
#include <string>

#include "furrow/spec/text.h"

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
    const spec::text::CodePoint c = spec::text::decode_utf8(s, i);
    if (c.length == 0) {  // not valid UTF-8: the byte, escaped
      hex("\\x%02x", static_cast<unsigned char>(s[i]));
      ++i;
      continue;
    }
    const std::uint32_t cp = c.value;
    const bool control = spec::text::is_control(cp);
    if (control && cp < 0x80)
      hex("\\x%02x", cp);
    else if (control || spec::text::is_bidi_control(cp))
      hex("\\u{%04x}", cp);
    else
      out.append(s, i, static_cast<std::size_t>(c.length));
    i += static_cast<std::size_t>(c.length);
  }
  return out;
}

}  // namespace furrow::client
