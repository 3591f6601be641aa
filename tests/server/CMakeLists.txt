# End-to-end tests of lipcart_server: servers start in-process on 127.0.0.1:0 with a small
# model trained in the test from the reference speaker. The generated stub is used directly,
# and the client library where a test is about what a client sees (TLS, the real binary).
file(GLOB LIPCART_SERVER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(lipcart_server_tests ${LIPCART_SERVER_TESTS})
target_link_libraries(lipcart_server_tests PRIVATE lipcart::server lipcart::client
                                                   lipcart::refspeaker GTest::gtest_main
                                                   GTest::gmock lipcart_warnings)
# server_binary_test.cc runs the real executable on the bundled default model.
target_compile_definitions(lipcart_server_tests PRIVATE
  LIPCART_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LIPCART_SERVER_BIN="$<TARGET_FILE:lipcart-server>"
  LIPCART_CLIENT_BIN="$<TARGET_FILE:lipcart-client>")
add_dependencies(lipcart_server_tests lipcart-server lipcart-client)
gtest_discover_tests(lipcart_server_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
