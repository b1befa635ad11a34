#pragma once
// What the loop tests compare between two loops on the same data: the simulations a loop ran and
// its outcome (verdict and the effects it added, by name).
#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

#include "furrow/loop/report.h"

namespace furrow::loop::testing {

inline int simulations(const LoopReport& r) {
  return std::accumulate(r.simulations.begin(), r.simulations.end(), 0,
                         [](int s, const auto& kv) { return s + kv.second; });
}

// A loop's outcome: its verdict and the effects it added, by name.
inline std::string outcome(const LoopReport& r) {
  std::vector<std::string> names;
  for (const auto& a : added_effects(r)) names.push_back(a.name);
  std::sort(names.begin(), names.end());
  std::string s(verdict_name(r.verdict));
  for (const auto& n : names) s += " " + n;
  return s;
}

}  // namespace furrow::loop::testing
