find_package(benchmark REQUIRED CONFIG)
file(GLOB LIPCART_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
add_executable(lipcart_bench ${LIPCART_BENCH_SOURCES})
target_link_libraries(lipcart_bench PRIVATE lipcart::core lipcart::refspeaker benchmark::benchmark
                                            lipcart_warnings)
