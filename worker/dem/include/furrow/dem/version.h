#pragma once
#include <string_view>

namespace furrow::dem {
// The model version stamped on every result ("furrow-MAJOR.MINOR.PATCH"); set by CMake.
std::string_view model_version();
}  // namespace furrow::dem
