# Service tests: furrow_spec and hub unit tests, and integration tests that start real
# furrow-server and furrow-worker processes on loopback. The workers use the synthetic test
# runner (a deterministic made-up force history), so these tests do not depend on the physics.
furrow_test(NAME spec_test LABEL unit SOURCES spec_test.cpp LIBS furrow_spec furrow_scenario_ranges)
furrow_test(NAME hub_test LABEL unit SOURCES hub_test.cpp LIBS furrow_server_core)
furrow_test(NAME analysis_test LABEL unit SOURCES analysis_test.cpp LIBS furrow_server_core)
furrow_test(NAME sql_states_test LABEL unit SOURCES sql_states_test.cpp LIBS furrow_server_core)
# The run cache at the store: its key and the schema migration that added it (no processes).
furrow_test(NAME service_run_cache_test LABEL service SOURCES run_cache_test.cpp
  LIBS furrow_server_core SQLite::SQLite3)
# The worker's spec conversion, compiled in (the worker has no library of its own).
furrow_test(NAME run_spec_convert_test LABEL unit SOURCES run_spec_convert_test.cpp
  ${PROJECT_SOURCE_DIR}/worker/run_spec_convert.cpp ${PROJECT_SOURCE_DIR}/worker/summary_pictures.cpp
  LIBS furrow_spec furrow_scenarios)
target_include_directories(run_spec_convert_test PRIVATE ${PROJECT_SOURCE_DIR}/worker)

set(FURROW_SERVICE_BINARIES furrow-server furrow-worker furrow)
foreach(t sweep_test crash_test protocol_test run_reuse_test)
  furrow_test(NAME service_${t} LABEL service SOURCES ${t}.cpp
    LIBS furrow_proto furrow_spec SQLite::SQLite3 TIMEOUT 120)
  add_dependencies(service_${t} ${FURROW_SERVICE_BINARIES})
endforeach()

# Loop and validation studies through the service (the synthetic runner's effect response,
# worker/synthetic_response.h, computed in-process for the reference planner).
furrow_test(NAME service_loop_test LABEL service SOURCES loop_service_test.cpp
  LIBS furrow_server_core furrow_proto SQLite::SQLite3 TIMEOUT 180)
target_include_directories(service_loop_test PRIVATE ${PROJECT_SOURCE_DIR}/worker)
add_dependencies(service_loop_test ${FURROW_SERVICE_BINARIES})
