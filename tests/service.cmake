# Tests of the planning service (server/, client/, deploy/): GoogleTest binaries for the RPCs and
# the remote controller, plus process-level tests that start the real vts-server on 127.0.0.1 (a
# free port chosen by the server, read back from --port_file) and drive it with vts-client,
# vts-loadgen, the Python package (installed into a fresh venv) and the Node.js client, and that
# check SIGTERM drains and exits 0.
if(NOT TARGET vts_server)
  return()
endif()

vts_add_test(server/planning_service_test LIBS vts_server)
vts_add_test(server/planning_service_limits_test LIBS vts_server)
target_compile_definitions(server_planning_service_limits_test
                           PRIVATE VTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vts_add_test(wire/proto_convert_test LIBS vts_wire)
vts_add_test(wire/status_convert_test LIBS vts_wire)
vts_add_test(server/session_ops_test LIBS vts_server)
vts_add_test(server/model_registry_test LIBS vts_server)
vts_add_test(server/command_line_test LIBS vts_server)
vts_add_test(server/log_test LIBS vts_server)
vts_add_test(server/auth_test LIBS vts_server)
vts_add_test(server/metrics_http_test LIBS vts_server)
vts_add_test(wire/image_header_test LIBS vts_wire)
vts_add_test(wire/client_text_test LIBS vts_wire)
vts_add_test(client/remote_controller_test LIBS vts_client vts_server)
vts_add_test(client/channel_test LIBS vts_client vts_channel vts_server)
add_test(NAME client_links_no_server_code
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/client/links_no_server_test.py
                 $<TARGET_FILE:vts-client> $<TARGET_FILE:vts-loadgen> $<TARGET_FILE:vts-health>)

set(VTS_HARNESS /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/client/service_harness.py
    --server_bin $<TARGET_FILE:vts-server> --health_bin $<TARGET_FILE:vts-health>
    --models ${PROJECT_SOURCE_DIR}/models --workdir ${CMAKE_CURRENT_BINARY_DIR}/service_runs)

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
add_test(NAME service_config_precedence COMMAND ${VTS_HARNESS} config
         --proto_dir ${PROJECT_SOURCE_DIR}/proto)
add_test(NAME service_bad_models_mount COMMAND ${VTS_HARNESS} bad_mount
         --proto_dir ${PROJECT_SOURCE_DIR}/proto)
add_test(NAME service_model_hot_reload COMMAND ${VTS_HARNESS} hot_reload
         --proto_dir ${PROJECT_SOURCE_DIR}/proto)
add_test(NAME service_loadgen_smoke COMMAND ${VTS_HARNESS} loadgen
         --loadgen_bin $<TARGET_FILE:vts-loadgen>)
add_test(NAME service_python_package COMMAND ${VTS_HARNESS} python
         --world_bin $<TARGET_FILE:vts-world> --python_package ${PROJECT_SOURCE_DIR}/client/python
         --proto_dir ${PROJECT_SOURCE_DIR}/proto)
add_test(NAME service_node_client COMMAND ${VTS_HARNESS} node
         --world_bin $<TARGET_FILE:vts-world> --node_package ${PROJECT_SOURCE_DIR}/client/node
         --proto_dir ${PROJECT_SOURCE_DIR}/proto --npm_cache ${CMAKE_CURRENT_BINARY_DIR}/npm_cache)
set_tests_properties(service_node_client PROPERTIES SKIP_RETURN_CODE 77)
# The README's "start the service and drive it" block, run verbatim (docs/readme_service_lines_test.py).
add_test(NAME readme_service_lines
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_service_lines_test.py
                 --readme ${PROJECT_SOURCE_DIR}/README.md --repo ${PROJECT_SOURCE_DIR}
                 --bin_dir $<TARGET_FILE_DIR:vts-server> --workdir ${CMAKE_CURRENT_BINARY_DIR}/service_runs)
set(VTS_TEST_TIMEOUT_SCALE 1 CACHE STRING "Multiplies the service tests' timeouts (sanitizer builds)")
math(EXPR vts_service_timeout "180 * ${VTS_TEST_TIMEOUT_SCALE}")
set_tests_properties(service_sigterm_drain service_metrics_port_bad_requests service_hostile_client_strings
                     service_tls_and_mtls service_auth_tokens
                     service_config_precedence service_bad_models_mount service_model_hot_reload
                     service_end_to_end_client service_loadgen_smoke
                     service_python_package service_node_client readme_service_lines
                     PROPERTIES TIMEOUT ${vts_service_timeout}
                     ENVIRONMENT VTS_TIMEOUT_SCALE=${VTS_TEST_TIMEOUT_SCALE})

find_program(VTS_DOCKER_COMPOSE docker-compose)
if(VTS_DOCKER_COMPOSE)
  add_test(NAME deploy_compose_config
           COMMAND ${VTS_DOCKER_COMPOSE} -f ${PROJECT_SOURCE_DIR}/deploy/docker-compose.yml config -q)
  add_test(NAME deploy_compose_policy
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/compose_policy_test.py
                   --compose_bin ${VTS_DOCKER_COMPOSE}
                   --compose_file ${PROJECT_SOURCE_DIR}/deploy/docker-compose.yml)
endif()
# deploy/Dockerfile's apt-get lists resolve on this Debian release, and its runtime stage installs
# the package of every library these binaries load.
add_test(NAME deploy_runtime_packages
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/runtime_packages_test.py
                 --dockerfile ${PROJECT_SOURCE_DIR}/deploy/Dockerfile
                 $<TARGET_FILE:vts-server> $<TARGET_FILE:vts-health> $<TARGET_FILE:vts-client>
                 $<TARGET_FILE:vts-loadgen>)
set_tests_properties(deploy_runtime_packages PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME deploy_grafana_dashboard
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/dashboard_test.py
                 --dashboard ${PROJECT_SOURCE_DIR}/deploy/grafana/vts-dashboard.json
                 --metrics_source ${PROJECT_SOURCE_DIR}/server/metrics.cc)

vts_add_test(server/session_snapshot_test LIBS vts_server)
target_compile_definitions(server_session_snapshot_test PRIVATE VTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vts_add_test(server/session_store_test LIBS vts_server)
vts_add_test(server/replicas_test LIBS vts_server)
