# Client tests: the client library and load tester against the in-process baseline server
# (loopback, port 0). They do not depend on server/.
add_executable(lipcart_client_tests client_test.cc session_test.cc decode_test.cc load_test.cc)
target_include_directories(lipcart_client_tests PRIVATE ${PROJECT_SOURCE_DIR}/client/src)
target_link_libraries(lipcart_client_tests PRIVATE lipcart_client lipcart_client_load
                                           lipcart_baseline lipcart::proto GTest::gtest_main
                                           lipcart_warnings)
gtest_discover_tests(lipcart_client_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The CLI end to end: lipcart-client animate against the real lipcart-server on the bundled
# default model writes the same bytes as the offline `lipcart synth`.
add_test(NAME ClientCli.AnimateWritesTheSameFilesAsLipcartSynth
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_matches_synth.sh
                 $<TARGET_FILE:lipcart-server> $<TARGET_FILE:lipcart-client>
                 $<TARGET_FILE:lipcart> ${PROJECT_SOURCE_DIR})
set_tests_properties(ClientCli.AnimateWritesTheSameFilesAsLipcartSynth PROPERTIES TIMEOUT 120)
