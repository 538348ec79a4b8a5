# File: deploy/docker-compose.yml
# vts-server, a one-shot vts-client evaluation job against it, and Prometheus scraping the server's
# metrics port. Validate offline with: docker-compose -f deploy/docker-compose.yml config -q
# Run (where a container engine exists): docker-compose -f deploy/docker-compose.yml up --build
version: "3.8"

services:
  server:
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    image: vts:latest
    command: ["--listen", "0.0.0.0:50051", "--models", "/opt/vts/models", "--metrics_port", "9464",
              "--workers", "2", "--max_sessions", "1000", "--idle_timeout_s", "600",
              "--drain_timeout_s", "10"]
    ports:
      - "50051:50051"
      - "9464:9464"
    stop_signal: SIGTERM
    stop_grace_period: 15s
    healthcheck:
      test: ["CMD", "/opt/vts/build/bin/vts-health", "--server", "127.0.0.1:50051"]
      interval: 10s
      timeout: 5s
      retries: 3
      start_period: 60s

  client:
    image: vts:latest
    depends_on:
      - server
    entrypoint: ["/bin/sh", "-c"]
    command:
      - >-
        /opt/vts/build/bin/vts-health --server server:50051 --wait_s 120 &&
        /opt/vts/build/bin/vts-client --server server:50051 --domain floor --model floor/oracle
        --episodes 100 --concurrency 4 --seed 1 --json /results/client.json
    volumes:
      - results:/results
    restart: "no"

  prometheus:
    image: prom/prometheus:latest
    volumes:
      - ./prometheus.yml:/etc/prometheus/prometheus.yml:ro
    ports:
      - "9090:9090"
    depends_on:
      - server

volumes:
  results: {}
