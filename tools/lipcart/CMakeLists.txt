# The offline `lipcart` command-line tool: train, synth, inspect, corpus.
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
file(GLOB LIPCART_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(lipcart ${LIPCART_CLI_SOURCES})
target_include_directories(lipcart PRIVATE ${CLI11_INCLUDE_DIR})
target_compile_definitions(lipcart PRIVATE LIPCART_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lipcart PRIVATE lipcart::core lipcart::refspeaker lipcart_warnings)
install(TARGETS lipcart RUNTIME DESTINATION bin)
