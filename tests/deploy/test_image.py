"""The container image (deploy/image.sh: FROM scratch over the bundle, built by buildah) runs in
podman: a client reaches the server inside, renders a frame and gets audio with the token from a
mounted secret; it answers the gRPC health check, runs as an unprivileged user, and on a host
without a GPU says so and renders on the CPU. Prints the image's size and start-up time."""

from __future__ import annotations

import pathlib
import subprocess
import time

import pytest

from conftest import PODMAN, RUN_FLAGS, free_port, health, needs_containers, run, wait_until_answering

import hvcast  # noqa: E402

CERTIFICATES = pathlib.Path(__file__).resolve().parents[1] / "make_test_certificates.sh"

pytestmark = needs_containers


def test_the_image_serves_frames_and_audio_to_a_client_with_the_mounted_token(image, tmp_path):
    secret = tmp_path / "token"
    secret.write_text("container-token\n")
    port = free_port()
    name = f"hvcast-test-{port}"
    start = time.monotonic()
    run(*PODMAN, "run", "-d", "--rm", "--name", name, "--network", "host", *RUN_FLAGS,
        "-e", f"HVCAST_LISTEN=127.0.0.1:{port}", "-e", "HVCAST_API_TOKEN_FILE=/run/secrets/token",
        "-v", f"{secret}:/run/secrets/token:ro", image)
    try:
        client = hvcast.Client(f"127.0.0.1:{port}", token="container-token", timeout=10)
        wait_until_answering(client, why=lambda: run(*PODMAN, "logs", name).stdout)
        print(f"\n[ measure  ] start-up to the first answer: {time.monotonic() - start:.2f} s")
        assert health(f"127.0.0.1:{port}") == b"\x08\x01", "SERVING"
        frame = client.frame("hcn-hnc", time=0.5, size=(64, 48), quality="draft")
        assert frame.jpeg[:3] == b"\xff\xd8\xff"
        track = client.audio("hcn-hnc", tmp_path / "a.opus", seconds=0.5)
        assert track.packets and (tmp_path / "a.opus").read_bytes()[:4] == b"OggS"
        with hvcast.Client(f"127.0.0.1:{port}", token="wrong", timeout=10) as wrong:
            with pytest.raises(hvcast.Unauthenticated):
                wrong.scenes()
        user = run(*PODMAN, "top", name, "huser").stdout.split()
        assert user[-1] == "10001", f"runs as {user}"
        logs = run(*PODMAN, "logs", name)
        log = logs.stdout + logs.stderr
        assert "no CUDA device found; using the CPU backend" in log or "cuda" in log
        client.close()
    finally:
        subprocess.run([*PODMAN, "rm", "-f", name], capture_output=True)


def test_the_image_serves_tls_from_mounted_certificate_files(image, tmp_path):
    if subprocess.run(["bash", str(CERTIFICATES), str(tmp_path)], capture_output=True).returncode:
        pytest.skip("openssl could not make test certificates")
    tmp_path.chmod(0o755)  # the server runs as uid 10001 inside
    port = free_port()
    name = f"hvcast-tls-{port}"
    run(*PODMAN, "run", "-d", "--rm", "--name", name, "--network", "host", *RUN_FLAGS,
        "-e", f"HVCAST_LISTEN=127.0.0.1:{port}", "-e", "HVCAST_TLS_CERT=/run/secrets/tls/server.pem",
        "-e", "HVCAST_TLS_KEY=/run/secrets/tls/server.key", "-v", f"{tmp_path}:/run/secrets/tls:ro", image)
    try:
        with hvcast.Client(f"127.0.0.1:{port}", tls=tmp_path / "ca.pem", timeout=10) as client:
            wait_until_answering(client, why=lambda: run(*PODMAN, "logs", name).stderr)
            assert client.frame("hcn-hnc", size=(16, 16), quality="draft").jpeg[:2] == b"\xff\xd8"
        with hvcast.Client(f"127.0.0.1:{port}", timeout=3) as plain, pytest.raises(hvcast.Unavailable):
            plain.scenes()
    finally:
        subprocess.run([*PODMAN, "rm", "-f", name], capture_output=True)
