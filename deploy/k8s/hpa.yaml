# Scales the replicas on CPU: synthesis is CPU-bound and each stream costs about the same,
# so CPU tracks open streams. With a Prometheus adapter, lipcart_streams_active per pod is a
# more direct target (see docs/deploy.md).
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: lipcart
  labels:
    app.kubernetes.io/name: lipcart
    app.kubernetes.io/component: server
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: lipcart
  minReplicas: 3
  maxReplicas: 20
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 60
  behavior:
    scaleUp:
      stabilizationWindowSeconds: 0
      policies:
        - {type: Percent, value: 100, periodSeconds: 30}
    # Scaling down drains pods (open streams finish first); do it slowly.
    scaleDown:
      stabilizationWindowSeconds: 300
      policies:
        - {type: Pods, value: 1, periodSeconds: 60}
