# Soak, overload and client-fault tests (tests/soak/*.sh) against the real lipcart-server on
# loopback, driven by lipcart-client load. CI runs short versions (slow readers: 50 streams,
# 6 s per case); the long runs and their figures are in docs/reliability.md ("Soak and
# overload"). The overload margin is 20 ms here, not the full run's 5 ms: CI machines are
# shared, and 4 s phases are short.
set(LIPCART_SOAK_ENV "LIPCART_SERVER_BIN=$<TARGET_FILE:lipcart-server>"
                     "LIPCART_CLIENT_BIN=$<TARGET_FILE:lipcart-client>")

add_test(NAME Soak.HundredRealtimeStreamsFor40sFailNothingGrowNoRssAndLeakNoStreams
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/soak.sh --streams 100 --seconds 40)
add_test(NAME Overload.CallsPastTheLimitAreRefusedAtOnceAndOpenStreamsKeepTheirLateness
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/overload.sh --limit 100 --phase 4
                 --margin-ms 20)
add_test(NAME Faults.AFrozenClientGivesItsStreamsBackThroughKeepaliveWhileStillFrozen
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/frozen-client.sh --streams 20)
add_test(NAME SlowReaders.ReadersAtATenthOfTheRateStoppedOrFrozenCostBoundedMemoryPerStream
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slow-readers.sh --streams 50 --hold 6)
set(LIPCART_SOAK_TESTS Soak.HundredRealtimeStreamsFor40sFailNothingGrowNoRssAndLeakNoStreams
                       Overload.CallsPastTheLimitAreRefusedAtOnceAndOpenStreamsKeepTheirLateness
                       SlowReaders.ReadersAtATenthOfTheRateStoppedOrFrozenCostBoundedMemoryPerStream
                       Faults.AFrozenClientGivesItsStreamsBackThroughKeepaliveWhileStillFrozen)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/faults.sh)
  add_test(NAME Faults.KilledHalfClosedAndDeadlineStormClientsLeaveTheServerHealthyWithNoStreams
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults.sh --quick)
  list(APPEND LIPCART_SOAK_TESTS
       Faults.KilledHalfClosedAndDeadlineStormClientsLeaveTheServerHealthyWithNoStreams)
endif()
# RUN_SERIAL: each measures lateness and RSS, which other tests' CPU use would distort.
set_tests_properties(${LIPCART_SOAK_TESTS} PROPERTIES ENVIRONMENT "${LIPCART_SOAK_ENV}"
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 120 RUN_SERIAL TRUE)
# Seven cases, each with its own server: about 60 s on an idle 2-core machine.
set_tests_properties(SlowReaders.ReadersAtATenthOfTheRateStoppedOrFrozenCostBoundedMemoryPerStream
                     PROPERTIES TIMEOUT 240)

# The load tester's client behaviours that the scripts use, against the in-process baseline.
add_executable(lipcart_soak_tests load_behaviours_test.cc)
target_include_directories(lipcart_soak_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/client)
target_link_libraries(lipcart_soak_tests PRIVATE lipcart_client lipcart_client_load
                                         lipcart_baseline GTest::gtest_main lipcart_warnings)
gtest_discover_tests(lipcart_soak_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
