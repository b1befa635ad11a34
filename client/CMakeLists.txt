# The disturbance pictures and the report's plots (SVG, one plot kit: svg_plot.h) are a small
# library so unit tests can parse what the CLI draws.
add_library(furrow_client_pictures STATIC pictures.cpp svg_plot.cpp)
target_include_directories(furrow_client_pictures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(furrow_client_pictures PUBLIC furrow_proto)
furrow_warnings(furrow_client_pictures)

# main.cpp alone includes CLI11 (slow to compile); the commands are plain functions (commands.h).
add_executable(furrow main.cpp conn.cpp cli_text.cpp cmd_studies.cpp cmd_runs.cpp cmd_datasets.cpp
  cmd_loop.cpp cmd_workers.cpp report_html.cpp loop_report.cpp export.cpp history_csv.cpp)
target_link_libraries(furrow PRIVATE furrow_spec furrow_client_pictures CLI11::CLI11 nlohmann_json::nlohmann_json)
furrow_warnings(furrow)
