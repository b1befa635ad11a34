add_executable(furrow main.cpp loop_report.cpp)
target_link_libraries(furrow PRIVATE furrow_spec CLI11::CLI11 nlohmann_json::nlohmann_json)
furrow_warnings(furrow)
