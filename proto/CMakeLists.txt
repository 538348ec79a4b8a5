# vts_proto: C++ messages and gRPC stubs of proto/vts/v1/planner.proto and the vendored
# grpc.health.v1 protocol, generated at build time; Python stubs go to build/python/ for
# client/python and the tests (Debian's protoc + grpc_python_plugin, see docs/service.md).
find_package(Protobuf REQUIRED)
find_package(gRPC REQUIRED)
find_program(VTS_GRPC_CPP_PLUGIN grpc_cpp_plugin REQUIRED)
find_program(VTS_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)

set(VTS_PROTO_FILES vts/v1/planner.proto grpc/health/v1/health.proto)
set(VTS_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(VTS_PYTHON_OUT ${CMAKE_BINARY_DIR}/python)
set(VTS_PYTHON_OUT ${VTS_PYTHON_OUT} PARENT_SCOPE)
file(MAKE_DIRECTORY ${VTS_PROTO_OUT} ${VTS_PYTHON_OUT})

set(cpp_sources)
set(py_outputs)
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
  if(NOT proto STREQUAL "vts/v1/planner.proto")
    continue()  # a Python grpc/ folder would shadow the grpc package itself
  endif()
  set(py ${VTS_PYTHON_OUT}/${stem}_pb2.py ${VTS_PYTHON_OUT}/${stem}_pb2_grpc.py)
  add_custom_command(
    OUTPUT ${py}
    COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --python_out=${VTS_PYTHON_OUT}
            --grpc_out=${VTS_PYTHON_OUT} --plugin=protoc-gen-grpc=${VTS_GRPC_PYTHON_PLUGIN} ${proto}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${proto}
    COMMENT "protoc (Python) ${proto}" VERBATIM)
  list(APPEND py_outputs ${py})
endforeach()

add_library(vts_proto ${cpp_sources})
target_include_directories(vts_proto PUBLIC ${VTS_PROTO_OUT})
target_link_libraries(vts_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

add_custom_target(vts_python_stubs ALL DEPENDS ${py_outputs})
