# Tests of the replica fleet. deploy_haproxy_config: deploy/haproxy.cfg parses (haproxy -c) with the
# addresses the compose file gives it. fleet_*: tests/client/fleet_harness.py starts redis-server,
# three vts-server replicas with their sessions in it and HAProxy in front, on free loopback ports,
# and runs vts-client through the proxy and through client-side balancing while a replica is
# killed, the replicas restart in turn, or Redis restarts (label: fleet).
find_program(VTS_HAPROXY haproxy PATHS /usr/sbin)
if(VTS_HAPROXY)
  add_test(NAME deploy_haproxy_config COMMAND ${VTS_HAPROXY} -c -f ${PROJECT_SOURCE_DIR}/deploy/haproxy.cfg)
  set_tests_properties(deploy_haproxy_config PROPERTIES ENVIRONMENT
      "VTS_PROXY_LISTEN=:50051;VTS_PROXY_STATS=:8404;VTS_REPLICA_1=replica1:50051;VTS_REPLICA_2=replica2:50051;VTS_REPLICA_3=replica3:50051;VTS_DNS_RESOLVER=127.0.0.11:53")
endif()

find_program(VTS_REDIS_SERVER redis-server)
find_program(VTS_REDIS_CLI redis-cli)
if(NOT TARGET vts_server OR NOT VTS_HAPROXY OR NOT VTS_REDIS_SERVER OR NOT VTS_REDIS_CLI)
  message(STATUS "fleet tests off: vts-server, haproxy, redis-server or redis-cli missing")
  return()
endif()
set(VTS_FLEET_HARNESS /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/client/fleet_harness.py
    --server_bin $<TARGET_FILE:vts-server> --health_bin $<TARGET_FILE:vts-health>
    --client_bin $<TARGET_FILE:vts-client> --eval_bin $<TARGET_FILE:vts-eval>
    --haproxy_bin ${VTS_HAPROXY} --haproxy_cfg ${PROJECT_SOURCE_DIR}/deploy/haproxy.cfg
    --models ${PROJECT_SOURCE_DIR}/models --workdir ${CMAKE_CURRENT_BINARY_DIR}/fleet_runs)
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
