find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

# Core unit tests, one *_test.cc per unit of core/ and tools/refspeaker/.
file(GLOB LIPCART_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/core/test_*.cc)
add_executable(lipcart_core_tests ${LIPCART_CORE_TESTS})
target_link_libraries(lipcart_core_tests PRIVATE lipcart::core lipcart::refspeaker GTest::gtest_main
                                                 GTest::gmock lipcart_warnings)
# Tests that read ../shared/real-samples skip when it is absent.
target_compile_definitions(lipcart_core_tests PRIVATE
  LIPCART_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LIPCART_LIPCART_CLI="$<TARGET_FILE:lipcart>")
add_dependencies(lipcart_core_tests lipcart)
gtest_discover_tests(lipcart_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

if(LIPCART_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Service and client tests (they start servers in-process on loopback, port 0).
foreach(suite server client soak)
  if(LIPCART_BUILD_SERVICE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()

# TTS adapters and `lipcart say` (tools/tts), exports and the browser viewer (client/web).
foreach(suite tts web)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
