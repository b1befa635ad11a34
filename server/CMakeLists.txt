# furrow-server: gRPC services over a SQLite store. No OpenMP here: the server starts workers
# with posix_spawn, and a forked OpenMP runtime would hang.
add_library(furrow_server_core STATIC
  db.cpp
  sql_states.cpp
  schema.cpp
  store.cpp
  run_key.cpp
  run_cache.cpp
  scheduler.cpp
  analysis.cpp
  analysis_validation.cpp
  loop_convert.cpp
  loop_orchestrator.cpp
  hub.cpp
  auth.cpp
  study_service.cpp
  dataset_service.cpp
  worker_service.cpp
  worker_registry.cpp
  workers_service.cpp
  local_workers.cpp
  snapshot_store.cpp
  snapshot_service.cpp)
target_include_directories(furrow_server_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(furrow_server_core PUBLIC furrow_spec furrow_loop furrow_model_version SQLite::SQLite3 spdlog::spdlog
  nlohmann_json::nlohmann_json)
furrow_warnings(furrow_server_core)

add_executable(furrow-server main.cpp)
target_link_libraries(furrow-server PRIVATE furrow_server_core CLI11::CLI11 gRPC::grpc++_reflection)
furrow_warnings(furrow-server)
