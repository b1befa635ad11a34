# The loop's simulations through furrow's scenarios (links the engine; for the worker, the local
# driver and the loop-label tests, not for the server process).
add_library(furrow_loop_scenarios STATIC src/scenario_simulator.cpp src/run_cache.cpp)
target_include_directories(furrow_loop_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(furrow_loop_scenarios PUBLIC furrow_loop furrow_scenarios)
furrow_warnings(furrow_loop_scenarios)

add_executable(furrow_loop_run src/loop_run_main.cpp)
target_link_libraries(furrow_loop_run PRIVATE furrow_loop_scenarios)
furrow_warnings(furrow_loop_run)
