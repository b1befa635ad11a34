# What server, worker and client share: the generated contract plus spec validation,
# grid expansion and the YAML/JSON/CSV readers.
add_library(furrow_spec STATIC
  src/spec_version.cpp
  src/validate.cpp
  src/expand.cpp
  src/spec_io.cpp
  src/dataset.cpp
  src/run_to_scenario.cpp)
target_include_directories(furrow_spec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The dataset reader is the loop's (furrow/spec/dataset.h): furrow_loop is pure C++ and Eigen.
# The run's builder and the submit-time fit check are the scenarios' set-up (engine-free).
target_link_libraries(furrow_spec PUBLIC furrow_proto furrow_loop furrow_scenario_setup PRIVATE yaml-cpp
  nlohmann_json::nlohmann_json)
furrow_warnings(furrow_spec)
