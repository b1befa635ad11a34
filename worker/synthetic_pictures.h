#pragma once
// TEST DOUBLE pieces of the synthetic runner: a small made-up particle bed "disturbed" along a
// straight furrow, so the service tests exercise the real picture and snapshot paths (top-view
// raster, profiles, VTK upload and export) without any physics. Not a model of soil.
#include <string>

#include "furrow/v1/results.pb.h"
#include "furrow/v1/spec.pb.h"

namespace furrow::worker {

struct SyntheticArtefacts {
  std::string snapshot_vtp;  // VTK XML PolyData of the made-up final state (when snapshots)
  int particles = 0;
};

// Fills the summary's picture fields from the made-up bed; returns the snapshot when the spec's
// MeasureSpec.snapshots is set.
SyntheticArtefacts synthetic_artefacts(const v1::RunSpec& spec, v1::RunSummary& summary);

}  // namespace furrow::worker
