# The web dashboard (dashboard/, docs/dashboards.md) in headless Debian Chromium against a
# furrow-server with one local worker running real runs at the mini fidelity: about a minute.
# Needs Node.js, dashboard/node_modules and /usr/bin/chromium (deploy/install-deps --browser,
# which tests/run calls); without them the test fails saying so, it does not skip.
find_program(FURROW_NODE node)
if(FURROW_NODE)
  add_test(NAME e2e_dashboard
    COMMAND ${FURROW_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_test.js --build ${CMAKE_BINARY_DIR}
            --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
else()
  add_test(NAME e2e_dashboard COMMAND sh -c
    "echo 'e2e_dashboard: node not found: run deploy/install-deps --browser' >&2; exit 1")
endif()
set_tests_properties(e2e_dashboard PROPERTIES LABELS e2e TIMEOUT 300
  ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
