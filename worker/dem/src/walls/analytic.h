#pragma once
// Shared helpers for the analytic walls.
#include <limits>
#include <stdexcept>
#include <string>

#include "furrow/dem/wall.h"

namespace furrow::dem::detail {

inline void require_positive(double v, const char* field) {
  if (!(v > 0) || v == std::numeric_limits<double>::infinity())
    throw std::invalid_argument(std::string(field) + " must be a finite value > 0 (m), got " +
                                std::to_string(v));
}

constexpr double kHuge = 1e30;  // bounds of unbounded walls (m)

}  // namespace furrow::dem::detail
