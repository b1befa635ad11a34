# docs/reproduction/render.py on a synthetic store made from the server's own schema: the
# tables, relative errors, trend checks and --keep-from. Well under a second.
add_test(NAME reproduction_render_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/render_test.py ${CMAKE_SOURCE_DIR})
set_tests_properties(reproduction_render_test PROPERTIES LABELS unit TIMEOUT 60)
# The committed document against its re-rendering from the committed compact results.
add_test(NAME reproduction_direct_rerender_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/direct_rerender_test.py ${CMAKE_SOURCE_DIR})
set_tests_properties(reproduction_direct_rerender_test PROPERTIES LABELS unit TIMEOUT 60)
