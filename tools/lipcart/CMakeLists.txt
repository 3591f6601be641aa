# The offline `lipcart` command-line tool: train, synth, inspect, corpus, eval, say.
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
file(GLOB LIPCART_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(lipcart ${LIPCART_CLI_SOURCES})
target_include_directories(lipcart PRIVATE ${CLI11_INCLUDE_DIR})
target_compile_definitions(lipcart PRIVATE LIPCART_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lipcart PRIVATE lipcart::core lipcart::refspeaker lipcart_warnings)
install(TARGETS lipcart RUNTIME DESTINATION bin)
# `lipcart say`: the TTS adapters and the video renderer (added before this directory, when
# their sources and libespeak-ng are there; the container image has neither), and the client
# for --server. client/ is added after this directory, so the client is linked by target
# name (resolved when the build is generated) rather than tested with if(TARGET).
if(TARGET lipcart_tts AND TARGET lipcart_render)
  target_link_libraries(lipcart PRIVATE lipcart::tts lipcart::render)
  target_compile_definitions(lipcart PRIVATE LIPCART_HAVE_SAY=1)
  if(LIPCART_BUILD_SERVICE)
    target_link_libraries(lipcart PRIVATE lipcart_client)
    target_compile_definitions(lipcart PRIVATE LIPCART_HAVE_CLIENT=1)
  endif()
else()
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/say_command.cc PROPERTIES HEADER_FILE_ONLY ON)
endif()
