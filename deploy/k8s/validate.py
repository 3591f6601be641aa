#!/usr/bin/env python3
"""Offline check of the Kubernetes manifests in deploy/k8s (no cluster, no network).

`kubectl apply --dry-run=client` still asks an API server for its resource types, so it
cannot run here. This is a schema check of our own instead, with Debian's python3-yaml:

* every document parses, has a known apiVersion/kind pair, metadata.name and labels;
* every mapping we write is checked against the fields the Kubernetes API defines for it
  (a misspelt or misplaced key is an error, as with kubectl's strict validation), and the
  types of the values (integers, strings, lists, quantities);
* cross references hold: selectors match the pod labels, Service targetPorts and probe
  ports name or number a container port, the HPA and PDB point at the Deployment;
* the deployment rules of docs/deploy.md: gRPC readiness and liveness probes, requests and
  limits (requests <= limits), non-root, read-only root filesystem, no privilege
  escalation, a headless Service, maxUnavailable 0, and terminationGracePeriodSeconds
  covering preStop plus LIPCART_SHUTDOWN_GRACE.

  python3 deploy/k8s/validate.py            # every *.yaml in deploy/k8s
  python3 deploy/k8s/validate.py FILE...

Exit status 0 when everything holds, 1 with one line per problem otherwise.
"""
import glob
import os
import re
import sys

import yaml

KINDS = {
    "Deployment": "apps/v1",
    "Service": "v1",
    "HorizontalPodAutoscaler": "autoscaling/v2",
    "PodDisruptionBudget": "policy/v1",
    "Kustomization": "kustomize.config.k8s.io/v1beta1",
}

