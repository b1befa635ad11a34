#pragma once
// Windowed statistics of an autocorrelated force series (PHYSICS.md section 8): mean and SD
// of the samples, and the standard error from block averages, SE = SD(block means)/sqrt(N).
#include <span>

#include "furrow/scenarios/scenario.h"

namespace furrow::scenarios {

// `blocks` equal consecutive blocks (the last samples that do not fill a block are dropped
// for the SE only). With fewer than 2 blocks the SE is the naive SD/sqrt(n) (marked by
// Stat::blocks = 1). An empty series gives a zero Stat with blocks = 0.
Stat block_stat(std::span<const double> values, int blocks = 10);

}  // namespace furrow::scenarios
