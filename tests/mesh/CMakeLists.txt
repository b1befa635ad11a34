# Meshes, file formats and the scene runner (issue 3).
furrow_test(NAME mesh_closest_point_test LABEL unit SOURCES closest_point_test.cpp LIBS furrow_dem)
# The classification test reaches the internal header of the mesh wall.
target_include_directories(mesh_closest_point_test PRIVATE ${CMAKE_SOURCE_DIR}/worker/dem/src/mesh)
furrow_test(NAME mesh_wall_test LABEL unit SOURCES mesh_wall_test.cpp LIBS furrow_dem)
furrow_test(NAME mesh_stl_test LABEL unit SOURCES stl_test.cpp LIBS furrow_dem)
furrow_test(NAME mesh_particle_io_test LABEL unit SOURCES particle_io_test.cpp LIBS furrow_dem)
furrow_test(NAME mesh_rebound_test LABEL physics SOURCES mesh_rebound_test.cpp LIBS furrow_dem)
furrow_test(NAME mesh_scene_test LABEL unit SOURCES scene_test.cpp LIBS furrow_dem_scene)
furrow_test(NAME mesh_scene_run_test LABEL physics SOURCES scene_run_test.cpp LIBS furrow_dem_scene)
furrow_test(NAME mesh_threads_test LABEL physics SOURCES mesh_threads_test.cpp LIBS furrow_dem THREADS 2)