# Field schemas: dict = object with these keys (value = schema of the key), list = array of
# that schema, type = leaf of that type, "quantity" = a resource quantity, "intorstr" = an
# int-or-string, None = any value (not checked further).
STR, INT, BOOL = str, int, bool
LABELS = {"*": STR}
META = {"name": STR, "namespace": STR, "labels": LABELS, "annotations": LABELS}
SELECTOR = {"matchLabels": LABELS, "matchExpressions": None}
GRPC_ACTION = {"port": INT, "service": STR}
PROBE = {
    "grpc": GRPC_ACTION, "httpGet": None, "tcpSocket": None, "exec": None,
    "initialDelaySeconds": INT, "periodSeconds": INT, "timeoutSeconds": INT,
    "failureThreshold": INT, "successThreshold": INT, "terminationGracePeriodSeconds": INT,
}
HANDLER = {"exec": {"command": [STR]}, "httpGet": None, "tcpSocket": None, "sleep": {"seconds": INT}}
CONTAINER = {
    "name": STR, "image": STR, "imagePullPolicy": STR, "command": [STR], "args": [STR],
    "workingDir": STR,
    "env": [{"name": STR, "value": STR, "valueFrom": None}],
    "envFrom": None,
    "ports": [{"name": STR, "containerPort": INT, "protocol": STR, "hostPort": INT}],
    "resources": {"requests": {"cpu": "quantity", "memory": "quantity"},
                  "limits": {"cpu": "quantity", "memory": "quantity"}},
    "startupProbe": PROBE, "readinessProbe": PROBE, "livenessProbe": PROBE,
    "lifecycle": {"preStop": HANDLER, "postStart": HANDLER},
    "securityContext": {
        "allowPrivilegeEscalation": BOOL, "readOnlyRootFilesystem": BOOL, "privileged": BOOL,
        "runAsNonRoot": BOOL, "runAsUser": INT, "runAsGroup": INT,
        "capabilities": {"drop": [STR], "add": [STR]}, "seccompProfile": {"type": STR},
    },
    "volumeMounts": None, "terminationMessagePolicy": STR,
}
POD_SPEC = {
    "containers": [CONTAINER], "initContainers": [CONTAINER],
    "terminationGracePeriodSeconds": INT, "automountServiceAccountToken": BOOL,
    "enableServiceLinks": BOOL, "serviceAccountName": STR,
    "securityContext": {"runAsNonRoot": BOOL, "runAsUser": INT, "runAsGroup": INT,
                        "fsGroup": INT, "seccompProfile": {"type": STR}},
    "topologySpreadConstraints": [{"maxSkew": INT, "topologyKey": STR,
                                   "whenUnsatisfiable": STR, "labelSelector": SELECTOR}],
    "affinity": None, "nodeSelector": LABELS, "tolerations": None, "volumes": None,
    "priorityClassName": STR,
}
SCHEMAS = {
    "Deployment": {
        "apiVersion": STR, "kind": STR, "metadata": META,
        "spec": {
            "replicas": INT, "revisionHistoryLimit": INT, "minReadySeconds": INT,
            "progressDeadlineSeconds": INT, "selector": SELECTOR,
            "strategy": {"type": STR,
                         "rollingUpdate": {"maxSurge": "intorstr", "maxUnavailable": "intorstr"}},
            "template": {"metadata": META, "spec": POD_SPEC},
        },
    },
    "Service": {
        "apiVersion": STR, "kind": STR, "metadata": META,
        "spec": {
            "type": STR, "clusterIP": STR, "selector": LABELS, "publishNotReadyAddresses": BOOL,
            "sessionAffinity": STR,
            "ports": [{"name": STR, "port": INT, "targetPort": "intorstr", "protocol": STR,
                       "appProtocol": STR, "nodePort": INT}],
        },
    },
    "HorizontalPodAutoscaler": {
        "apiVersion": STR, "kind": STR, "metadata": META,
        "spec": {
            "scaleTargetRef": {"apiVersion": STR, "kind": STR, "name": STR},
            "minReplicas": INT, "maxReplicas": INT,
            "metrics": [{"type": STR,
                         "resource": {"name": STR,
                                      "target": {"type": STR, "averageUtilization": INT,
                                                 "averageValue": "quantity"}},
                         "pods": None, "object": None, "external": None}],
            "behavior": {d: {"stabilizationWindowSeconds": INT, "selectPolicy": STR,
                             "policies": [{"type": STR, "value": INT, "periodSeconds": INT}]}
                         for d in ("scaleUp", "scaleDown")},
        },
    },
    "PodDisruptionBudget": {
        "apiVersion": STR, "kind": STR, "metadata": META,
        "spec": {"minAvailable": "intorstr", "maxUnavailable": "intorstr", "selector": SELECTOR,
                 "unhealthyPodEvictionPolicy": STR},
    },
    "Kustomization": {"apiVersion": STR, "kind": STR, "resources": [STR], "images": None,
                      "namespace": STR, "commonLabels": LABELS, "labels": None},
}

QUANTITY = re.compile(r"^[0-9]+(\.[0-9]+)?(m|k|M|G|T|Ki|Mi|Gi|Ti)?$")
UNITS = {"": 1, "m": 1e-3, "k": 1e3, "M": 1e6, "G": 1e9, "T": 1e12,
         "Ki": 2**10, "Mi": 2**20, "Gi": 2**30, "Ti": 2**40}

problems = []


def problem(where, msg):
    problems.append(f"{where}: {msg}")


def quantity(v):
    m = QUANTITY.match(str(v))
    return float(str(v)[: m.start(2)] if m.group(2) else v) * UNITS[m.group(2) or ""]


