"""What the deployment tests share: the build tree's package, the container image (built once by
deploy/bundle.sh and deploy/image.sh) and podman's flags for this kind of machine."""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import grpc
import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(os.environ.get("HVCAST_BIN_DIR", ROOT / "build"))
sys.path.insert(0, str(BIN / "python"))
import hvcast  # noqa: E402

CONTAINERS = bool(shutil.which("buildah") and shutil.which("podman") and shutil.which("runc")
                  and os.geteuid() == 0)
needs_containers = pytest.mark.skipif(
    not CONTAINERS, reason="needs buildah, podman and runc (Debian packages) and root")
TAG = "localhost/hvcast-server-test"
# runc (crun fails on this kind of machine's cgroups), no systemd for health-check timers, and
# limits the sandbox lets a container set (podman's defaults for nofile and nproc it refuses).
PODMAN = ["podman", "--runtime", "runc", "--cgroup-manager=cgroupfs"]
RUN_FLAGS = ["--no-healthcheck", "--ulimit", "nofile=4096:4096", "--ulimit", "nproc=4096:4096"]


def run(*args, **kwargs):
    return subprocess.run(list(args), check=True, capture_output=True, text=True, **kwargs)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_until_answering(client, seconds: float = 60.0, why=lambda: "no answer") -> None:
    """Returns once the server behind `client` lists its scenes; fails after `seconds` with why()."""
    deadline = time.monotonic() + seconds
    while True:
        try:
            client.scenes()
            return
        except hvcast.HvcastError:
            assert time.monotonic() < deadline, why()
            time.sleep(0.2)


def health(address: str) -> bytes:
    """grpc.health.v1.Health/Check for the whole server (an empty request), raw bytes back."""
    with grpc.insecure_channel(address) as channel:
        check = channel.unary_unary("/grpc.health.v1.Health/Check",
                                    request_serializer=lambda b: b, response_deserializer=lambda b: b)
        return check(b"", timeout=5)


@pytest.fixture(scope="session")
def image(tmp_path_factory):
    work = tmp_path_factory.mktemp("image")
    env = dict(os.environ, HVCAST_BUNDLE_BUILD=str(BIN))
    if not CONTAINERS:
        pytest.skip("needs buildah, podman and runc (Debian packages) and root")
    run("bash", str(ROOT / "deploy" / "bundle.sh"), str(work / "bundle"), env=env, cwd=ROOT)
    run("bash", str(ROOT / "deploy" / "image.sh"), str(work / "bundle"), TAG, cwd=ROOT)
    size = int(run(*PODMAN, "image", "inspect", "--format", "{{.Size}}", TAG).stdout.strip())
    print(f"\n[ measure  ] image {TAG}: {size / 1e6:.1f} MB")
    yield TAG
    subprocess.run([*PODMAN, "rmi", "-f", TAG], capture_output=True)


