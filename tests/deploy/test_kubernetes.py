"""deploy/k8s/: the manifests hold what a GPU cluster needs (checked against the fields of the
Kubernetes kinds they use), and podman kube play runs the server's pod template on the CPU
backend: it serves with the token from the mounted secret and passes its gRPC probe."""

from __future__ import annotations

import os
import subprocess

import pytest

from conftest import PODMAN, ROOT, free_port, health, needs_containers, run, wait_until_answering

import hvcast  # noqa: E402

yaml = pytest.importorskip("yaml", reason="needs python3-yaml")
K8S = ROOT / "deploy" / "k8s"

# The fields each object may have where these manifests use them (a subset of the Kubernetes
# API's own schema): an unknown or misspelt field fails, as kubectl's validation would.
CONTAINER = {"name", "image", "imagePullPolicy", "ports", "env", "volumeMounts", "resources",
             "readinessProbe", "livenessProbe", "startupProbe", "securityContext", "args", "command"}
PROBE = {"grpc", "tcpSocket", "httpGet", "initialDelaySeconds", "periodSeconds", "failureThreshold",
         "timeoutSeconds", "successThreshold"}
POD_SPEC = {"containers", "volumes", "securityContext", "nodeSelector", "tolerations", "hostNetwork"}
KINDS = {"Secret": {"apiVersion", "kind", "metadata", "type", "stringData", "data"},
         "Service": {"apiVersion", "kind", "metadata", "spec"},
         "StatefulSet": {"apiVersion", "kind", "metadata", "spec"},
         "Deployment": {"apiVersion", "kind", "metadata", "spec"}}


def documents():
    out = []
    for path in sorted(K8S.glob("*.yaml")):
        out += [(path.name, d) for d in yaml.safe_load_all(path.read_text()) if d]
    return out


def by_kind(kind):
    return [d for _, d in documents() if d["kind"] == kind]


def check_fields(obj, allowed, where):
    unknown = set(obj) - allowed
    assert not unknown, f"{where}: unknown field(s) {sorted(unknown)}"


def test_the_manifests_hold_what_a_gpu_cluster_needs():
    for name, d in documents():
        assert d["kind"] in KINDS, f"{name}: kind {d['kind']}"
        check_fields(d, KINDS[d["kind"]], f"{name} {d['kind']}")
        assert d["metadata"]["name"]
    (server,) = by_kind("StatefulSet")
    pod = server["spec"]["template"]["spec"]
    check_fields(pod, POD_SPEC, "server pod")
    assert server["spec"]["selector"]["matchLabels"].items() <= server["spec"]["template"]["metadata"]["labels"].items()
    (c,) = pod["containers"]
    check_fields(c, CONTAINER, "server container")
    assert c["resources"]["limits"]["nvidia.com/gpu"] == 1
    assert {"cpu", "memory"} <= set(c["resources"]["requests"])
    for probe in ("readinessProbe", "livenessProbe"):
        check_fields(c[probe], PROBE, probe)
        assert c[probe]["grpc"]["port"] == 50051, f"{probe} is the native gRPC health check"
    env = {e["name"]: e for e in c["env"]}
    assert env["HVCAST_REPLICA_ID"]["valueFrom"]["fieldRef"]["fieldPath"] == "metadata.name"
    token_file = env["HVCAST_API_TOKEN_FILE"]["value"]
    mounts = {m["name"]: m for m in c["volumeMounts"]}
    volumes = {v["name"]: v for v in pod["volumes"]}
    secret_mount = next(m for m in mounts.values() if token_file.startswith(m["mountPath"] + "/"))
    secret_name = volumes[secret_mount["name"]]["secret"]["secretName"]
    (secret,) = [s for s in by_kind("Secret") if s["metadata"]["name"] == secret_name]
    assert os.path.basename(token_file) in secret["stringData"]
    assert pod["securityContext"]["runAsNonRoot"] is True
    headless = next(s for s in by_kind("Service") if s["metadata"]["name"] == server["spec"]["serviceName"])
    assert headless["spec"]["clusterIP"] == "None"
    assert headless["spec"]["selector"].items() <= server["spec"]["template"]["metadata"]["labels"].items()
    (proxy,) = by_kind("Deployment")
    front = next(s for s in by_kind("Service") if s["metadata"]["name"] == "hvcast")
    assert front["spec"]["selector"].items() <= proxy["spec"]["template"]["metadata"]["labels"].items()
    assert proxy["spec"]["template"]["spec"]["volumes"][0]["configMap"]["name"] == "hvcast-proxy"


@needs_containers
def test_podman_kube_play_runs_the_servers_pod_on_the_cpu_backend(image, tmp_path):
    (server,) = by_kind("StatefulSet")
    (secret,) = by_kind("Secret")
    template = server["spec"]["template"]
    c = template["spec"]["containers"][0]
    port = free_port()
    # The same pod template as a Deployment (what podman plays), with what this machine needs:
    # the test's image; host networking (podman maps no ports here); the secret's files from a
    # folder (podman 4.3 crashes on secret volumes); no GPU to ask for.
    c["image"] = image
    c.pop("ports")
    c["resources"]["limits"].pop("nvidia.com/gpu")
    for e in c["env"]:
        if e["name"] == "HVCAST_LISTEN":
            e["value"] = f"127.0.0.1:{port}"
        if e["name"] == "HVCAST_METRICS_LISTEN":
            e["value"] = f"127.0.0.1:{free_port()}"
    token = secret["stringData"]["token"]
    (tmp_path / "secret").mkdir()
    (tmp_path / "secret" / "token").write_text(token)
    template["spec"]["hostNetwork"] = True
    template["spec"]["volumes"] = [{"name": "api-token",
                                    "hostPath": {"path": str(tmp_path / "secret"), "type": "Directory"}}]
    play = {"apiVersion": "apps/v1", "kind": "Deployment", "metadata": {"name": f"hvcast-play-{port}"},
            "spec": {"replicas": 1, "selector": server["spec"]["selector"], "template": template}}
    manifest = tmp_path / "play.yaml"
    manifest.write_text(yaml.safe_dump(play))
    # Limits the sandbox lets a container set (kube play takes no --ulimit).
    conf = tmp_path / "containers.conf"
    conf.write_text('[containers]\ndefault_ulimits = ["nofile=4096:4096", "nproc=4096:4096"]\n')
    env = dict(os.environ, CONTAINERS_CONF=str(conf))
    run(*PODMAN, "kube", "play", str(manifest), env=env)
    try:
        client = hvcast.Client(f"127.0.0.1:{port}", token=token, timeout=10)
        wait_until_answering(client, why=lambda: "the played pod never answered")
        assert health(f"127.0.0.1:{port}") == b"\x08\x01"
        assert client.frame("hcn-hnc", size=(32, 24), quality="draft").jpeg[:2] == b"\xff\xd8"
        client.close()
    finally:
        subprocess.run([*PODMAN, "kube", "down", str(manifest)], capture_output=True, env=env)
