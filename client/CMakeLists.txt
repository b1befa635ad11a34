add_executable(furrow main.cpp)
target_link_libraries(furrow PRIVATE furrow_spec CLI11::CLI11)
furrow_warnings(furrow)
