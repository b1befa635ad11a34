# The web dashboard (dashboard/, docs/dashboards.md) in headless Debian Chromium against a
# furrow-server with one local worker running real runs at the mini fidelity: about a minute.
# Needs Node.js, dashboard/node_modules and /usr/bin/chromium (deploy/install-deps --browser,
# which tests/run calls); without them the test fails saying so, it does not skip.
find_program(FURROW_NODE node)
if(FURROW_NODE)
  # The server side's pieces on their own (schema from the proto, overlay matching, CSV, sessions).
  add_test(NAME unit_dashboard COMMAND ${FURROW_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/unit_test.js)
  add_test(NAME e2e_dashboard
    COMMAND ${FURROW_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_test.js --build ${CMAKE_BINARY_DIR}
            --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
else()
  foreach(t unit_dashboard e2e_dashboard)
    add_test(NAME ${t} COMMAND sh -c "echo '${t}: node not found: run deploy/install-deps' >&2; exit 1")
  endforeach()
endif()
set_tests_properties(unit_dashboard PROPERTIES LABELS unit TIMEOUT 60)
set_tests_properties(e2e_dashboard PROPERTIES LABELS e2e TIMEOUT 300
  ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
