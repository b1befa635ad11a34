#pragma once
// Grid expansion: one StudySpec becomes the ordered list of self-contained RunSpecs the queue
// holds. The order is the study's index order (the first axis varies slowest).
#include <string>
#include <vector>

#include "furrow/v1/dataset_service.pb.h"
#include "furrow/v1/spec.pb.h"

namespace furrow::spec {

// `dataset` is required for validation and loop studies (their points come from its rows) and
// ignored otherwise. The loop's baseline stage is expanded here (every measured point at
// `loop.replicate_seeds` seeds); the loop's later stages are added by the loop orchestration.
std::vector<furrow::v1::RunSpec> expand(const furrow::v1::StudySpec& spec,
                                        const furrow::v1::Dataset* dataset = nullptr);

// The tool for a dataset row that names its tool as "disc", "vane" or a hoe preset: the study's
// own tool of that kind (so its geometry applies), else the preset. (The loop orchestration uses
// it for the loop's later stages.)
furrow::v1::Tool tool_for_row(const furrow::v1::StudySpec& spec, const std::string& name);

// Which operating-point axes a sweep varies ("gang_angle_deg", ...), in grid order.
std::vector<std::string> swept_axes(const furrow::v1::StudySpec& spec);

// "disc", "hoe", "blade", "vane", "mesh" (or "" when unset).
std::string tool_kind(const furrow::v1::Tool& tool);
// A short human name: the kind, plus the preset or mesh name where there is one.
std::string tool_name(const furrow::v1::Tool& tool);
// The fidelity as users write it: "mini", "test", "coarse", "medium", "paper".
std::string fidelity_name(furrow::v1::Fidelity fidelity);

}  // namespace furrow::spec
