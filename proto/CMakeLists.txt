# lipcart_proto: generated C++ for the lipcart.v1 API (messages and gRPC stubs).
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
get_target_property(LIPCART_GRPC_PLUGIN gRPC::grpc_cpp_plugin LOCATION)

set(LIPCART_PROTO ${CMAKE_CURRENT_SOURCE_DIR}/lipcart/v1/lipcart.proto)
set(LIPCART_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(LIPCART_PROTO_SRCS
    ${LIPCART_PROTO_OUT}/lipcart/v1/lipcart.pb.cc ${LIPCART_PROTO_OUT}/lipcart/v1/lipcart.pb.h
    ${LIPCART_PROTO_OUT}/lipcart/v1/lipcart.grpc.pb.cc ${LIPCART_PROTO_OUT}/lipcart/v1/lipcart.grpc.pb.h)
file(MAKE_DIRECTORY ${LIPCART_PROTO_OUT})
add_custom_command(
  OUTPUT ${LIPCART_PROTO_SRCS}
  COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --cpp_out=${LIPCART_PROTO_OUT}
          --grpc_out=${LIPCART_PROTO_OUT} --plugin=protoc-gen-grpc=${LIPCART_GRPC_PLUGIN}
          ${LIPCART_PROTO}
  DEPENDS ${LIPCART_PROTO}
  COMMENT "Generating C++ for lipcart/v1/lipcart.proto")

add_library(lipcart_proto STATIC ${LIPCART_PROTO_SRCS})
add_library(lipcart::proto ALIAS lipcart_proto)
target_include_directories(lipcart_proto PUBLIC ${LIPCART_PROTO_OUT})
target_link_libraries(lipcart_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
