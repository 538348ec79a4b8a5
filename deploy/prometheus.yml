# File: deploy/prometheus.yml
# Scrapes every vts-server replica's metrics endpoint (--metrics_address 0.0.0.0:9464) and HAProxy's
# Prometheus exporter (/metrics on the stats port, 8404) inside the compose network. A replica's
# series carry its instance label; sum over instances for the fleet.
global:
  scrape_interval: 5s
scrape_configs:
  - job_name: vts-server
    metrics_path: /metrics
    static_configs:
      - targets: ["replica1:9464", "replica2:9464", "replica3:9464"]
  - job_name: haproxy
    metrics_path: /metrics
    static_configs:
      - targets: ["proxy:8404"]
