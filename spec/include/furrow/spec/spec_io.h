#pragma once
// StudySpec files as users write them: YAML or JSON with the proto's field names
// (snake_case or lowerCamel). Enum values may be written short and lower case ("sweep",
// "test", "rolling_resistance") or in full ("STUDY_KIND_SWEEP"). Unknown fields are an error.
// Dataset files (CSV): furrow/spec/dataset.h.
#include <string>
#include <string_view>

#include "furrow/v1/spec.pb.h"

namespace furrow::spec {

// Throws std::invalid_argument with a message naming the offending field or line.
furrow::v1::StudySpec parse_study(std::string_view text);
// Reads a file; a mesh tool may give `stl_file: path` (relative to the spec file) instead of
// base64 `stl` bytes.
furrow::v1::StudySpec parse_study_file(const std::string& path);

// Protobuf's JSON with the proto's field names (snake_case), enums by name, int64 as strings.
// with_defaults: also the fields at their default (zeros, empty lists, the first enum value), as
// the dashboard's pages read a message (proto-loader's `defaults`); unset messages stay absent.
std::string to_json(const google::protobuf::Message& message, bool pretty = true,
                    bool with_defaults = false);

}  // namespace furrow::spec
