#include "furrow/spec/spec_version.h"

#include "furrow/v1/spec.pb.h"

namespace furrow::spec {
static_assert(kSpecVersion >= 1);
}  // namespace furrow::spec
