# Prometheus for deploy/compose.yaml: scrapes every replica's /metrics (LIPCART_METRICS,
# port 9464). Metric names: docs/service.md, "Metrics".
global:
  scrape_interval: 5s
  evaluation_interval: 15s

scrape_configs:
  - job_name: lipcart
    metrics_path: /metrics
    static_configs:
      - targets: ["lipcart-1:9464", "lipcart-2:9464", "lipcart-3:9464"]
