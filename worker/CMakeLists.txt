# furrow-worker: leases runs, runs them, streams histories back. The DEM runner needs the
# proto <-> scenario conversion (run_spec_convert.cpp, owned by the integration); a build without
# it still links and fails every real run with a clear error.
set(FURROW_WORKER_SOURCES main.cpp lease_session.cpp synthetic_runner.cpp scenario_runner.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/run_spec_convert.cpp)
  list(APPEND FURROW_WORKER_SOURCES run_spec_convert.cpp)
endif()
add_executable(furrow-worker ${FURROW_WORKER_SOURCES})
target_include_directories(furrow-worker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(furrow-worker PRIVATE furrow_spec furrow_scenarios spdlog::spdlog CLI11::CLI11)
furrow_warnings(furrow-worker)
