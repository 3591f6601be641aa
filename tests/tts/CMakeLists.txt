# TTS adapters, WAV I/O, the renderer and `lipcart say` end to end (espeak-ng, Festival and
# ffmpeg from Debian; deploy/install-deps.sh installs them). The --server test starts the real
# server in-process on 127.0.0.1:0 when the service is built.
if(NOT TARGET lipcart_render)
  return()
endif()
add_executable(lipcart_tts_tests adapters_test.cc frame_renderer_test.cc say_cli_test.cc
                                 say_test_util.cc subprocess_test.cc wav_test.cc)
target_link_libraries(lipcart_tts_tests PRIVATE lipcart::tts lipcart::render lipcart::core
                                        GTest::gtest_main lipcart_warnings)
target_compile_definitions(lipcart_tts_tests PRIVATE
  LIPCART_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LIPCART_CLI="$<TARGET_FILE:lipcart>"
  LIPCART_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
add_dependencies(lipcart_tts_tests lipcart)
if(LIPCART_BUILD_SERVICE)
  target_sources(lipcart_tts_tests PRIVATE say_server_test.cc)
  target_link_libraries(lipcart_tts_tests PRIVATE lipcart_server)
endif()
gtest_discover_tests(lipcart_tts_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
