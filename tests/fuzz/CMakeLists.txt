# libFuzzer targets (LIPCART_FUZZ=ON, clang only): one executable per parser or loader.
# The top CMakeLists.txt instruments every library with fuzzer-no-link,address,undefined;
# only these executables link libFuzzer's main. Seeds: corpus/<target>/; runner: tools/fuzz.sh.
set(LIPCART_FUZZ_CORE_TARGETS trc htk_labels textgrid pho phone_json speech_marks questions
                              expression_spans model track_json c3d)
foreach(name ${LIPCART_FUZZ_CORE_TARGETS})
  add_executable(fuzz_${name} ${name}_fuzz.cc)
  target_link_libraries(fuzz_${name} PRIVATE lipcart::core lipcart_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()

# Writes the tiny model seed (corpus/model/tiny.lcm) from tests/core's TinyModel.
add_executable(fuzz_make_model_seed make_model_seed.cc ${PROJECT_SOURCE_DIR}/tests/core/test_models.cc)
target_include_directories(fuzz_make_model_seed PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_link_libraries(fuzz_make_model_seed PRIVATE lipcart::core)

# The request target needs the server library and the generated proto.
if(LIPCART_BUILD_SERVICE)
  add_executable(fuzz_request request_fuzz.cc ${PROJECT_SOURCE_DIR}/tests/core/test_models.cc)
  target_include_directories(fuzz_request PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
  target_link_libraries(fuzz_request PRIVATE lipcart::server lipcart_warnings)
  target_link_options(fuzz_request PRIVATE -fsanitize=fuzzer)
endif()
