# furrow-dem, the scene runner (docs/scene-format.md). The scene parser and runner are a small
# library so that tests can drive them without the executable.
add_library(furrow_dem_scene STATIC
  yaml_fields.cpp scene.cpp scene_model.cpp scene_particles.cpp scene_walls.cpp runner.cpp)
target_include_directories(furrow_dem_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(furrow_dem_scene PUBLIC furrow_dem yaml-cpp)
furrow_warnings(furrow_dem_scene)

add_executable(furrow-dem main.cpp)
target_link_libraries(furrow-dem PRIVATE furrow_dem_scene)
furrow_warnings(furrow-dem)
