#pragma once
// What a standalone file of the CLI (`furrow report`, `furrow export`'s run.html) carries:
// window.FURROW_EMBED, parsed back (client/standalone_page.h).
#include <nlohmann/json.hpp>
#include <string>

namespace furrow::test {

// Empty when the file has no embed.
inline nlohmann::json standalone_embed(const std::string& html) {
  const std::string open = "window.FURROW_EMBED = ", close = ";</script>";
  const auto a = html.find(open);
  if (a == std::string::npos) return {};
  const auto b = html.find(close, a);
  if (b == std::string::npos) return {};
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

}  // namespace furrow::test
