# Soil-tool scenarios on top of the engine: plain C++ specs in, measurements out (no proto, so
# the sanitizer build can test them without the service stack).
file(GLOB_RECURSE FURROW_SCENARIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(furrow_scenarios STATIC
  ${FURROW_SCENARIO_SOURCES})
target_include_directories(furrow_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(furrow_scenarios PUBLIC furrow_dem)
furrow_warnings(furrow_scenarios)
# The scenarios' operating ranges and the effect table alone (include/furrow/scenarios/ranges.h
# and effects.h, header only, free of the engine): the run spec's validation links this, not the
# scenarios, so it checks what the worker accepts.
add_library(furrow_scenario_ranges INTERFACE)
target_include_directories(furrow_scenario_ranges INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# furrow-scenario-probe: one scenario run from key-value arguments (docs/reproduction/direct/).
add_executable(furrow-scenario-probe probe/scenario_probe.cpp)
target_link_libraries(furrow-scenario-probe PRIVATE furrow_scenarios)
furrow_warnings(furrow-scenario-probe)
