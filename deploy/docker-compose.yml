# File: deploy/docker-compose.yml
# A replica fleet: Redis holding every session, three vts-server replicas that any call can reach,
# HAProxy balancing each gRPC call across them (deploy/haproxy.cfg), Prometheus scraping every
# replica and the proxy, and a one-shot vts-client evaluation through the proxy.
# Validate offline with: docker-compose -f deploy/docker-compose.yml config -q
# Run (where a container engine exists):
#   scripts/make_compose_secrets.sh          # once: random tokens and Redis password in secrets/
#   docker-compose -f deploy/docker-compose.yml up --build
# Clients reach the fleet at port 50051 of the host (the proxy), on every interface, with a bearer
# token of secrets/tokens; every other published port (HAProxy's stats, Prometheus) is bound to
# 127.0.0.1, and Redis and the replicas publish none. TLS: docs/operations.md ("Compose").
# docs/scaling.md sizes the fleet.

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
  # Secrets (secrets/, from scripts/make_compose_secrets.sh), mounted under /run/secrets/: the
  # store URL with Redis's password (--session_store_file keeps it out of ps) and the tenants'
  # tokens (every RPC but health needs one; SIGHUP re-reads the file).
  command: ["--listen", "0.0.0.0:50051", "--models", "/opt/vts/models", "--require_models",
            "--model_poll_s", "30", "--metrics_address", "0.0.0.0:9464",
            "--session_store_file", "/run/secrets/session_store",
            "--auth_tokens_file", "/run/secrets/vts_tokens", "--workers", "2",
            "--max_sessions", "1000", "--idle_timeout_s", "600", "--drain_sessions_s", "0",
            "--lame_duck_s", "2", "--drain_timeout_s", "10"]
  secrets:
    - session_store
    - vts_tokens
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
    # requirepass comes from the redis_password secret. Redis reads no password file, so this
    # wrapper hands it over as a config file on standard input (`redis-server -`, read before the
    # options after it): the password is in no process's arguments (ps) and on no disk. It must
    # be 16 or more of A-Za-z0-9._~- (no quoting here, no percent-encoding in the replicas' URL).
    # docker-entrypoint.sh then runs Redis as the redis user, as the image's own command does.
    # (Compose turns $$ into $.)
    command:
      - sh
      - -c
      - |
        set -eu
        password=$$(cat /run/secrets/redis_password)
        case "$$password" in
          *[!A-Za-z0-9._~-]*)
            echo "redis: /run/secrets/redis_password may hold only A-Za-z0-9._~-" >&2; exit 1 ;;
        esac
        if [ $${#password} -lt 16 ]; then
          echo "redis: /run/secrets/redis_password needs 16+ characters (scripts/make_compose_secrets.sh)" >&2
          exit 1
        fi
        exec docker-entrypoint.sh redis-server - --appendonly yes --appendfsync always \
          --save "" --maxmemory-policy noeviction <<EOF
        requirepass $$password
        EOF
    secrets:
      - redis_password
    volumes:
      - redis-data:/data
    healthcheck:
      # redis-cli exits 0 on an error reply (NOAUTH too): only PONG counts. REDISCLI_AUTH keeps the
      # password out of redis-cli's arguments.
      test: ["CMD-SHELL",
             "REDISCLI_AUTH=\"$$(cat /run/secrets/redis_password)\" redis-cli ping | grep -q PONG"]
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
    # The client port is the one port on every interface (put TLS in front of it before it leaves
    # a trusted network: docs/operations.md); the stats page and its /metrics stay on loopback.
    ports:
      - "50051:50051"
      - "127.0.0.1:8404:8404"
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
    # The proxy has no probe of its own; vts-health below waits for it to route (health needs no
    # token); vts-client sends tenant client's.
    depends_on:
      proxy:
        condition: service_started
    entrypoint: ["/bin/sh", "-c"]
    command:
      - >-
        vts-health --server proxy:50051 --wait_s 120 &&
        vts-client --server proxy:50051 --token_file /run/secrets/vts_client_token
        --domain floor --model floor/oracle
        --episodes 100 --concurrency 8 --seed 1 --json /results/client.json
    secrets:
      - vts_client_token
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
      - "127.0.0.1:9090:9090"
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

# Files, not committed (git ignores secrets/): scripts/make_compose_secrets.sh writes random ones,
# deploy/secrets/README.md says what each holds. Compose bind-mounts each at /run/secrets/NAME.
secrets:
  vts_tokens:
    file: ./secrets/tokens
  vts_client_token:
    file: ./secrets/client_token
  redis_password:
    file: ./secrets/redis_password
  session_store:
    file: ./secrets/session_store
