# File: deploy/Dockerfile
# Images of the planning service, built from the repository root:
#   docker build -f deploy/Dockerfile --target runtime --build-arg VTS_VERSION=$(git describe --always --dirty) -t vts:local .
#   docker build -f deploy/Dockerfile --target tools -t vts-tools:local .
#
# build:   compilers and -dev packages; compiles the serving binaries (no tests, no benchmarks, no
#          LibTorch: vts-server links none).
# runtime: Debian slim with only the shared libraries vts-server, vts-health and vts-client load
#          (the list below is what `ldd` names, mapped to packages with `dpkg -S`; the ctest
#          deploy_runtime_packages checks both that it resolves on bookworm and that it covers
#          every library the built binaries need), a non-root user, the shipped model bundles as
#          the default content of the /opt/vts/models volume, and a grpc.health.v1 HEALTHCHECK.
# tools:   the build stage plus LibTorch, with vts-train and vts-eval, for training and evaluating
#          bundles into a mounted models directory. Large; never deployed.
ARG DEBIAN_IMAGE=debian:12.11-slim

FROM ${DEBIAN_IMAGE} AS build
ENV DEBIAN_FRONTEND=noninteractive
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      build-essential cmake ninja-build pkg-config \
      libabsl-dev libeigen3-dev libopencv-dev nlohmann-json3-dev \
      libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc \
      prometheus-cpp-dev libhiredis-dev \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# .dockerignore keeps .git out, so the version comes in as an argument (vts_build_info reports it).
ARG VTS_VERSION=unknown
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DVTS_BUILD_TESTS=OFF \
      -DVTS_BUILD_BENCHMARKS=OFF -DVTS_WITH_TORCH=OFF -DVTS_GIT_VERSION="${VTS_VERSION}" \
 && cmake --build build --target vts-server vts-health vts-client vts-loadgen

FROM build AS tools
RUN apt-get update \
 && apt-get install -y --no-install-recommends libtorch-dev libopenblas0-pthread \
 && rm -rf /var/lib/apt/lists/*
RUN cmake -S . -B build -DVTS_WITH_TORCH=ON \
 && cmake --build build --target vts-train vts-eval \
 && cp build/bin/vts-train build/bin/vts-eval /usr/local/bin/
WORKDIR /work
ENTRYPOINT ["/usr/local/bin/vts-eval"]

FROM ${DEBIAN_IMAGE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libabsl20220623 libgrpc++1.51 libgrpc29 libprotobuf32 \
      libopencv-core406 libopencv-imgproc406 libopencv-imgcodecs406 \
      libprometheus-cpp-core1.0 libhiredis0.14 libstdc++6 \
 && rm -rf /var/lib/apt/lists/*
# A fixed uid so that a bind-mounted models directory can be made readable to it on the host.
RUN groupadd --system --gid 10001 vts \
 && useradd --system --uid 10001 --gid vts --home-dir /opt/vts --no-create-home \
      --shell /usr/sbin/nologin vts
COPY --from=build /src/build/bin/vts-server /src/build/bin/vts-health /src/build/bin/vts-client \
     /src/build/bin/vts-loadgen /usr/local/bin/
# A named volume mounted here starts as a copy of the shipped bundles; a bind mount replaces them.
COPY --chown=root:root models /opt/vts/models
VOLUME ["/opt/vts/models"]
USER vts:vts
WORKDIR /opt/vts
EXPOSE 50051 9464
HEALTHCHECK --interval=10s --timeout=5s --start-period=60s --retries=3 \
  CMD ["/usr/local/bin/vts-health", "--server", "127.0.0.1:50051", "--timeout_s", "3"]
ENTRYPOINT ["/usr/local/bin/vts-server"]
CMD ["--listen", "0.0.0.0:50051", "--models", "/opt/vts/models", "--require_models", \
     "--model_poll_s", "30", "--metrics_address", "0.0.0.0:9464", \
     "--workers", "2", "--max_sessions", "1000", "--drain_timeout_s", "10"]
