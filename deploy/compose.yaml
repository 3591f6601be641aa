# lipcart scaled out on one host: three lipcart-server replicas behind nginx (gRPC load
# balancer, Debian's nginx) and Prometheus scraping the replicas. nginx starts only once
# every replica's health check (the image's `lipcart-client health`) passes.
#
#   docker compose -f deploy/compose.yaml up -d --build     # or: podman-compose -f ...
#   lipcart-client health --server 127.0.0.1:50051          # through nginx
#   open http://127.0.0.1:9090                              # Prometheus
#
# A fourth replica: copy the lipcart-3 block as lipcart-4 and add it to deploy/nginx.conf
# and deploy/prometheus.yml (docs/deploy.md, "Scaling out").
name: lipcart

x-lipcart: &lipcart
  image: localhost/lipcart:latest
  build:
    context: ..
    dockerfile: deploy/Dockerfile
    args:
      BASE_IMAGE: debian:bookworm
  environment:
    LIPCART_LISTEN: 0.0.0.0:50051
    LIPCART_METRICS: 0.0.0.0:9464
    LIPCART_MODELS_DIR: /models
    LIPCART_DEFAULT_MODEL: lipcart-default
    LIPCART_LOG_LEVEL: info
    LIPCART_SHUTDOWN_GRACE: "10"
    LIPCART_MAX_STREAMS: "4096"
  # Only the gRPC and metrics ports are reached, and only from inside the compose network.
  expose: ["50051", "9464"]
  healthcheck:
    test: ["CMD", "lipcart-client", "health", "--server", "127.0.0.1:50051"]
    interval: 10s
    timeout: 3s
    start_period: 5s
    start_interval: 1s
    retries: 3
  # SIGTERM drains for LIPCART_SHUTDOWN_GRACE (10 s); compose waits 5 s more before SIGKILL.
  stop_signal: SIGTERM
  stop_grace_period: 15s
  read_only: true
  cap_drop: [ALL]
  security_opt: ["no-new-privileges:true"]
  restart: unless-stopped

services:
  lipcart-1: *lipcart
  lipcart-2: *lipcart
  lipcart-3: *lipcart

  nginx:
    build:
      context: .
      dockerfile_inline: |
        ARG BASE_IMAGE=debian:bookworm
        FROM ${BASE_IMAGE}
        RUN apt-get update \
         && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends nginx \
         && rm -rf /var/lib/apt/lists/*
        COPY nginx.conf /etc/nginx/nginx.conf
        EXPOSE 50051
        STOPSIGNAL SIGQUIT
        CMD ["nginx", "-g", "daemon off;"]
    image: localhost/lipcart-nginx:latest
    ports: ["127.0.0.1:50051:50051"]
    depends_on:
      lipcart-1: {condition: service_healthy}
      lipcart-2: {condition: service_healthy}
      lipcart-3: {condition: service_healthy}
    restart: unless-stopped

  prometheus:
    image: docker.io/prom/prometheus:v2.53.0
    command: ["--config.file=/etc/prometheus/prometheus.yml", "--storage.tsdb.retention.time=2d"]
    volumes:
      - ./prometheus.yml:/etc/prometheus/prometheus.yml:ro
    ports: ["127.0.0.1:9090:9090"]
    depends_on:
      lipcart-1: {condition: service_healthy}
      lipcart-2: {condition: service_healthy}
      lipcart-3: {condition: service_healthy}
    restart: unless-stopped
