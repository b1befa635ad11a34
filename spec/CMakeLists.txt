# What server, worker and client share: the generated contract plus spec validation,
# presets and grid expansion.
add_library(furrow_spec STATIC
  src/spec_version.cpp)
target_include_directories(furrow_spec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(furrow_spec PUBLIC furrow_proto)
furrow_warnings(furrow_spec)
