# File: deploy/prometheus.yml
# Scrapes vts-server's metrics endpoint (--metrics_port 9464) inside the compose network.
global:
  scrape_interval: 5s
scrape_configs:
  - job_name: vts-server
    metrics_path: /metrics
    static_configs:
      - targets: ["server:9464"]
