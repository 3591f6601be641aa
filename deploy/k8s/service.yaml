# Two ways in. `lipcart` is a ClusterIP Service: kube-proxy balances TCP connections, so
# every stream of one client connection lands on the same pod; use it behind an L7 (HTTP/2
# aware) proxy or ingress that balances per call. `lipcart-headless` resolves to every Ready
# pod's address, for client-side balancing: a gRPC client with target
#   dns:///lipcart-headless.<namespace>.svc.cluster.local:50051
# and service config {"loadBalancingConfig": [{"round_robin": {}}]} opens a connection to
# each pod and spreads its calls over them (it re-resolves when a pod goes away).
apiVersion: v1
kind: Service
metadata:
  name: lipcart
  labels:
    app.kubernetes.io/name: lipcart
    app.kubernetes.io/component: server
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: lipcart
    app.kubernetes.io/component: server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: kubernetes.io/h2c
    - name: metrics
      port: 9464
      targetPort: metrics
      protocol: TCP
      appProtocol: http
---
apiVersion: v1
kind: Service
metadata:
  name: lipcart-headless
  labels:
    app.kubernetes.io/name: lipcart
    app.kubernetes.io/component: server
spec:
  clusterIP: None
  # Only Ready pods (SERVING, not draining) are in the DNS answer.
  publishNotReadyAddresses: false
  selector:
    app.kubernetes.io/name: lipcart
    app.kubernetes.io/component: server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: kubernetes.io/h2c
