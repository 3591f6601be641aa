# The lipcart.v1 client: library, CLI, load tester and the bare-gRPC baseline server.
find_package(gRPC CONFIG REQUIRED)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

# lipcart_client: the public client API (include/lipcart/client/client.h).
add_library(lipcart_client STATIC src/channel.cc src/client.cc src/convert.cc src/health.cc
                                  src/session.cc)
add_library(lipcart::client ALIAS lipcart_client)
target_include_directories(lipcart_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# core for Ticks/FrameRate (header-only types) in the public header; gRPC stays private.
target_link_libraries(lipcart_client PUBLIC lipcart::core PRIVATE lipcart::proto gRPC::grpc++
                                     lipcart_warnings)

# lipcart_client_load: the load tester core behind `lipcart-client load`.
add_library(lipcart_client_load STATIC load/load.cc load/report.cc)
target_include_directories(lipcart_client_load PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/load)
target_link_libraries(lipcart_client_load PUBLIC lipcart_client PRIVATE lipcart::proto
                                          gRPC::grpc++ lipcart_warnings)

# lipcart_baseline: the no-synthesis Animator service, shared by the executable and tests.
add_library(lipcart_baseline STATIC baseline/baseline_service.cc)
target_include_directories(lipcart_baseline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/baseline)
target_link_libraries(lipcart_baseline PUBLIC lipcart::proto gRPC::grpc++ PRIVATE lipcart::core
                                       lipcart_warnings)

add_executable(lipcart-baseline-server baseline/main.cc)
target_include_directories(lipcart-baseline-server PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(lipcart-baseline-server PRIVATE lipcart_baseline lipcart_warnings)

file(GLOB LIPCART_CLIENT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(lipcart-client ${LIPCART_CLIENT_CLI_SOURCES})
target_include_directories(lipcart-client PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(lipcart-client PRIVATE lipcart_client lipcart_client_load lipcart::core
                                     lipcart_warnings)

install(TARGETS lipcart-client lipcart-baseline-server RUNTIME DESTINATION bin)
