# lipcart_core: the method itself (formats, KLT, events, trees, splines, synthesis, model
# files). Plain C++20 and Eigen; no gRPC or protobuf.
file(GLOB LIPCART_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(lipcart_core STATIC ${LIPCART_CORE_SOURCES})
add_library(lipcart::core ALIAS lipcart_core)
target_include_directories(lipcart_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lipcart_core PUBLIC Eigen3::Eigen PRIVATE lipcart_warnings)
target_compile_features(lipcart_core PUBLIC cxx_std_20)
