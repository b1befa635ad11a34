#pragma once
// Escaping for text and attribute values in the CLI's HTML and SVG output (one rule for the report,
// the pictures and the loop section, so a study name with a quote cannot break an attribute).
#include <string>

namespace furrow::client {

inline std::string esc(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else if (c == '\'')
      o += "&#39;";
    else
      o += c;
  }
  return o;
}

}  // namespace furrow::client
