# lipcart_server: the Animator gRPC service (proto <-> core translation, reactors, limits,
# metrics); lipcart-server: the executable, which only binds flags and env vars to Options.
find_package(gRPC CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(CLI11 CONFIG QUIET)

file(GLOB LIPCART_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(lipcart_server STATIC ${LIPCART_SERVER_SOURCES})
add_library(lipcart::server ALIAS lipcart_server)
target_include_directories(lipcart_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lipcart_server
  PUBLIC lipcart::core lipcart::proto gRPC::grpc++
  PRIVATE gRPC::grpc++_reflection spdlog::spdlog prometheus-cpp::core prometheus-cpp::pull
          lipcart_warnings)
# The default-model lookup falls back to the source tree (as tools/lipcart does).
target_compile_definitions(lipcart_server PRIVATE LIPCART_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(lipcart-server main.cc)
target_link_libraries(lipcart-server PRIVATE lipcart::server spdlog::spdlog lipcart_warnings)
if(TARGET CLI11::CLI11)
  target_link_libraries(lipcart-server PRIVATE CLI11::CLI11)
endif()
install(TARGETS lipcart-server RUNTIME DESTINATION bin)
