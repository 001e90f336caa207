"""The package installs with pip from client/python (offline: Debian's setuptools, grpcio and
protobuf, no build isolation) and the installed copy talks to the server."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest

from conftest import ROOT


def test_pip_installs_the_package_with_its_generated_modules(server, tmp_path):
    if subprocess.run([sys.executable, "-m", "pip", "--version"], capture_output=True).returncode != 0:
        pytest.skip("no pip for this Python (Debian: python3-pip)")
    source = tmp_path / "src"
    shutil.copytree(ROOT / "client" / "python", source, ignore=shutil.ignore_patterns("build", "*.egg-info"))
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    python = venv / "bin" / "python"
    env = dict(os.environ, HVCAST_PROTO_DIR=str(ROOT / "proto"))
    env.pop("PYTHONPATH", None)
    install = subprocess.run(
        [str(python), "-m", "pip", "install", "--quiet", "--no-build-isolation", "--no-index", str(source)],
        env=env, capture_output=True, text=True,
    )
    assert install.returncode == 0, install.stdout + install.stderr
    probe = (
        "import hvcast, sys; c = hvcast.Client(sys.argv[1]); "
        "print(hvcast.__file__); print([s.name for s in c.scenes()])"
    )
    done = subprocess.run([str(python), "-c", probe, server.address], env=env, cwd=tmp_path,
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert str(venv) in done.stdout.splitlines()[0], "the installed copy, not the build tree's"
    assert "hcn-hnc" in done.stdout
