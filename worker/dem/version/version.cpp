#include "furrow/dem/version.h"

namespace furrow::dem {
std::string_view model_version() { return FURROW_MODEL_VERSION; }
}  // namespace furrow::dem
