# The CLI's own text handling, without a server.
furrow_test(NAME client_terminal_text_test LABEL unit SOURCES terminal_text_test.cpp)
target_include_directories(client_terminal_text_test PRIVATE ${CMAKE_SOURCE_DIR}/client
                                                             ${CMAKE_SOURCE_DIR}/spec/include)
