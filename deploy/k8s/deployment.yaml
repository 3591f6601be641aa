# lipcart-server on Kubernetes: stateless replicas (the models are read-only, inside the
# image), probed with the native gRPC probe on grpc.health.v1.Health, drained on SIGTERM.
# Needs Kubernetes >= 1.24 for grpc probes (GA in 1.27). docs/deploy.md explains the numbers.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: lipcart
  labels:
    app.kubernetes.io/name: lipcart
    app.kubernetes.io/component: server
spec:
  replicas: 3  # the HorizontalPodAutoscaler (hpa.yaml) takes over from here
  revisionHistoryLimit: 5
  selector:
    matchLabels:
      app.kubernetes.io/name: lipcart
      app.kubernetes.io/component: server
  # A model update is a new image: each new pod must be Ready before an old one is told
  # to stop, and an old pod keeps its open streams until they finish (docs/deploy.md).
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxSurge: 1
      maxUnavailable: 0
  minReadySeconds: 5
  template:
    metadata:
      labels:
        app.kubernetes.io/name: lipcart
        app.kubernetes.io/component: server
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      # preStop (5 s) + LIPCART_SHUTDOWN_GRACE (30 s) + 5 s slack: the kubelet never
      # SIGKILLs a pod that is still draining.
      terminationGracePeriodSeconds: 40
      automountServiceAccountToken: false
      enableServiceLinks: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: lipcart
              app.kubernetes.io/component: server
      containers:
        - name: lipcart-server
          image: registry.example.com/lipcart:0.1.0  # your registry and tag
          imagePullPolicy: IfNotPresent
          env:
            - {name: LIPCART_LISTEN, value: "0.0.0.0:50051"}
            - {name: LIPCART_METRICS, value: "0.0.0.0:9464"}
            - {name: LIPCART_MODELS_DIR, value: /models}
            - {name: LIPCART_DEFAULT_MODEL, value: lipcart-default}
            - {name: LIPCART_LOG_LEVEL, value: info}
            # Longer than the longest utterance a client animates in one call.
            - {name: LIPCART_SHUTDOWN_GRACE, value: "30"}
            - {name: LIPCART_MAX_STREAMS, value: "4096"}
          ports:
            - {name: grpc, containerPort: 50051, protocol: TCP}
            - {name: metrics, containerPort: 9464, protocol: TCP}
          # Placeholder sizes until docs/benchmarks.md gives streams per core; one replica
          # is one process with one model, so scale with replicas, not with bigger pods.
          resources:
            requests:
              cpu: "1"
              memory: 256Mi
            limits:
              cpu: "2"
              memory: 512Mi
          # Models load before the port opens, so SERVING means ready.
          startupProbe:
            grpc: {port: 50051}
            periodSeconds: 1
            failureThreshold: 30
          # NOT_SERVING from the start of a drain takes the pod out of the Service.
          readinessProbe:
            grpc: {port: 50051}
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
            successThreshold: 1
          livenessProbe:
            grpc: {port: 50051}
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          lifecycle:
            # Endpoints and load balancers drop the pod while it still accepts calls;
            # then SIGTERM starts the drain.
            preStop:
              exec:
                command: ["sleep", "5"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
