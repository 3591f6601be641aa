cmake_minimum_required(VERSION 3.25)
project(lipcart VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LIPCART_BUILD_TESTS "Build the unit and integration tests" ON)
option(LIPCART_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(LIPCART_BUILD_SERVICE "Build the gRPC server and client" ON)
# Sanitizers for every target (tools/test-sanitizers.sh): "address,undefined" or "thread".
set(LIPCART_SANITIZE "" CACHE STRING "Sanitizers for all targets: address,undefined | thread")
option(LIPCART_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; tools/fuzz.sh)" OFF)
if(LIPCART_FUZZ)
  # Coverage for libFuzzer plus ASan+UBSan in every library; tests/fuzz links the driver.
  set(LIPCART_SANITIZE "fuzzer-no-link,address,undefined")
endif()
if(LIPCART_SANITIZE)
  add_compile_options(-fsanitize=${LIPCART_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${LIPCART_SANITIZE})
endif()

# Warnings are applied per target through this interface library.
add_library(lipcart_warnings INTERFACE)
target_compile_options(lipcart_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                  -Wnon-virtual-dtor -Wno-unused-parameter)

find_package(Eigen3 3.4 REQUIRED CONFIG)

add_subdirectory(core)
add_subdirectory(tools/refspeaker)
# TTS adapters (espeak-ng library, Festival) and the video renderer used by `lipcart say`.
foreach(dir tools/tts tools/render)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(tools/lipcart)
if(LIPCART_BUILD_SERVICE)
  add_subdirectory(proto)
  add_subdirectory(server)
  add_subdirectory(client)
endif()
add_subdirectory(models)
add_subdirectory(deploy)

if(LIPCART_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIPCART_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
