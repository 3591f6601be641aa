# Voluntary disruptions (node drains, upgrades) take down at most one lipcart pod at a time;
# each one drains its open streams before it exits.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: lipcart
  labels:
    app.kubernetes.io/name: lipcart
    app.kubernetes.io/component: server
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: lipcart
      app.kubernetes.io/component: server
