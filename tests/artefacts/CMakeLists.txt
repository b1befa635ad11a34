# Artefacts: disturbance pictures (raster, sections, the summary) and VTK snapshots through the
# service.
find_package(EXPAT REQUIRED)

furrow_test(NAME artefacts_pictures_test LABEL unit
  SOURCES pictures_test.cpp ${CMAKE_SOURCE_DIR}/worker/summary_pictures.cpp
  LIBS furrow_scenarios furrow_proto EXPAT::EXPAT)
target_include_directories(artefacts_pictures_test PRIVATE ${CMAKE_SOURCE_DIR}/worker)

# Real furrow-server, furrow-worker (synthetic runner: a labelled test double that still writes a
# real small .vtp) and furrow CLI processes on loopback.
furrow_test(NAME service_snapshot_test LABEL service SOURCES snapshot_test.cpp
  LIBS furrow_proto furrow_spec nlohmann_json::nlohmann_json EXPAT::EXPAT TIMEOUT 120)
target_include_directories(service_snapshot_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/service)
add_dependencies(service_snapshot_test furrow-server furrow-worker furrow)
