#pragma once
// The run cache's key (docs/service.md, "Run reuse"): what makes two runs the same simulation.
// A run is its RunSpec (self-contained: soil, tool, point, fidelity, seed, model, measure) and
// the engine that runs it; the same spec and seed give bit-identical results on any worker
// (docs/ARCHITECTURE.md), so a stored result with the same canonical spec and model version is
// the result the run would produce.
#include <string>
#include <string_view>

#include "furrow/v1/spec.pb.h"

namespace furrow::server {

// The spec with what does not change the simulation cleared (the label, a mesh's display name)
// and what is spelled two ways written one way (spec_version 0 is the current version).
furrow::v1::RunSpec canonical_run_spec(const furrow::v1::RunSpec& spec);

// The canonical spec serialized deterministically: two runs are the same simulation when these
// bytes (and the model version) are equal.
std::string canonical_run_bytes(const furrow::v1::RunSpec& spec);

// The digest of canonical_run_bytes(spec) and `model_version`, 16 hex digits (the project's one
// content hash, furrow/dem/content_hash.h): the indexed column runs.run_key. A run is keyed at
// insertion with the version expected to run it (StoreOptions::model_version) and re-keyed when
// it succeeds with the version its summary names. A hash can collide, so a match is confirmed by
// comparing canonical_run_bytes before a result is reused.
std::string run_key(const furrow::v1::RunSpec& spec, std::string_view model_version);

}  // namespace furrow::server
