# Tests of client/ and of the service as a whole. remote_controller_test and session_calls_test
# run in-process; the rest are process-level: service_harness.py starts the real vts-server on
# 127.0.0.1 (a free port chosen by the server, read back from --port_file) and drives it with
# vts-client, vts-loadgen, the Python package (installed into a fresh venv) and the Node.js client,
# and checks that SIGTERM drains and exits 0; fleet_harness.py runs the replica fleet (below).
vts_add_test(remote_controller_test LIBS vts_client vts_server)
vts_add_test(session_calls_test LIBS vts_client)
vts_add_test(channel_test LIBS vts_client vts_channel vts_server)
add_test(NAME client_links_no_server_code
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/links_no_server_test.py
                 $<TARGET_FILE:vts-client> $<TARGET_FILE:vts-loadgen> $<TARGET_FILE:vts-health>)

set(VTS_HARNESS /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/service_harness.py
    --server_bin $<TARGET_FILE:vts-server> --health_bin $<TARGET_FILE:vts-health>
    --models ${PROJECT_SOURCE_DIR}/models --workdir ${CMAKE_BINARY_DIR}/tests/service_runs)
add_test(NAME service_sigterm_drain COMMAND ${VTS_HARNESS} drain
         --loadgen_bin $<TARGET_FILE:vts-loadgen>)
add_test(NAME service_metrics_port_bad_requests COMMAND ${VTS_HARNESS} metrics_port)
add_test(NAME service_hostile_client_strings COMMAND ${VTS_HARNESS} hostile
         --proto_dir ${PROJECT_SOURCE_DIR}/proto)
add_test(NAME service_tls_and_mtls COMMAND ${VTS_HARNESS} tls
         --loadgen_bin $<TARGET_FILE:vts-loadgen>)
add_test(NAME service_auth_tokens COMMAND ${VTS_HARNESS} auth
         --proto_dir ${PROJECT_SOURCE_DIR}/proto)
add_test(NAME service_end_to_end_client COMMAND ${VTS_HARNESS} client
         --client_bin $<TARGET_FILE:vts-client> --eval_bin $<TARGET_FILE:vts-eval>)
add_test(NAME service_redis_password COMMAND ${VTS_HARNESS} redis_password)
if(TARGET vts-train)
  # A world file trained in seconds, served and driven end to end (docs/worlds.md).
  add_test(NAME service_own_world COMMAND ${VTS_HARNESS} world
           --train_bin $<TARGET_FILE:vts-train> --client_bin $<TARGET_FILE:vts-client>
           --eval_bin $<TARGET_FILE:vts-eval> --world_dir ${PROJECT_SOURCE_DIR}/worlds
           --python_package ${PROJECT_SOURCE_DIR}/client/python
           --proto_dir ${PROJECT_SOURCE_DIR}/proto)
endif()
add_test(NAME service_config_precedence COMMAND ${VTS_HARNESS} config
         --proto_dir ${PROJECT_SOURCE_DIR}/proto)
add_test(NAME service_bad_models_mount COMMAND ${VTS_HARNESS} bad_mount
         --proto_dir ${PROJECT_SOURCE_DIR}/proto)
add_test(NAME service_model_hot_reload COMMAND ${VTS_HARNESS} hot_reload
         --proto_dir ${PROJECT_SOURCE_DIR}/proto)
add_test(NAME service_bad_manifest_types COMMAND ${VTS_HARNESS} bad_manifest
         --proto_dir ${PROJECT_SOURCE_DIR}/proto)
add_test(NAME service_loadgen_smoke COMMAND ${VTS_HARNESS} loadgen
         --loadgen_bin $<TARGET_FILE:vts-loadgen>)
add_test(NAME service_python_package COMMAND ${VTS_HARNESS} python
         --world_bin $<TARGET_FILE:vts-world> --python_package ${PROJECT_SOURCE_DIR}/client/python
         --proto_dir ${PROJECT_SOURCE_DIR}/proto
         --world_golden_bin $<TARGET_FILE:client_world_golden>
         --world_files ${CMAKE_CURRENT_SOURCE_DIR}/worlds)
add_test(NAME service_node_client COMMAND ${VTS_HARNESS} node
         --world_bin $<TARGET_FILE:vts-world> --node_package ${PROJECT_SOURCE_DIR}/client/node
         --proto_dir ${PROJECT_SOURCE_DIR}/proto --npm_cache ${CMAKE_BINARY_DIR}/tests/npm_cache)
