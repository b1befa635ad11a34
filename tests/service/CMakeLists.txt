# Service tests: furrow_spec unit tests, and integration tests that start real furrow-server and
# furrow-worker processes on loopback (the workers use the synthetic test runner, so these do not
# depend on the physics).
furrow_test(NAME spec_test LABEL unit SOURCES spec_test.cpp LIBS furrow_spec)
