# lipcart-server image. Two stages: the build stage compiles the service on Debian 12 with the
# -dev packages (tests and benchmarks off); the runtime stage holds only the runtime
# libraries, the two binaries, the default model and a non-root user.
#
#   docker build -t lipcart -f deploy/Dockerfile .        # from the repository root
#   podman build --format docker -t lipcart -f deploy/Dockerfile .
#
# BASE_IMAGE lets a machine without Docker Hub build from a local Debian 12 image
# (deploy/test-image.sh imports a debootstrap one as localhost/debian:bookworm).
ARG BASE_IMAGE=debian:bookworm

FROM ${BASE_IMAGE} AS build
ARG BUILD_JOBS=2
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake ninja-build pkg-config \
      libeigen3-dev libspdlog-dev libfmt-dev libcli11-dev \
      libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler prometheus-cpp-dev \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
# One layer of sources: .dockerignore lets through only what the build reads, so a docs or
# test edit keeps the cache (and vfs storage, which copies every layer, stays small).
COPY . .
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DLIPCART_BUILD_TESTS=OFF -DLIPCART_BUILD_BENCHMARKS=OFF \
 && cmake --build /build -j"${BUILD_JOBS}" --target lipcart-server lipcart-client \
 && mkdir -p /out \
 && strip -o /out/lipcart-server /build/server/lipcart-server \
 && strip -o /out/lipcart-client /build/client/lipcart-client

FROM ${BASE_IMAGE}
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libgrpc++1.51 libprotobuf32 libspdlog1.10 libfmt9 \
      libprometheus-cpp-core1.0 libprometheus-cpp-pull1.0 \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /usr/share/doc/* /usr/share/man/* \
 && useradd --system --uid 10001 --user-group --no-create-home --home-dir /nonexistent \
      --shell /usr/sbin/nologin lipcart
COPY --from=build /out/ /usr/local/bin/
COPY models/default/model.lcm /models/default/model.lcm
# Fails the build if a runtime library is missing from the list above.
RUN ! ldd /usr/local/bin/lipcart-server /usr/local/bin/lipcart-client | grep "not found"

# Every flag of lipcart-server has an env var (docs/service.md, docs/deploy.md).
ENV LIPCART_LISTEN=0.0.0.0:50051 \
    LIPCART_METRICS=0.0.0.0:9464 \
    LIPCART_MODELS_DIR=/models \
    LIPCART_DEFAULT_MODEL=lipcart-default \
    LIPCART_LOG_LEVEL=info \
    LIPCART_SHUTDOWN_GRACE=10
# 50051: gRPC (lipcart.v1.Animator, grpc.health.v1.Health, reflection); 9464: /metrics.
EXPOSE 50051 9464
USER 10001:10001
# The project's own client; the port follows LIPCART_LISTEN.
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD lipcart-client health --server "127.0.0.1:${LIPCART_LISTEN##*:}" >/dev/null || exit 1
# SIGTERM drains: health NOT_SERVING, no new calls, open streams get LIPCART_SHUTDOWN_GRACE s.
STOPSIGNAL SIGTERM
ENTRYPOINT ["lipcart-server"]
