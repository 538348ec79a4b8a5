# File: deploy/Dockerfile
# The planning service image: Debian bookworm, the project's own install and build scripts, and
# vts-server serving the shipped models directory. Health is checked through grpc.health.v1 by
# vts-health (grpc_health_probe is not packaged in Debian). Build from the repository root:
#   docker build -f deploy/Dockerfile -t vts:latest .
FROM debian:bookworm

ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /opt/vts
COPY scripts/install_deps.sh scripts/install_deps.sh
RUN ./scripts/install_deps.sh && rm -rf /var/lib/apt/lists/*

COPY . .
RUN rm -rf build && ./scripts/build.sh

EXPOSE 50051 9464
HEALTHCHECK --interval=10s --timeout=5s --start-period=60s --retries=3 \
  CMD ["/opt/vts/build/bin/vts-health", "--server", "127.0.0.1:50051", "--timeout_s", "3"]
ENTRYPOINT ["/opt/vts/build/bin/vts-server"]
CMD ["--listen", "0.0.0.0:50051", "--models", "/opt/vts/models", "--metrics_port", "9464", \
     "--workers", "2", "--max_sessions", "1000", "--drain_timeout_s", "10"]
