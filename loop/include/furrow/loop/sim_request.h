#pragma once
// One simulation the loop asks for, and its answer. The server runs each as an ordinary run
// through its queue (so every piece of evidence is an auditable run in the store); the local
// driver calls a function for each.
#include <cstdint>
#include <string>
#include <string_view>

#include "furrow/loop/dataset.h"
#include "furrow/loop/outputs.h"
#include "furrow/scenarios/effects.h"

namespace furrow::loop {

enum class Purpose {
  kBaseline,          // current model, the common bed seed
  kReplicate,         // current model, another bed seed (model noise)
  kSensitivityRef,    // a switch effect switched on at its reference value (common seed)
  kSensitivityStep1,  // effect parameter at reference + step (common seed)
  kSensitivityStep2,  // effect parameter at reference + 2 step (linearity check)
  kFitIteration,      // Gauss-Newton iterate of the chosen effect (common seed)
  kFinal,             // fitted model, every seed, every point
  kScreen,            // sequential design: one probe at a design point, on a rotating bed
  kConfirm,           // the baseline and the fitted model at the confirmation fidelity
  kProfile,           // the fitted effect at two more values, every seed (profile_interval)
};
std::string_view purpose_name(Purpose purpose);

struct SimRequest {
  std::uint64_t id = 0;  // unique within one planner
  Purpose purpose = Purpose::kBaseline;
  std::string effect;          // registry name; empty for the baseline model
  double parameter = 0;        // the effect's parameter (meaningless when effect is empty)
  scenarios::Effects effects;  // all candidate effects, neutral except `effect`
  // Rows that share an operating point share its runs: point_index numbers the distinct points;
  // row and sub_point name the first row (and its point) that uses it, for labels.
  std::size_t point_index = 0;
  std::size_t row = 0;
  std::size_t sub_point = 0;
  PointSpec point;
  std::uint64_t seed = 1;  // bed seed
  int iteration = 0;       // fit iteration (kFitIteration), sensitivity round otherwise
  std::string fidelity;    // the fidelity every run of this loop uses
};

struct SimResult {
  std::uint64_t request_id = 0;
  Outputs outputs;
};

}  // namespace furrow::loop