def check(value, schema, where):
    if schema is None:
        return
    if isinstance(schema, dict):
        if not isinstance(value, dict):
            return problem(where, f"want an object, got {type(value).__name__}")
        for k, v in value.items():
            if k in schema:
                check(v, schema[k], f"{where}.{k}")
            elif "*" in schema:
                check(v, schema["*"], f"{where}.{k}")
            else:
                problem(where, f"unknown field '{k}'")
    elif isinstance(schema, list):
        if not isinstance(value, list):
            return problem(where, f"want a list, got {type(value).__name__}")
        for i, v in enumerate(value):
            check(v, schema[0], f"{where}[{i}]")
    elif schema == "quantity":
        if isinstance(value, bool) or not QUANTITY.match(str(value)):
            problem(where, f"'{value}' is not a resource quantity")
    elif schema == "intorstr":
        if isinstance(value, bool) or not isinstance(value, (int, str)):
            problem(where, f"want an integer or a string, got {value!r}")
    elif schema is INT:
        if isinstance(value, bool) or not isinstance(value, int):
            problem(where, f"want an integer, got {value!r}")
    elif not isinstance(value, schema) or (schema is INT and isinstance(value, bool)):
        problem(where, f"want {schema.__name__}, got {value!r}")


def selects(selector, labels):
    return bool(selector) and all(labels.get(k) == v for k, v in selector.items())


