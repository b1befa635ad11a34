#pragma once

namespace furrow::spec {
// The StudySpec / RunSpec version this build writes; older versions stay readable.
inline constexpr int kSpecVersion = 1;
}  // namespace furrow::spec
