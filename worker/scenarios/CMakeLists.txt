# Soil-tool scenarios on top of the engine: plain C++ specs in, measurements out (no proto, so
# the sanitizer build can test them without the service stack).
add_library(furrow_scenarios STATIC
  src/placeholder.cpp)
target_include_directories(furrow_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(furrow_scenarios PUBLIC furrow_dem)
furrow_warnings(furrow_scenarios)
