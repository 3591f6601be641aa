# lipcart_refspeaker: the synthetic reference speaker that generates training corpora.
file(GLOB LIPCART_REFSPEAKER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(lipcart_refspeaker STATIC ${LIPCART_REFSPEAKER_SOURCES})
add_library(lipcart::refspeaker ALIAS lipcart_refspeaker)
target_include_directories(lipcart_refspeaker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lipcart_refspeaker PUBLIC lipcart::core PRIVATE lipcart_warnings)
