# vts_server: the planning service (handlers, session store, worker pool, metrics) as a library, so
# tests run it in-process; vts-server is its main(). Proto <-> core conversion is wire/'s.
find_package(prometheus-cpp REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC REQUIRED)

find_package(PkgConfig REQUIRED)
pkg_check_modules(HIREDIS REQUIRED IMPORTED_TARGET hiredis)

add_library(vts_server
  auth.cc
  grpc_server.cc
  log.cc
  memory_session_store.cc
  metrics.cc
  metrics_http.cc
  model_registry.cc
  planning_service.cc
  redis_client.cc
  redis_session_store.cc
  session_ops.cc
  session_snapshot.cc
  session_store.cc
  worker_pool.cc
)
target_link_libraries(vts_server
  PUBLIC vts_wire vts_models vts_proto gRPC::grpc++ gRPC::grpc++_reflection
         prometheus-cpp::core
         Threads::Threads
  PRIVATE PkgConfig::HIREDIS
  PRIVATE vts_warnings absl::str_format)

add_executable(vts-server main.cc)
target_link_libraries(vts-server PRIVATE vts_server vts_command_line vts_warnings)
# Only metrics.cc sees the version, so a new commit recompiles one file.
set_source_files_properties(metrics.cc PROPERTIES COMPILE_DEFINITIONS VTS_GIT_VERSION="${VTS_GIT_VERSION}")
