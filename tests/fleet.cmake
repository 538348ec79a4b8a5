# Tests of the replica fleet's deployment: deploy/haproxy.cfg parses (haproxy -c) with the
# addresses the compose file gives it.
find_program(VTS_HAPROXY haproxy PATHS /usr/sbin)
if(VTS_HAPROXY)
  add_test(NAME deploy_haproxy_config COMMAND ${VTS_HAPROXY} -c -f ${PROJECT_SOURCE_DIR}/deploy/haproxy.cfg)
  set_tests_properties(deploy_haproxy_config PROPERTIES ENVIRONMENT
      "VTS_PROXY_LISTEN=:50051;VTS_PROXY_STATS=:8404;VTS_REPLICA_1=replica1:50051;VTS_REPLICA_2=replica2:50051;VTS_REPLICA_3=replica3:50051;VTS_DNS_RESOLVER=127.0.0.11:53")
endif()
