#pragma once
// The dashboard's page assets compiled into the CLI (client/embed_assets.cmake generates the
// definition from dashboard/public and uPlot's dist at build time), keyed by the path a page
// loads them from: "study.html", "/static/js/plot.js", "/vendor/uplot/uPlot.iife.min.js".
#include <string_view>

namespace furrow::client {

// Throws std::invalid_argument naming the path when it is not embedded.
std::string_view dashboard_asset(std::string_view path);

}  // namespace furrow::client
