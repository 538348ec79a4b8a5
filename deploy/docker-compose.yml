# File: deploy/docker-compose.yml
# A replica fleet: Redis holding every session, three vts-server replicas that any call can reach,
# HAProxy balancing each gRPC call across them (deploy/haproxy.cfg), Prometheus scraping every
# replica and the proxy, and a one-shot vts-client evaluation through the proxy.
# Validate offline with: docker-compose -f deploy/docker-compose.yml config -q
# Run (where a container engine exists): docker-compose -f deploy/docker-compose.yml up --build
# Clients reach the fleet at localhost:50051 (the proxy); docs/scaling.md sizes it.

x-replica: &replica
  # Each replica names the build (a cache hit after the first) so none tries to pull vts:local.
  build:
    context: ..
    dockerfile: deploy/Dockerfile
    target: runtime
  image: vts:local
  # The sessions live in Redis, so a drain need not keep serving them here (--drain_sessions_s 0):
  # the other replicas do. --lame_duck_s 2: after SIGTERM a replica reports NOT_SERVING but keeps
  # serving for 2 s, so HAProxy's checks (0.7 s to notice) move traffic away before it stops
  # taking calls. --max_sessions is the cap of the whole fleet.
  # --model_poll_s 30: a version copied into the models mount (under a .name, then renamed) is
  # loaded, warmed and listed within 30 s, a removed one retires (docs/operations.md, Hot reload).
  # --require_models: a replica whose models mount is missing or broken exits (and restarts)
  # instead of passing its health check with the oracles alone.
  command: ["--listen", "0.0.0.0:50051", "--models", "/opt/vts/models", "--require_models",
            "--model_poll_s", "30", "--metrics_address", "0.0.0.0:9464",
            "--session_store", "redis://redis:6379", "--workers", "2", "--max_sessions", "1000",
            "--idle_timeout_s", "600", "--drain_sessions_s", "0", "--lame_duck_s", "2",
            "--drain_timeout_s", "10"]
  depends_on:
    redis:
      condition: service_healthy
  # The bundles come from the repository's models/ (read-only): a new version there is the
  # deployment's, not the image's.
  volumes:
    - ../models:/opt/vts/models:ro
  stop_signal: SIGTERM
  stop_grace_period: 15s
  restart: unless-stopped
  # Two planning workers each: a replica that outgrows its share is throttled, not the host.
  deploy:
    resources:
      limits:
        cpus: "2"
        memory: 1g
  healthcheck:
    test: ["CMD", "/usr/local/bin/vts-health", "--server", "127.0.0.1:50051"]
    interval: 10s
    timeout: 5s
    retries: 3
    start_period: 60s

services:
  redis:
    image: redis:7.0.15-bookworm
    # Every acknowledged session write is on disk before the reply (fsync always): a Redis restart
    # loses no decision. docs/scaling.md weighs this against everysec.
    command: ["redis-server", "--appendonly", "yes", "--appendfsync", "always", "--save", "",
              "--maxmemory-policy", "noeviction"]
    volumes:
      - redis-data:/data
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      timeout: 3s
      retries: 5
    restart: unless-stopped
    deploy:
      resources:
        limits:
          cpus: "1"
          memory: 512m

  replica1:
    <<: *replica

  replica2:
    <<: *replica

  replica3:
    <<: *replica

  proxy:
    image: haproxy:2.6.12
    volumes:
      - ./haproxy.cfg:/usr/local/etc/haproxy/haproxy.cfg:ro
    environment:
      VTS_PROXY_LISTEN: ":50051"
      VTS_PROXY_STATS: ":8404"
      VTS_REPLICA_1: "replica1:50051"
      VTS_REPLICA_2: "replica2:50051"
      VTS_REPLICA_3: "replica3:50051"
      # Docker's embedded DNS: a replica recreated with a new address is found again.
      VTS_DNS_RESOLVER: "127.0.0.11:53"
    ports:
      - "50051:50051"
      - "8404:8404"
    depends_on:
      replica1:
        condition: service_healthy
      replica2:
        condition: service_healthy
      replica3:
        condition: service_healthy
    restart: unless-stopped
    deploy:
      resources:
        limits:
          cpus: "1"
          memory: 256m

  client:
    image: vts:local
    # The proxy has no probe of its own; vts-health below waits for it to route.
    depends_on:
      proxy:
        condition: service_started
    entrypoint: ["/bin/sh", "-c"]
    command:
      - >-
        vts-health --server proxy:50051 --wait_s 120 &&
        vts-client --server proxy:50051 --domain floor --model floor/oracle
        --episodes 100 --concurrency 8 --seed 1 --json /results/client.json
    volumes:
      - results:/results
    restart: "no"
    deploy:
      resources:
        limits:
          cpus: "1"
          memory: 256m

  prometheus:
    image: prom/prometheus:v2.45.0
    volumes:
      - ./prometheus.yml:/etc/prometheus/prometheus.yml:ro
    ports:
      - "9090:9090"
    # No depends_on: a replica that is down or still warming is what the on-call needs to see.
    restart: unless-stopped
    deploy:
      resources:
        limits:
          cpus: "1"
          memory: 1g

volumes:
  redis-data: {}
  results: {}
