# Engine throughput on the BENCH.md problem (plain executable: one long run per configuration).
add_executable(furrow_bench_engine main.cpp)
furrow_warnings(furrow_bench_engine)
target_link_libraries(furrow_bench_engine PRIVATE furrow_dem)
