#pragma once
// StudySpec and Dataset files as users write them: YAML or JSON with the proto's field names
// (snake_case or lowerCamel). Enum values may be written short and lower case ("sweep",
// "test", "rolling_resistance") or in full ("STUDY_KIND_SWEEP"). Unknown fields are an error.
#include <string>
#include <string_view>

#include "furrow/v1/dataset_service.pb.h"
#include "furrow/v1/spec.pb.h"

namespace furrow::spec {

// Throws std::invalid_argument with a message naming the offending field or line.
furrow::v1::StudySpec parse_study(std::string_view text);
// Reads a file; a mesh tool may give `stl_file: path` (relative to the spec file) instead of
// base64 `stl` bytes.
furrow::v1::StudySpec parse_study_file(const std::string& path);

std::string to_json(const google::protobuf::Message& message, bool pretty = true);

// Datasets in CSV (docs/service.md): header
//   tool,gang_angle_deg,tilt_angle_deg,depth_m,speed_m_s,output,value,sd,standard_error,count
// one measurement per line; lines with the same tool and point form one row.
furrow::v1::Dataset parse_dataset_csv(std::string_view text);

}  // namespace furrow::spec
