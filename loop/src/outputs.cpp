#include "furrow/loop/outputs.h"

#include <stdexcept>

#include "furrow/loop/report.h"
#include "furrow/loop/sim_request.h"

namespace furrow::loop {
namespace {
constexpr std::array<std::string_view, kOutputCount> kOutputNames{
    "draft_n",      "vertical_n",    "lateral_n",      "throw_total_m",
    "throw_left_m", "throw_right_m", "throw_height_m", "peak_torque_nm"};
}

std::string_view output_name(Output output) {
  return kOutputNames.at(static_cast<std::size_t>(output));
}

std::string output_names_joined() {
  std::string s;
  for (auto n : kOutputNames) {
    if (!s.empty()) s += ", ";
    s += n;
  }
  return s;
}

Output output_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kOutputCount; ++i) {
    if (kOutputNames[i] == name) return static_cast<Output>(i);
  }
  throw std::invalid_argument("unknown output '" + std::string(name) +
                              "'; valid outputs: " + output_names_joined());
}

std::string_view purpose_name(Purpose purpose) {
  switch (purpose) {
    case Purpose::kBaseline:
      return "baseline";
    case Purpose::kReplicate:
      return "replicate";
    case Purpose::kSensitivityRef:
      return "sensitivity_reference";
    case Purpose::kSensitivityStep1:
      return "sensitivity_step1";
    case Purpose::kSensitivityStep2:
      return "sensitivity_step2";
    case Purpose::kFitIteration:
      return "fit_iteration";
    case Purpose::kFinal:
      return "final";
    case Purpose::kScreen:
      return "screen";
    case Purpose::kConfirm:
      return "confirm";
    case Purpose::kProfile:
      return "profile";
  }
  return "?";
}

std::string_view verdict_name(Verdict v) {
  switch (v) {
    case Verdict::kNoSignificantResidual:
      return "no_significant_residual";
    case Verdict::kExplained:
      return "explained";
    case Verdict::kAmbiguous:
      return "ambiguous";
    case Verdict::kUnexplained:
      return "unexplained";
    case Verdict::kNotConfirmed:
      return "not_confirmed";
  }
  return "?";
}

}  // namespace furrow::loop
