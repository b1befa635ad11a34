# Soil-tool scenarios on top of the engine: plain C++ specs in, measurements out (no proto, so
# the sanitizer build can test them without the service stack).
# The set-up (setup/): soil presets, the fidelities' bins, the tools' geometry and placement and
# the travel's plan, from the spec alone, free of the engine (no OpenMP, no Simulation): the run
# spec's validation links it to refuse at submit what the worker would refuse after its bed.
file(GLOB FURROW_SCENARIO_SETUP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/setup/*.cpp)
add_library(furrow_scenario_setup STATIC ${FURROW_SCENARIO_SETUP_SOURCES})
target_include_directories(furrow_scenario_setup PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(furrow_scenario_setup PUBLIC furrow_stl)
furrow_warnings(furrow_scenario_setup)

file(GLOB_RECURSE FURROW_SCENARIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(furrow_scenarios STATIC
  ${FURROW_SCENARIO_SOURCES})
target_include_directories(furrow_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(furrow_scenarios PUBLIC furrow_scenario_setup furrow_dem)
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
