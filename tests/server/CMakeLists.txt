# Tests of server/ in-process: the handlers (test_server.h starts the service on a free loopback
# port), the session stores (Redis ones start redis-server, testing/redis_server.h), Redis URLs and
# passwords (redis_client_test), snapshots, logging and auth.
vts_add_test(planning_service_test LIBS vts_server)
vts_add_test(planning_service_limits_test LIBS vts_server)
vts_add_test(session_ops_test LIBS vts_server)
vts_add_test(model_registry_test LIBS vts_server)
vts_add_test(log_test LIBS vts_server)
vts_add_test(auth_test LIBS vts_server)
vts_add_test(metrics_http_test LIBS vts_server)
vts_add_test(session_snapshot_test LIBS vts_server)
vts_add_test(session_store_test LIBS vts_server)
vts_add_test(redis_client_test LIBS vts_server)
vts_add_test(replicas_test LIBS vts_server)
