# vts_proto: C++ messages and gRPC stubs of proto/vts/v1/planner.proto and the vendored
# grpc.health.v1 protocol, generated at build time. The Python package client/python generates its
# own stubs when it is installed.
find_package(Protobuf REQUIRED)
find_package(gRPC REQUIRED)
find_program(VTS_GRPC_CPP_PLUGIN grpc_cpp_plugin REQUIRED)

set(VTS_PROTO_FILES vts/v1/planner.proto vts/internal/v1/session_snapshot.proto
                    grpc/health/v1/health.proto)
set(VTS_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${VTS_PROTO_OUT})

set(cpp_sources)
foreach(proto ${VTS_PROTO_FILES})
  string(REGEX REPLACE "\\.proto$" "" stem ${proto})
  set(outs ${VTS_PROTO_OUT}/${stem}.pb.cc ${VTS_PROTO_OUT}/${stem}.pb.h
           ${VTS_PROTO_OUT}/${stem}.grpc.pb.cc ${VTS_PROTO_OUT}/${stem}.grpc.pb.h)
  add_custom_command(
    OUTPUT ${outs}
    COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --cpp_out=${VTS_PROTO_OUT}
            --grpc_out=${VTS_PROTO_OUT} --plugin=protoc-gen-grpc=${VTS_GRPC_CPP_PLUGIN} ${proto}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${proto}
    COMMENT "protoc (C++) ${proto}" VERBATIM)
  list(APPEND cpp_sources ${VTS_PROTO_OUT}/${stem}.pb.cc ${VTS_PROTO_OUT}/${stem}.grpc.pb.cc)
endforeach()

add_library(vts_proto ${cpp_sources})
target_include_directories(vts_proto PUBLIC ${VTS_PROTO_OUT})
target_link_libraries(vts_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
