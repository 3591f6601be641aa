# lipcart_render: a software rasterizer for marker tracks (front and side views, lips as
# closed contours) and the ffmpeg encoder that muxes the frames with a wav into an .mp4.
if(NOT TARGET lipcart_tts)
  return()
endif()
add_library(lipcart_render STATIC src/frame_renderer.cc src/video.cc)
add_library(lipcart::render ALIAS lipcart_render)
target_include_directories(lipcart_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# lipcart::tts for its Subprocess runner (ffmpeg is a child process like festival).
target_link_libraries(lipcart_render PUBLIC lipcart::core PRIVATE lipcart::tts lipcart_warnings)
