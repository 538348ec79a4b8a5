# Tests of deploy/: the proxy config parses, the compose file and its policy (production settings,
# only the proxy's client port on the network, secrets for tokens and the Redis password), the
# image's runtime packages, the Grafana dashboard's metric names.
find_program(VTS_HAPROXY haproxy PATHS /usr/sbin)
if(VTS_HAPROXY)
  # With the addresses the compose file gives it.
  add_test(NAME deploy_haproxy_config COMMAND ${VTS_HAPROXY} -c -f ${PROJECT_SOURCE_DIR}/deploy/haproxy.cfg)
  set_tests_properties(deploy_haproxy_config PROPERTIES ENVIRONMENT
      "VTS_PROXY_LISTEN=:50051;VTS_PROXY_STATS=:8404;VTS_REPLICA_1=replica1:50051;VTS_REPLICA_2=replica2:50051;VTS_REPLICA_3=replica3:50051;VTS_DNS_RESOLVER=127.0.0.11:53")
endif()

find_program(VTS_DOCKER_COMPOSE docker-compose)
if(VTS_DOCKER_COMPOSE)
  add_test(NAME deploy_compose_config
           COMMAND ${VTS_DOCKER_COMPOSE} -f ${PROJECT_SOURCE_DIR}/deploy/docker-compose.yml config -q)
  add_test(NAME deploy_compose_policy
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compose_policy_test.py
                   --compose_bin ${VTS_DOCKER_COMPOSE}
                   --compose_file ${PROJECT_SOURCE_DIR}/deploy/docker-compose.yml
                   --secrets_script ${PROJECT_SOURCE_DIR}/scripts/make_compose_secrets.sh)
  # The compose file's Redis command and healthcheck, run with Debian's redis-server.
  find_program(VTS_REDIS_SERVER redis-server)
  if(VTS_REDIS_SERVER)
    add_test(NAME deploy_compose_redis_auth
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compose_redis_test.py
                     --compose_bin ${VTS_DOCKER_COMPOSE}
                     --compose_file ${PROJECT_SOURCE_DIR}/deploy/docker-compose.yml
                     --secrets_script ${PROJECT_SOURCE_DIR}/scripts/make_compose_secrets.sh)
  endif()
endif()
# deploy/Dockerfile's apt-get lists resolve on this Debian release, and its runtime stage installs
# the package of every library these binaries load.
add_test(NAME deploy_runtime_packages
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/runtime_packages_test.py
                 --dockerfile ${PROJECT_SOURCE_DIR}/deploy/Dockerfile
                 $<TARGET_FILE:vts-server> $<TARGET_FILE:vts-health> $<TARGET_FILE:vts-client>
                 $<TARGET_FILE:vts-loadgen>)
set_tests_properties(deploy_runtime_packages PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME deploy_grafana_dashboard
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_test.py
                 --dashboard ${PROJECT_SOURCE_DIR}/deploy/grafana/vts-dashboard.json
                 --metrics_source ${PROJECT_SOURCE_DIR}/server/metrics.cc)
