# furrow_loop: closing the loop with measured data (DESIGN.md "Closing the loop"). Pure C++20 +
# Eigen: no gRPC, SQLite or proto, so the server can orchestrate it through its queue and tests
# can drive it with any simulator callback.
#
# It uses furrow::scenarios::Effects as a plain struct (the settings a loop run asks for) from the
# engine-free effect table (worker/scenarios/include/furrow/scenarios/effects.h and ranges.h,
# header only): it needs neither the engine's headers nor any scenario library, so the server
# links furrow_loop without pulling the engine or OpenMP into its process (TOOLCHAIN.md: libgomp
# is not fork-safe).
file(GLOB FURROW_LOOP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(furrow_loop STATIC ${FURROW_LOOP_SOURCES})
target_include_directories(furrow_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(furrow_loop PUBLIC furrow_scenario_ranges)
target_link_libraries(furrow_loop PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
furrow_warnings(furrow_loop)
add_subdirectory(scenario_simulator)
