# The loop's tests. Label unit: pure statistics, the dataset format, the registry and the planner
# driven by a synthetic analytic simulator (synthetic_model.h; a closed-form response, not the
# DEM). Simulation-backed loop tests (label loop) need the scenarios library: see docs/loop.md.
furrow_test(NAME loop_statistics_test LABEL unit SOURCES loop_statistics_test.cpp LIBS furrow_loop)
# the noise estimate is an internal stage of the planner (loop/src/internal.h)
target_include_directories(loop_statistics_test PRIVATE ${CMAKE_SOURCE_DIR}/loop/src)
furrow_test(NAME loop_dataset_test LABEL unit SOURCES loop_dataset_test.cpp LIBS furrow_loop)
furrow_test(NAME loop_planner_test LABEL unit SOURCES loop_planner_test.cpp LIBS furrow_loop)
furrow_test(NAME loop_synthetic_test LABEL unit SOURCES loop_synthetic_test.cpp LIBS furrow_loop)
furrow_test(NAME loop_sequential_test LABEL unit SOURCES loop_sequential_test.cpp LIBS furrow_loop)
furrow_test(NAME loop_interval_test LABEL unit SOURCES loop_interval_test.cpp LIBS furrow_loop)
furrow_test(NAME loop_screen_fidelity_test LABEL unit SOURCES loop_screen_fidelity_test.cpp LIBS furrow_loop)
furrow_test(NAME loop_run_cache_test LABEL unit SOURCES loop_run_cache_test.cpp
  LIBS furrow_loop_scenarios)

# The loop on real furrow simulations: about 45 scenario runs per case (see the test's header),
# so opt-in and outside CI.
option(FURROW_LOOP_SIM_TESTS "Build the loop tests that run real furrow scenarios (slow)" OFF)
if(FURROW_LOOP_SIM_TESTS)
  furrow_test(NAME loop_scenarios_test LABEL loop SOURCES loop_scenarios_test.cpp
    LIBS furrow_loop_scenarios THREADS 2 TIMEOUT 14400)
endif()

# The loop on real DEM runs at the mini fidelity (loop_mini_test.cpp), in CI: one executable,
# one ctest entry per case (so ctest -j2 runs two at once, one thread each). The bed entries are
# a fixture: they build the blade beds (seeds 1, 2, 3 for the model, 101 .. 108 for the
# "measured" passes) once; the cases read the cache.
furrow_test(NAME loop_mini_beds_blade_a LABEL loop slow SOURCES loop_mini_test.cpp
  LIBS furrow_loop_scenarios ARGS --gtest_filter=LoopMiniBeds.Blade1And2 TIMEOUT 600)
set(LOOP_MINI_EXE loop_mini_beds_blade_a)
set(LOOP_MINI_TESTS loop_mini_beds_blade_a)
foreach(b Blade3And101 Blade102And103 Blade104 Blade105And106 Blade107And108)
  string(TOLOWER ${b} lb)
  add_test(NAME loop_mini_beds_${lb} COMMAND ${LOOP_MINI_EXE} --gtest_filter=LoopMiniBeds.${b})
  list(APPEND LOOP_MINI_TESTS loop_mini_beds_${lb})
endforeach()
set_tests_properties(${LOOP_MINI_TESTS} PROPERTIES FIXTURES_SETUP loop_mini_beds)
# (RecoversStrengthDepthGradient, on the disc, is disabled: ambiguous with rolling resistance at
# mini, a finding; see the test.)
# (RecoversRateDamping, RecoversToolAdhesion, RecoversToolFriction are disabled too: their
# effects stay within the bed noise at mini even averaged over four passes; see the test.)
# (RecoversStrengthDepthGradientOnBlade is disabled: recovered on the model 0.1.0 realisation of
# the beds, ambiguous on 0.2.0's; see the test.)
# RecoversStrengthDepthGradientSlowAndFast (2026-12-18) recovers it on rows that separate it
# from rolling resistance (0.4 and 2.22 m/s), on both realisations tried.
# (RecoversFreeRollingDisc, 2026-12-24, is disabled: recovered, but below the cut test's
# precondition and 18 min of CPU; see the test.)
set(LOOP_MINI_CASES RecoversRollingResistance RecoversLowToolFrictionOnBlade
  RecoversStrengthDepthGradientSlowAndFast NoiseOnlyAddsNothing DenserParticlesAreNotClaimed)
foreach(c ${LOOP_MINI_CASES})
  add_test(NAME loop_mini_${c} COMMAND ${LOOP_MINI_EXE} --gtest_filter=LoopMini.${c})
  set_tests_properties(loop_mini_${c} PROPERTIES FIXTURES_REQUIRED loop_mini_beds)
  list(APPEND LOOP_MINI_TESTS loop_mini_${c})
endforeach()
# The sequential design on the DEM (docs/loop.md "The sequential design"): the gradient case
# again with FURROW_LOOP_DESIGN=sequential (its environment is set below, after the common one):
# 114 scenario runs where the full design takes 240 (2026-12-24).
add_test(NAME loop_mini_sequential_RecoversStrengthDepthGradientSlowAndFast COMMAND ${LOOP_MINI_EXE}
  --gtest_filter=LoopMini.RecoversStrengthDepthGradientSlowAndFast)
set_tests_properties(loop_mini_sequential_RecoversStrengthDepthGradientSlowAndFast PROPERTIES
  FIXTURES_REQUIRED loop_mini_beds)
list(APPEND LOOP_MINI_TESTS loop_mini_sequential_RecoversStrengthDepthGradientSlowAndFast)
# CPU time with the sensitivities on all three model beds (2026-12-16, one thread): rolling
# resistance 183 s, low friction ~390 s (the 1 m/s rows run twice as long
# as 2.22 m/s ones; 240 scenario runs a case); wall at load ~4: 6, 10 and 12 min. The bed entries
# 8 - 31 s each. The timeouts leave room for a loaded machine; the costly cases start first.
# Label statistical: the loop's statistical cases, 2 - 8 minutes each on an idle core (18 of the
# suite's 23 minutes of test time): `tests/run` leaves them out, `tests/run --all` (CI) runs them.
set_tests_properties(${LOOP_MINI_TESTS} PROPERTIES LABELS "loop;slow;statistical" TIMEOUT 1500
  ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive;FURROW_BUILD_DIR=${CMAKE_BINARY_DIR}")
# The gradient case: ~750 s CPU (its 0.4 m/s rows run 5.5x as long as the 2.22 m/s ones).
set_tests_properties(loop_mini_RecoversStrengthDepthGradientSlowAndFast PROPERTIES COST 3000
  TIMEOUT 2400)
set_tests_properties(loop_mini_RecoversLowToolFrictionOnBlade PROPERTIES COST 2000)
set_tests_properties(loop_mini_RecoversRollingResistance PROPERTIES COST 1000)
set_tests_properties(loop_mini_sequential_RecoversStrengthDepthGradientSlowAndFast PROPERTIES
  COST 1500 TIMEOUT 2400 ENVIRONMENT
  "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive;FURROW_BUILD_DIR=${CMAKE_BINARY_DIR};FURROW_LOOP_DESIGN=sequential")
