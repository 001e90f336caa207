"""A real hvcast-server for the tests (CPU backend, loopback, a free port), started by the tests
from the build tree: $HVCAST_BIN_DIR (default ./build) holds server/hvcast-server, and the
package is imported from $HVCAST_BIN_DIR/python (the build's copy with its generated modules)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import List, Optional

import pytest

ROOT = Path(__file__).resolve().parents[3]
BIN_DIR = Path(os.environ.get("HVCAST_BIN_DIR", ROOT / "build"))
sys.path.insert(0, str(BIN_DIR / "python"))
EXAMPLES = ROOT / "client" / "python" / "examples"


class ServerProcess:
    """hvcast-server on 127.0.0.1 at a port it chose, its log kept for failing tests."""

    def __init__(self, *args: str):
        binary = BIN_DIR / "server" / "hvcast-server"
        if not binary.exists():
            pytest.skip(f"no hvcast-server at {binary}: build first")
        env = dict(os.environ, HVCAST_DATA_DIR=str(ROOT / "data"))
        env.pop("HVCAST_API_TOKEN", None)
        self.process = subprocess.Popen(
            [str(binary), "--listen", "127.0.0.1:0", "--backend", "cpu", *args],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env,
        )
        self.log: List[str] = []
        self.port: Optional[int] = None
        ready = threading.Event()

        def read() -> None:
            for line in self.process.stdout:
                self.log.append(line)
                m = re.search(r"listening on \S+ \(port (\d+)\)", line)
                if m:
                    self.port = int(m.group(1))
                    ready.set()
            ready.set()

        threading.Thread(target=read, daemon=True).start()
        if not ready.wait(30) or self.port is None:
            self.stop()
            raise RuntimeError("hvcast-server did not start:\n" + "".join(self.log))

    @property
    def address(self) -> str:
        return f"127.0.0.1:{self.port}"

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(10)
            except subprocess.TimeoutExpired:
                self.process.kill()

    def kill(self) -> None:
        self.process.kill()
        self.process.wait(10)


@pytest.fixture(scope="session")
def server():
    s = ServerProcess()
    yield s
    s.stop()


@pytest.fixture()
def client(server):
    import hvcast

    with hvcast.Client(server.address) as c:
        yield c


@pytest.fixture()
def fresh_server():
    """A server of the test's own, for tests that stop it."""
    servers = []

    def start(*args: str) -> ServerProcess:
        servers.append(ServerProcess(*args))
        return servers[-1]

    yield start
    for s in servers:
        s.stop()
