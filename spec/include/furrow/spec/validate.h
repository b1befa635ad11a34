#pragma once
// Range checks for everything a client may send. Each check names the field (a dotted path such
// as `grid.depth_m[2]`) and the allowed range, so the server can answer INVALID_ARGUMENT with a
// message a user can act on. The server calls these before storing anything.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "furrow/scenarios/scenario.h"
#include "furrow/v1/dataset_service.pb.h"
#include "furrow/v1/spec.pb.h"

namespace furrow::spec {

// Thrown by the validate_* functions; what() is the whole message, field() the dotted path.
class InvalidSpec : public std::invalid_argument {
 public:
  InvalidSpec(std::string field, const std::string& message)
      : std::invalid_argument(message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// Limits that are policy rather than physics (docs/service.md).
inline constexpr std::int64_t kMaxParticles = 2'000'000;  // about 9x the study's 229,000
inline constexpr int kMaxRunsPerStudy = 10'000;
inline constexpr int kMaxAxisValues = 1'000;
inline constexpr std::int64_t kMaxStlBytes = 64LL << 20;
inline constexpr std::int64_t kMaxStlTriangles = 200'000;
// The largest gRPC message the server, the CLI and the workers exchange (gRPC's default is 4 MB,
// less than one allowed mesh): a 64 MiB STL in a study or a leased run, and the rest.
inline constexpr int kMaxMessageBytes = 80 << 20;

// A whole study. Dataset existence (validation/loop) is checked by the server, not here.
void validate_study(const furrow::v1::StudySpec& spec);
// One run, as expanded (or as a worker receives it).
void validate_run(const furrow::v1::RunSpec& run, const std::string& prefix = "run");
void validate_dataset(const furrow::v1::Dataset& dataset);

// Throws InvalidSpec when the message (or any sub-message) carries fields this build does not
// know: a client built against a newer or wrong contract must not have fields silently dropped.
void reject_unknown_fields(const google::protobuf::Message& message, const std::string& prefix);

// Throws InvalidSpec when `message` serialises to more than kMaxMessageBytes, naming its largest
// field (`what` + its path, e.g. "spec.tools[0].mesh.stl") and the limit: gRPC's own refusal
// ("Received message larger than max") names none. The CLI checks before it sends.
void check_message_size(const google::protobuf::Message& message, const std::string& what);

// Rough particle count of a bed: bin (or can) volume x packing fraction / sphere volume. The bed
// is the one the worker builds (to_scenario: the fidelity's bin and grain, then the overrides).
std::int64_t estimated_particles(const furrow::scenarios::Bed& bed);

// Checks that `stl` is a well-formed ASCII or binary STL; returns the triangle count.
std::int64_t check_stl(const std::string& stl, const std::string& field);

}  // namespace furrow::spec
