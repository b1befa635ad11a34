# The loop's tests. Label unit: pure statistics, the dataset format, the registry and the planner
# driven by a synthetic analytic simulator (synthetic_model.h; a closed-form response, not the
# DEM). Simulation-backed loop tests (label loop) need the scenarios library: see docs/loop.md.
furrow_test(NAME loop_statistics_test LABEL unit SOURCES loop_statistics_test.cpp LIBS furrow_loop)
furrow_test(NAME loop_dataset_test LABEL unit SOURCES loop_dataset_test.cpp LIBS furrow_loop)
furrow_test(NAME loop_planner_test LABEL unit SOURCES loop_planner_test.cpp LIBS furrow_loop)
furrow_test(NAME loop_synthetic_test LABEL unit SOURCES loop_synthetic_test.cpp LIBS furrow_loop)

# The loop on real furrow simulations: about 45 scenario runs per case (see the test's header),
# so opt-in and outside CI.
option(FURROW_LOOP_SIM_TESTS "Build the loop tests that run real furrow scenarios (slow)" OFF)
if(FURROW_LOOP_SIM_TESTS)
  furrow_test(NAME loop_scenarios_test LABEL loop SOURCES loop_scenarios_test.cpp
    LIBS furrow_loop_scenarios THREADS 2 TIMEOUT 14400)
endif()
