# The loop's tests. Label unit: pure statistics, the dataset format, the registry and the planner
# driven by a synthetic analytic simulator (synthetic_model.h; a closed-form response, not the
# DEM). Simulation-backed loop tests (label loop) need the scenarios library: see docs/loop.md.
furrow_test(NAME loop_statistics_test LABEL unit SOURCES loop_statistics_test.cpp LIBS furrow_loop)
furrow_test(NAME loop_dataset_test LABEL unit SOURCES loop_dataset_test.cpp LIBS furrow_loop)
furrow_test(NAME loop_planner_test LABEL unit SOURCES loop_planner_test.cpp LIBS furrow_loop)
furrow_test(NAME loop_synthetic_test LABEL unit SOURCES loop_synthetic_test.cpp LIBS furrow_loop)
