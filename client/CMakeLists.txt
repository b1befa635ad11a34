# The dashboard's page assets compiled in (embed_assets.cmake): `furrow report` and `furrow export`
# write the dashboard's own pages as standalone files, so the CLI, the report and the dashboard
# share one plotting (uPlot, from dashboard/node_modules: deploy/install-deps runs npm ci).
set(FURROW_DASHBOARD_PUBLIC ${PROJECT_SOURCE_DIR}/dashboard/public)
set(FURROW_UPLOT_DIST ${PROJECT_SOURCE_DIR}/dashboard/node_modules/uplot/dist)
if(NOT EXISTS ${FURROW_UPLOT_DIST}/uPlot.iife.min.js)
  message(FATAL_ERROR "dashboard/node_modules/uplot is missing: the CLI's report and export embed "
    "the dashboard's plotting (uPlot). Run deploy/install-deps (it runs npm ci in dashboard/).")
endif()
file(GLOB FURROW_DASHBOARD_ASSETS CONFIGURE_DEPENDS ${FURROW_DASHBOARD_PUBLIC}/*.html
  ${FURROW_DASHBOARD_PUBLIC}/js/*.js ${FURROW_DASHBOARD_PUBLIC}/style.css)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DPUBLIC=${FURROW_DASHBOARD_PUBLIC} -DUPLOT=${FURROW_UPLOT_DIST}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${FURROW_DASHBOARD_ASSETS} ${FURROW_UPLOT_DIST}/uPlot.iife.min.js
          ${FURROW_UPLOT_DIST}/uPlot.min.css ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the dashboard's pages and uPlot in the CLI")
add_library(furrow_standalone_page STATIC standalone_page.cpp ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cpp)
target_include_directories(furrow_standalone_page PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(furrow_standalone_page PUBLIC furrow_spec furrow_proto nlohmann_json::nlohmann_json)
furrow_warnings(furrow_standalone_page)

# main.cpp alone includes CLI11 (slow to compile); the commands are plain functions (commands.h).
add_executable(furrow main.cpp conn.cpp cli_text.cpp cmd_studies.cpp cmd_runs.cpp cmd_datasets.cpp
  cmd_loop.cpp cmd_workers.cpp report_html.cpp loop_report.cpp export.cpp history_csv.cpp)
target_link_libraries(furrow PRIVATE furrow_spec furrow_standalone_page CLI11::CLI11 nlohmann_json::nlohmann_json)
furrow_warnings(furrow)
