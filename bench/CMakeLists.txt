# Benchmarks: built with -DFURROW_BENCH=ON, never run by ctest.
add_subdirectory(engine)
