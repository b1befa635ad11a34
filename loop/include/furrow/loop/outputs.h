#pragma once
// The measured outputs a loop can compare, named with their SI unit as in the dataset CSV.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace furrow::loop {

enum class Output : std::size_t {
  kDraft = 0,    // draft_n: resisting force along travel, N (positive)
  kVertical,     // vertical_n: magnitude of the vertical force, N
  kLateral,      // lateral_n: lateral force, N (sign as in the study)
  kThrowTotal,   // throw_total_m: lateral throw, both sides added, m
  kThrowLeft,    // throw_left_m, m
  kThrowRight,   // throw_right_m, m
  kThrowHeight,  // throw_height_m: vertical throw above the original surface, m
  kPeakTorque,   // peak_torque_nm: vane peak torque, N m
};
inline constexpr std::size_t kOutputCount = 8;

// "draft_n", ...; the names the CSV and the reports use.
std::string_view output_name(Output output);
// Throws std::invalid_argument listing the valid names.
Output output_from_name(std::string_view name);
// All names joined with ", " (for error messages and docs).
std::string output_names_joined();

// One simulation's outputs; an output the scenario does not produce stays empty.
struct Outputs {
  std::array<std::optional<double>, kOutputCount> values{};
  std::optional<double>& operator[](Output o) { return values[static_cast<std::size_t>(o)]; }
  const std::optional<double>& operator[](Output o) const {
    return values[static_cast<std::size_t>(o)];
  }
};

}  // namespace furrow::loop