def check_deployment(doc, where):
    spec = doc.get("spec", {})
    pod = spec.get("template", {})
    labels = pod.get("metadata", {}).get("labels", {})
    if not selects(spec.get("selector", {}).get("matchLabels"), labels):
        problem(where, "spec.selector.matchLabels does not select the pod template's labels")
    ru = spec.get("strategy", {}).get("rollingUpdate", {})
    if spec.get("strategy", {}).get("type") != "RollingUpdate" or ru.get("maxUnavailable") != 0:
        problem(where, "want a RollingUpdate with maxUnavailable 0 (new pod Ready first)")
    ps = pod.get("spec", {})
    psc = ps.get("securityContext", {})
    containers = ps.get("containers") or []
    if not containers:
        problem(where, "no containers")
    for c in containers:
        cw = f"{where} container {c.get('name')}"
        ports = {p.get("name"): p.get("containerPort") for p in c.get("ports", [])}
        for probe in ("readinessProbe", "livenessProbe"):
            p = c.get(probe)
            if not p or "grpc" not in p:
                problem(cw, f"{probe} must be a native grpc probe")
            elif p["grpc"].get("port") not in ports.values():
                problem(cw, f"{probe}.grpc.port {p['grpc'].get('port')} is no container port")
        res = c.get("resources", {})
        for r in ("cpu", "memory"):
            req, lim = res.get("requests", {}).get(r), res.get("limits", {}).get(r)
            if req is None or lim is None:
                problem(cw, f"resources need both a request and a limit for {r}")
            elif quantity(req) > quantity(lim):
                problem(cw, f"{r} request {req} exceeds its limit {lim}")
        sc = c.get("securityContext", {})
        if not (sc.get("runAsNonRoot", psc.get("runAsNonRoot")) and
                sc.get("runAsUser", psc.get("runAsUser", 0)) != 0):
            problem(cw, "must run as a non-root user (runAsNonRoot and a non-zero runAsUser)")
        if sc.get("readOnlyRootFilesystem") is not True:
            problem(cw, "readOnlyRootFilesystem must be true")
        if sc.get("allowPrivilegeEscalation") is not False:
            problem(cw, "allowPrivilegeEscalation must be false")
        if "ALL" not in sc.get("capabilities", {}).get("drop", []):
            problem(cw, "capabilities.drop must contain ALL")
        env = {e.get("name"): e.get("value") for e in c.get("env", [])}
        grace = float(env.get("LIPCART_SHUTDOWN_GRACE", "10"))
        pre = 0
        cmd = c.get("lifecycle", {}).get("preStop", {}).get("exec", {}).get("command", [])
        if len(cmd) == 2 and cmd[0] == "sleep":
            pre = float(cmd[1])
        pre += c.get("lifecycle", {}).get("preStop", {}).get("sleep", {}).get("seconds", 0)
        tgp = ps.get("terminationGracePeriodSeconds", 30)
        if tgp < pre + grace:
            problem(cw, f"terminationGracePeriodSeconds {tgp} < preStop {pre:g} s + "
                        f"LIPCART_SHUTDOWN_GRACE {grace:g} s: draining pods would be killed")
    return labels, {p.get("name"): p.get("containerPort")
                    for c in containers for p in c.get("ports", [])}


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    files = argv[1:] or sorted(glob.glob(os.path.join(here, "*.yaml")))
    docs = []
    for f in files:
        try:
            with open(f) as fh:
                loaded = [d for d in yaml.safe_load_all(fh) if d is not None]
        except (OSError, yaml.YAMLError) as e:
            problem(f, f"cannot read: {e}")
            continue
        for i, d in enumerate(loaded):
            where = f"{os.path.basename(f)}#{i} {d.get('kind')}/{d.get('metadata', {}).get('name')}"
            kind = d.get("kind")
            if kind not in KINDS:
                problem(where, f"unknown kind {kind!r}")
                continue
            if d.get("apiVersion") != KINDS[kind]:
                problem(where, f"apiVersion {d.get('apiVersion')!r}, want {KINDS[kind]!r}")
            check(d, SCHEMAS[kind], where)
            if kind != "Kustomization":
                if not d.get("metadata", {}).get("name"):
                    problem(where, "metadata.name missing")
                if not d.get("metadata", {}).get("labels"):
                    problem(where, "metadata.labels missing")
            docs.append((where, d, f))

    deployments = {d["metadata"]["name"]: check_deployment(d, w)
                   for w, d, _ in docs if d["kind"] == "Deployment"}
    if len(deployments) != 1:
        problem("deploy/k8s", f"want one Deployment, found {len(deployments)}")
    labels, ports = next(iter(deployments.values()), ({}, {}))
    services = [(w, d) for w, d, _ in docs if d["kind"] == "Service"]
    for w, d in services:
        s = d.get("spec", {})
        if not selects(s.get("selector"), labels):
            problem(w, "selector does not select the Deployment's pods")
        for p in s.get("ports", []):
            t = p.get("targetPort", p.get("port"))
            if t not in ports and t not in ports.values():
                problem(w, f"targetPort {t!r} is no container port of the Deployment")
    if not any(d.get("spec", {}).get("clusterIP") == "None" for _, d in services):
        problem("deploy/k8s", "no headless Service (clusterIP: None)")
    if not any(d.get("spec", {}).get("clusterIP") != "None" for _, d in services):
        problem("deploy/k8s", "no ClusterIP Service")
    for w, d, _ in docs:
        s = d.get("spec", {})
        if d["kind"] == "HorizontalPodAutoscaler":
            ref = s.get("scaleTargetRef", {})
            if ref.get("kind") != "Deployment" or ref.get("name") not in deployments:
                problem(w, f"scaleTargetRef {ref} is not the Deployment")
            if not 1 <= s.get("minReplicas", 1) <= s.get("maxReplicas", 0):
                problem(w, "want 1 <= minReplicas <= maxReplicas")
            if s.get("minReplicas", 1) < 2:
                problem(w, "minReplicas < 2 leaves no replica during a disruption")
        if d["kind"] == "PodDisruptionBudget":
            if not selects(s.get("selector", {}).get("matchLabels"), labels):
                problem(w, "selector does not select the Deployment's pods")
            if ("minAvailable" in s) == ("maxUnavailable" in s):
                problem(w, "set exactly one of minAvailable and maxUnavailable")
        if d["kind"] == "Kustomization":
            listed = set(d.get("resources", []))
            present = {os.path.basename(f) for _, x, f in docs if x["kind"] != "Kustomization"}
            if listed != present:
                problem(w, f"resources {sorted(listed)} differ from the manifests {sorted(present)}")

    for p in problems:
        print(f"validate: {p}")
    kinds = ", ".join(f"{d['kind']}/{d.get('metadata', {}).get('name', '-')}" for _, d, _ in docs)
    print(f"validate: {len(docs)} documents in {len(files)} files, {len(problems)} problems: {kinds}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
