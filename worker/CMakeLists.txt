# furrow-worker: leases runs, runs them (the DEM scenarios, or the labelled synthetic test double
# with --runner=synthetic), streams histories back.
add_executable(furrow-worker main.cpp lease_session.cpp synthetic_runner.cpp scenario_runner.cpp
  run_spec_convert.cpp summary_pictures.cpp synthetic_pictures.cpp snapshot_upload.cpp)
target_include_directories(furrow-worker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(furrow-worker PRIVATE furrow_spec furrow_scenarios spdlog::spdlog CLI11::CLI11)
furrow_warnings(furrow-worker)
