add_executable(furrow-server main.cpp)
target_link_libraries(furrow-server PRIVATE furrow_spec spdlog::spdlog)
furrow_warnings(furrow-server)