set_tests_properties(service_node_client PROPERTIES SKIP_RETURN_CODE 77)
set_tests_properties(service_sigterm_drain service_metrics_port_bad_requests service_hostile_client_strings
                     service_tls_and_mtls service_auth_tokens service_redis_password
                     service_config_precedence service_bad_models_mount service_model_hot_reload
                     service_bad_manifest_types
                     service_end_to_end_client service_loadgen_smoke
                     service_python_package service_node_client
                     PROPERTIES TIMEOUT ${vts_service_timeout}
                     ENVIRONMENT VTS_TIMEOUT_SCALE=${VTS_TEST_TIMEOUT_SCALE})

# vts_client.World (client/python) against the C++ World domain: world_golden writes the C++
# answers (moves, sensor readings and parse refusals, every noise draw given) for the test worlds
# of tests/testing/test_worlds.h and those in worlds/; python_world_test.py runs the package's
# World tests on them with Debian's Python (no venv, stubs generated into the build tree).
add_executable(client_world_golden world_golden.cc)
target_link_libraries(client_world_golden PRIVATE vts_core vts_warnings absl::strings
  nlohmann_json::nlohmann_json)
target_include_directories(client_world_golden PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(client_world_golden PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME client_python_world_golden
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_world_test.py
                 --golden_bin $<TARGET_FILE:client_world_golden>
                 --worlds ${CMAKE_CURRENT_SOURCE_DIR}/worlds
                 --python_package ${PROJECT_SOURCE_DIR}/client/python
                 --proto_dir ${PROJECT_SOURCE_DIR}/proto
                 --workdir ${CMAKE_BINARY_DIR}/tests/python_world)
set_tests_properties(client_python_world_golden PROPERTIES TIMEOUT ${vts_service_timeout})

# The replica fleet: fleet_harness.py starts redis-server, three vts-server replicas with their
# sessions in it and HAProxy in front, on free loopback ports, and runs vts-client through the
# proxy and through client-side balancing while a replica is killed, the replicas restart in turn,
# or Redis restarts (label: fleet).
find_program(VTS_HAPROXY haproxy PATHS /usr/sbin)
find_program(VTS_REDIS_SERVER redis-server)
find_program(VTS_REDIS_CLI redis-cli)
if(NOT VTS_HAPROXY OR NOT VTS_REDIS_SERVER OR NOT VTS_REDIS_CLI)
  message(STATUS "fleet tests off: haproxy, redis-server or redis-cli missing")
  return()
endif()
set(VTS_FLEET_HARNESS /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fleet_harness.py
    --server_bin $<TARGET_FILE:vts-server> --health_bin $<TARGET_FILE:vts-health>
    --client_bin $<TARGET_FILE:vts-client> --eval_bin $<TARGET_FILE:vts-eval>
    --haproxy_bin ${VTS_HAPROXY} --haproxy_cfg ${PROJECT_SOURCE_DIR}/deploy/haproxy.cfg
    --models ${PROJECT_SOURCE_DIR}/models --workdir ${CMAKE_BINARY_DIR}/tests/fleet_runs)
add_test(NAME fleet_failover_oracle COMMAND ${VTS_FLEET_HARNESS} failover --model floor/oracle
         --queries 400)
add_test(NAME fleet_failover_learned COMMAND ${VTS_FLEET_HARNESS} failover --model floor/v1
         --queries 30)
add_test(NAME fleet_redis_restart COMMAND ${VTS_FLEET_HARNESS} redis_restart
         --model floor/oracle --queries 400 --max_retries 40)
# Two rounds: six SIGTERMs per run. Each replica has a 2 s lame duck (NOT_SERVING but serving) so
# HAProxy and the balancing clients' health watches move away before its listener closes; without
# it, gRPC's Shutdown cancels calls received but not yet dispatched (UNKNOWN "Stream removed"
# through the proxy, CANCELLED direct).
add_test(NAME fleet_rolling_restart COMMAND ${VTS_FLEET_HARNESS} rolling --model floor/oracle
         --queries 400 --rounds 2)

set(vts_fleet_tests fleet_failover_oracle fleet_failover_learned fleet_redis_restart
    fleet_rolling_restart)
math(EXPR vts_fleet_timeout "180 * ${VTS_TEST_TIMEOUT_SCALE}")
set_tests_properties(${vts_fleet_tests} PROPERTIES LABELS fleet TIMEOUT ${vts_fleet_timeout}
                     ENVIRONMENT VTS_TIMEOUT_SCALE=${VTS_TEST_TIMEOUT_SCALE})
