# The CLI's own text handling, without a server.
furrow_test(NAME client_terminal_text_test LABEL unit SOURCES terminal_text_test.cpp)
target_include_directories(client_terminal_text_test PRIVATE ${CMAKE_SOURCE_DIR}/client
                                                             ${CMAKE_SOURCE_DIR}/spec/include)

# The CLI's standalone files (the dashboard's pages with their assets and answers inlined).
furrow_test(NAME client_standalone_page_test LABEL unit SOURCES standalone_page_test.cpp
  LIBS furrow_standalone_page)
target_include_directories(client_standalone_page_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/service)
