# lipcart_tts: text-to-speech adapters for `lipcart say` (espeak-ng through its C library,
# Festival through its command-line interpreter), WAV I/O, the subprocess runner they share
# with the video renderer, and the mapping of engine symbols into a model's phone set.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)
find_package(Threads REQUIRED)

add_library(lipcart_tts STATIC src/espeak.cc src/festival.cc src/phones.cc src/subprocess.cc
                               src/wav.cc)
add_library(lipcart::tts ALIAS lipcart_tts)
target_include_directories(lipcart_tts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lipcart_tts PUBLIC lipcart::core PRIVATE PkgConfig::ESPEAK_NG
                                  Threads::Threads lipcart_warnings)
