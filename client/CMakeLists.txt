# client/: RemoteController (an eval::Controller over gRPC) and the binaries vts-client
# (evaluation against a server), vts-loadgen (perf_analyzer-style load), vts-health (health
# probe for Docker and scripts) and vts-world (a simulated world on stdin/stdout for clients in
# other languages). Python package: client/python;
# Node.js client: client/node.
find_package(Protobuf REQUIRED)
find_package(gRPC REQUIRED)

add_library(vts_channel channel.cc channel_credentials.cc)
target_link_libraries(vts_channel PUBLIC gRPC::grpc++ absl::status absl::statusor
  PRIVATE absl::flags absl::strings vts_warnings)
target_include_directories(vts_channel PUBLIC ${PROJECT_SOURCE_DIR})

add_library(vts_client remote_controller.cc session_calls.cc world_fetch.cc)
target_link_libraries(vts_client PUBLIC vts_eval vts_wire vts_proto gRPC::grpc++
  PRIVATE vts_warnings)

add_executable(vts-client vts_client.cc)
target_link_libraries(vts-client PRIVATE vts_client vts_channel vts_warnings vts_command_line
  absl::str_format)

add_executable(vts-loadgen vts_loadgen.cc latency_histogram.cc)
target_link_libraries(vts-loadgen PRIVATE vts_client vts_channel vts_warnings vts_command_line
  absl::str_format Threads::Threads)

add_executable(vts-health vts_health.cc)
target_link_libraries(vts-health PRIVATE vts_channel vts_proto gRPC::grpc++ vts_warnings
  vts_command_line)

add_executable(vts-world vts_world.cc)
target_link_libraries(vts-world PRIVATE vts_eval vts_warnings vts_command_line
  absl::strings nlohmann_json::nlohmann_json)
