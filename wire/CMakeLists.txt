# vts_wire: conversions between the vts.v1 messages and core types, and the one table between
# absl and gRPC status codes. Shared by server/ and client/, so a client links no server code.
find_package(Protobuf REQUIRED)
find_package(gRPC REQUIRED)

add_library(vts_wire client_text.cc image_header.cc proto_convert.cc)
target_link_libraries(vts_wire
  PUBLIC vts_core vts_proto gRPC::grpc++ opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE vts_warnings)
