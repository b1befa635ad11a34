#include "loop_convert.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "furrow/loop/effects.h"
#include "furrow/spec/dataset.h"
#include "furrow/spec/expand.h"
#include "furrow/spec/spec_version.h"
#include "furrow/spec/validate.h"

namespace furrow::server {

namespace v1 = furrow::v1;
using furrow::spec::InvalidSpec;

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::string effect_registry_name(v1::Effect e) {
  const auto* row = scenarios::effect_by_proto_number(e);
  return row ? std::string(row->name) : std::string();
}

scenarios::Effects effects_from_proto(const v1::ModelOptions& model) {
  // The same meaning as the worker's conversion (worker/run_spec_convert.cpp): the effect table.
  scenarios::Effects fx;
  for (const auto& e : model.effects())
    if (const auto* row = scenarios::effect_by_proto_number(e.effect())) row->apply(fx, e.value());
  return fx;
}

void effects_to_proto(const scenarios::Effects& fx, v1::ModelOptions* model) {
  model->clear_effects();
  for (const auto& row : scenarios::effect_table()) {
    const auto value = row.value_in(fx);
    if (!value) continue;
    auto* s = model->add_effects();
    s->set_effect(static_cast<v1::Effect>(row.proto_number));
    s->set_value(*value);
  }
}

loop::LoopOptions loop_options(const v1::StudySpec& spec) {
  const auto& l = spec.loop();
  loop::LoopOptions o;
  for (int i = 0; i < l.candidates_size(); ++i) {
    const std::string name = effect_registry_name(l.candidates(i));
    const std::string field = "loop.candidates[" + std::to_string(i) + "]";
    if (name.empty()) throw InvalidSpec(field, field + ": unknown or unset effect");
    o.effects.push_back(name);
  }
  const int beds = l.replicate_seeds() == 0 ? 4 : l.replicate_seeds();
  if (beds < 3 || beds > 8) {
    throw InvalidSpec("loop.replicate_seeds",
                      "loop.replicate_seeds: " + std::to_string(l.replicate_seeds()) +
                          " beds per point; a loop study needs 3 .. 8 (the base seed and at least "
                          "two more for the model-noise estimate), 0 for the default 4");
  }
  o.replicates = beds - 1;
  const int sensitivity_beds = l.sensitivity_beds() == 0 ? 1 : l.sensitivity_beds();
  if (sensitivity_beds < 1 || sensitivity_beds > beds) {
    throw InvalidSpec("loop.sensitivity_beds",
                      "loop.sensitivity_beds: " + std::to_string(l.sensitivity_beds()) +
                          "; allowed 1 .. loop.replicate_seeds (" + std::to_string(beds) +
                          " here), 0 for the default 1");
  }
  o.sensitivity_seeds = sensitivity_beds;
  if (l.default_relative_uncertainty() != 0) {
    o.default_relative_uncertainty = l.default_relative_uncertainty();
  }
  // validate.cpp has checked 0 .. 3; 0 is proto3's unset, the default 1.
  o.max_effects = l.max_effects() == 0 ? 1 : l.max_effects();
  if (!l.design().empty()) {
    try {
      o.design = loop::parse_loop_design(l.design());
    } catch (const std::invalid_argument& e) {
      throw InvalidSpec("loop.design", std::string("loop.design: ") + e.what());
    }
  }
  o.base_seed = spec.seed();
  o.fidelity = furrow::spec::fidelity_name(spec.fidelity());
  if (l.confirm_fidelity() != v1::FIDELITY_UNSPECIFIED) {
    if (l.confirm_fidelity() == spec.fidelity())
      throw InvalidSpec("loop.confirm_fidelity",
                        "loop.confirm_fidelity: " + o.fidelity +
                            " is the study's own fidelity; give a finer one (or leave it unset)");
    o.confirm_fidelity = furrow::spec::fidelity_name(l.confirm_fidelity());
  }
  if (l.screen_fidelity() != v1::FIDELITY_UNSPECIFIED) {
    if (l.screen_fidelity() == spec.fidelity())
      throw InvalidSpec("loop.screen_fidelity",
                        "loop.screen_fidelity: " + o.fidelity +
                            " is the study's own fidelity; give a cheaper one (or leave it unset)");
    if (o.design != loop::LoopDesign::kSequential)
      throw InvalidSpec("loop.screen_fidelity",
                        "loop.screen_fidelity needs loop.design \"sequential\" (the full design "
                        "has no screen)");
    o.screen_fidelity = furrow::spec::fidelity_name(l.screen_fidelity());
  }
  if (l.screen_beds() < 0 || l.screen_beds() > beds)
    throw InvalidSpec("loop.screen_beds",
                      "loop.screen_beds: " + std::to_string(l.screen_beds()) +
                          "; allowed 0 .. loop.replicate_seeds (" + std::to_string(beds) +
                          " here), 0 for the default (every bed with a screen_fidelity, else 1)");
  o.screen_beds = l.screen_beds();
  o.profile_interval = l.profile_interval();
  o.base_effects = effects_from_proto(spec.model());
  return o;
}

v1::RunSpec run_spec_for(const v1::StudySpec& s, const v1::Dataset& d, const loop::SimRequest& r) {
  v1::RunSpec run;
  run.set_spec_version(furrow::spec::kSpecVersion);
  *run.mutable_soil() = furrow::spec::run_soil(s, d, r.point.soil);  // the point carries the row's
  // The confirmation's and the screen's runs ask for the loop's confirmation or screen fidelity
  // by name; all others run at the study's.
  auto asks_for = [&](v1::Fidelity f) {
    return f != v1::FIDELITY_UNSPECIFIED && r.fidelity == furrow::spec::fidelity_name(f);
  };
  run.set_fidelity(asks_for(s.loop().confirm_fidelity())  ? s.loop().confirm_fidelity()
                   : asks_for(s.loop().screen_fidelity()) ? s.loop().screen_fidelity()
                                                          : s.fidelity());
  run.set_seed(r.seed);
  *run.mutable_model() = s.model();
  effects_to_proto(r.effects, run.mutable_model());
  *run.mutable_measure() = s.measure();
  const std::string row_tool =
      r.row < static_cast<std::size_t>(d.rows_size()) ? d.rows(static_cast<int>(r.row)).tool() : "";
  *run.mutable_tool() = furrow::spec::tool_for_row(s, row_tool);
  auto* p = run.mutable_point();
  p->set_gang_angle_deg(r.point.gang_deg);
  p->set_tilt_angle_deg(r.point.tilt_deg);
  p->set_depth_m(r.point.depth_m);
  p->set_speed_m_s(r.point.speed_m_s);
  std::string label = "loop " + std::string(loop::purpose_name(r.purpose));
  if (!r.effect.empty()) label += " " + r.effect + "=" + fmt(r.parameter);
  label +=
      " row=" + std::to_string(r.row) + " tool=" + row_tool + " seed=" + std::to_string(r.seed);
  run.set_label(label);
  return run;
}

loop::Outputs outputs_from_summary(const v1::RunSummary& m) {
  loop::Outputs o;
  using loop::Output;
  if (m.has_draft_n()) o[Output::kDraft] = m.draft_n().mean();
  if (m.has_vertical_n()) o[Output::kVertical] = std::abs(m.vertical_n().mean());
  if (m.has_lateral_n()) o[Output::kLateral] = m.lateral_n().mean();
  auto set = [&](Output out, double v) {
    if (v != 0) o[out] = v;
  };
  set(Output::kThrowTotal, m.throw_total_m());
  set(Output::kThrowLeft, m.throw_left_m());
  set(Output::kThrowRight, m.throw_right_m());
  set(Output::kThrowHeight, m.throw_height_m());
  set(Output::kPeakTorque, m.peak_torque_nm());
  return o;
}

}  // namespace furrow::server
