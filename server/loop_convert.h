#pragma once
// The translations between the service's protos and the loop library's plain types
// (docs/service.md "Loop studies"): the stored proto Dataset -> loop::Dataset, a LoopSpec ->
// loop::LoopOptions, a loop::SimRequest -> an ordinary RunSpec for the queue (its effects in
// ModelOptions.effects), and a RunSummary -> loop::Outputs (the same mapping as the loop's
// outputs_from for a scenario result).
#include <string>

#include "furrow/loop/planner.h"
#include "furrow/v1/dataset_service.pb.h"
#include "furrow/v1/results.pb.h"
#include "furrow/v1/spec.pb.h"

namespace furrow::server {

// The registry name of a proto Effect ("rolling_resistance", "tool_friction", ...).
std::string effect_registry_name(furrow::v1::Effect effect);

// The study's effects (ModelOptions.effects) as the scenario struct (neutral where not given).
scenarios::Effects effects_from_proto(const furrow::v1::ModelOptions& model);
// Every effect that differs from neutral, as ModelOptions.effects (replacing what was there).
void effects_to_proto(const scenarios::Effects& effects, furrow::v1::ModelOptions* model);

// Options of a loop study: candidates (empty = the registry), beds per point
// (loop.replicate_seeds, 0 = 4: LoopOptions.replicates = beds - 1), beds of the sensitivity
// probes and fit iterations (loop.sensitivity_beds, 0 = 1, at most the beds), default relative
// uncertainty (0 = 0.1), fidelity and base seed from the StudySpec, base effects from its
// ModelOptions. Throws furrow::spec::InvalidSpec naming the field and its allowed range for a
// value this server cannot run (replicate_seeds 1 or 2; sensitivity_beds above the beds).
// max_effects (0 = 1) goes to LoopOptions::max_effects, design ("" = full) to LoopOptions::design
// (an unknown name: InvalidSpec naming loop.design), confirm_fidelity (unset = none; the study's
// own: InvalidSpec naming loop.confirm_fidelity) to LoopOptions::confirm_fidelity,
// screen_fidelity likewise (the study's own, or set without design "sequential": InvalidSpec
// naming loop.screen_fidelity) to LoopOptions::screen_fidelity, screen_beds (0 .. the beds, else
// InvalidSpec naming loop.screen_beds) to LoopOptions::screen_beds, profile_interval to
// LoopOptions::profile_interval.
loop::LoopOptions loop_options(const furrow::v1::StudySpec& spec);

// The queue's RunSpec for one loop request: the study's soil, model, measure and fidelity, the
// dataset row's tool and operating point, the request's bed seed and effects.
furrow::v1::RunSpec run_spec_for(const furrow::v1::StudySpec& spec,
                                 const furrow::v1::Dataset& dataset, const loop::SimRequest& r);

// A stored summary as the loop's outputs: mean forces (vertical as a magnitude), throws and vane
// peak torque. proto3 cannot tell an unset double from 0, so a throw or torque of exactly 0 counts
// as "not produced" (no DEM run gives exactly 0 for a produced one).
loop::Outputs outputs_from_summary(const furrow::v1::RunSummary& summary);

}  // namespace furrow::server
