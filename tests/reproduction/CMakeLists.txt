# docs/reproduction/render.py on a synthetic store made from the server's own schema: the
# tables, relative errors, trend checks and --keep-from. Well under a second.
add_test(NAME reproduction_render_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/render_test.py ${CMAKE_SOURCE_DIR})
set_tests_properties(reproduction_render_test PROPERTIES LABELS unit TIMEOUT 60)
