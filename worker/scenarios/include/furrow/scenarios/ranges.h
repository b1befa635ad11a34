#pragma once
// The operating and tool ranges the scenarios accept, in one place: the scenarios' own checks
// (tools.cpp, hoe.cpp) and the run spec's validation (spec/src/validate.cpp) both read these, so
// a value the worker would refuse is refused at submit, with the same range in the message.
// Header only and free of the engine, so the contract's validation uses it without the DEM.
#include <sstream>
#include <string>

namespace furrow::scenarios::ranges {

struct Range {  // closed: lo <= v <= hi
  double lo, hi;
  bool contains(double v) const { return v >= lo && v <= hi; }
  // "in [lo, hi] unit", the words of every range error.
  std::string text(const char* unit) const {
    std::ostringstream s;
    s << "in [" << lo << ", " << hi << "] " << unit;
    return s.str();
  }
};

// The disc's operating point (tools.cpp place_disc).
inline constexpr Range kGangAngleDeg{-45, 45};
inline constexpr Range kTiltAngleDeg{-30, 30};
// A custom hoe opener (hoe.cpp build_opener); the presets lie inside.
inline constexpr Range kHoePointWidthM{0.002, 0.2};
inline constexpr Range kHoeRakeDeg{30, 90};
inline constexpr Range kHoePointHeightM{0.01, 0.5};
inline constexpr Range kHoeWingWidthM{0, 0.3};
inline constexpr Range kHoeWingSweepDeg{0, 75};
inline constexpr Range kHoeWingTiltDeg{0, 45};  // "tilted up" towards the trailing edge
// Effects::bond_radius_factor (the loop's registry and the run spec's validation): below 0.3 a
// bond is thinner than a third of a grain and the bonded soil barely holds; above 1.5 the bonds
// of neighbouring contacts overlap more than PFC's pb_rmul = 1 ever lets them.
inline constexpr Range kBondRadiusFactor{0.3, 1.5};

}  // namespace furrow::scenarios::ranges
