# The DEM engine: no gRPC, SQLite or logging dependency (DESIGN.md).
# Sources are globbed so that new models and walls are new files, not CMake edits.
file(GLOB_RECURSE FURROW_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# STL reading and writing alone (furrow/dem/mesh_io.h's parse_stl, read_stl, format_stl): plain C++
# without OpenMP, so the scenarios' set-up (worker/scenarios/setup) and through it the run spec's
# validation can read a mesh without linking the engine.
add_library(furrow_stl STATIC stl/stl.cpp)
target_include_directories(furrow_stl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
furrow_warnings(furrow_stl)
# The model version stamped on every result (furrow/dem/version.h) alone, plain C++ without
# OpenMP: the server links it to key its run cache (server/run_key.h) by the engine version.
add_library(furrow_model_version STATIC version/version.cpp)
target_include_directories(furrow_model_version PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(furrow_model_version PRIVATE FURROW_MODEL_VERSION="${FURROW_MODEL_VERSION}")
furrow_warnings(furrow_model_version)
add_library(furrow_dem STATIC
  ${FURROW_DEM_SOURCES})
target_include_directories(furrow_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(furrow_dem PUBLIC furrow_stl furrow_model_version OpenMP::OpenMP_CXX)
furrow_warnings(furrow_dem)
# sqrt without the errno branch; no trapping FP (lets the contact pass if-convert and vectorise:
# values unchanged, FP exceptions are not trapped anyway); no -ffast-math: it would reorder sums.
# -ffp-contract=off: never fuse a*b+c (an FMA rounds once, so a build for a CPU with FMA would give
# other bits than one without; the contact pass's AVX2 clone must match the SSE2 one).
target_compile_options(furrow_dem PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
add_subdirectory(tools)
