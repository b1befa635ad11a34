add_executable(furrow-worker main.cpp)
target_link_libraries(furrow-worker PRIVATE furrow_spec furrow_scenarios spdlog::spdlog)
furrow_warnings(furrow-worker)
