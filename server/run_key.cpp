#include "run_key.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include "furrow/dem/content_hash.h"
#include "furrow/spec/spec_version.h"

namespace furrow::server {

furrow::v1::RunSpec canonical_run_spec(const furrow::v1::RunSpec& spec) {
  furrow::v1::RunSpec c = spec;
  // A name for people: the same simulation under another label (another study's grid, a loop
  // purpose) is still the same simulation.
  c.clear_label();
  // The mesh's name only labels messages; its bytes and unit are the geometry.
  if (c.tool().has_mesh()) c.mutable_tool()->mutable_mesh()->clear_name();
  // Validation accepts 0 for the current contract version (spec/src/validate.cpp).
  if (c.spec_version() == 0) c.set_spec_version(furrow::spec::kSpecVersion);
  return c;
}

std::string canonical_run_bytes(const furrow::v1::RunSpec& spec) {
  const furrow::v1::RunSpec c = canonical_run_spec(spec);
  std::string out;
  {
    // Deterministic: the same message gives the same bytes in every build (field order; maps,
    // should the contract ever gain one, sorted).
    google::protobuf::io::StringOutputStream stream(&out);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    c.SerializeToCodedStream(&coded);
  }
  return out;
}

std::string run_key(const furrow::v1::RunSpec& spec, std::string_view model_version) {
  std::string bytes = canonical_run_bytes(spec);
  // The key names the engine too, so the runs of a new model version are keyed apart from the
  // old ones (the reuse also checks the stored summary's model_version, and the spec bytes).
  bytes += '\0';
  bytes += model_version;
  return furrow::dem::fnv1a64_hex(bytes);
}

}  // namespace furrow::server
