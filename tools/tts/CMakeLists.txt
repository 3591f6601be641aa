# lipcart_tts: text-to-speech adapters for `lipcart say` (espeak-ng through its C library,
# Festival through its command-line interpreter), WAV I/O, the subprocess runner they share
# with the video renderer, and the mapping of engine symbols into a model's phone set.
# Without libespeak-ng-dev (deploy/install-deps.sh installs it) the target is left out and
# `lipcart say` with it; the container image, which builds only the service, has neither.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(ESPEAK_NG QUIET IMPORTED_TARGET espeak-ng)
endif()
if(NOT ESPEAK_NG_FOUND)
  message(STATUS "espeak-ng (libespeak-ng-dev) not found: lipcart_tts and `lipcart say` are not built")
  return()
endif()
find_package(Threads REQUIRED)

add_library(lipcart_tts STATIC src/espeak.cc src/festival.cc src/phones.cc src/subprocess.cc
                               src/wav.cc)
add_library(lipcart::tts ALIAS lipcart_tts)
target_include_directories(lipcart_tts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lipcart_tts PUBLIC lipcart::core PRIVATE PkgConfig::ESPEAK_NG
                                  Threads::Threads lipcart_warnings)
