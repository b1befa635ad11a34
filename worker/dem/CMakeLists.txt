# The DEM engine: no gRPC, SQLite or logging dependency (DESIGN.md).
add_library(furrow_dem STATIC
  src/version.cpp)
target_include_directories(furrow_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(furrow_dem PRIVATE FURROW_MODEL_VERSION="${FURROW_MODEL_VERSION}")
target_link_libraries(furrow_dem PUBLIC OpenMP::OpenMP_CXX)
furrow_warnings(furrow_dem)
