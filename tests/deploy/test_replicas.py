"""Two hvcast-server replicas behind Debian's nginx (deploy/nginx/make-config.sh), on loopback:
private work spreads over both, a classroom's presenter and viewers all reach the replica that
holds the session, and when that replica dies its clients are told UNAVAILABLE while new
sessions and frames go to the other. The browser gateway works through the proxy too."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import time
import urllib.request
from pathlib import Path

import pytest

from conftest import BIN, ROOT, free_port

import hvcast  # noqa: E402

NGINX = shutil.which("nginx") or "/usr/sbin/nginx"
pytestmark = pytest.mark.skipif(not os.path.exists(NGINX), reason="no nginx (Debian: apt-get install nginx)")


def wait_for(predicate, seconds=30.0, what="condition"):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}")


class Replica:
    def __init__(self, name: str, log_dir: Path):
        self.name, self.port = name, free_port()
        self.log = open(log_dir / f"{name}.log", "w")
        self.process = subprocess.Popen(
            [str(BIN / "server" / "hvcast-server"), "--backend", "cpu", "--replica-id", name,
             "--listen", f"127.0.0.1:{self.port}"],
            stdout=self.log, stderr=subprocess.STDOUT, env=dict(os.environ, HVCAST_DATA_DIR=str(ROOT / "data")))
        self.client = hvcast.Client(f"127.0.0.1:{self.port}", timeout=10)
        wait_for(self._answers, 60, f"replica {name}")

    def _answers(self) -> bool:
        try:
            self.client.scenes()
            return True
        except hvcast.HvcastError:
            return False

    def stats(self):
        return self.client.stats()

    def kill(self):
        self.process.send_signal(signal.SIGKILL)
        self.process.wait(10)

    def stop(self):
        self.client.close()
        if self.process.poll() is None:
            self.process.terminate()
            self.process.wait(10)
        self.log.close()


@pytest.fixture()
def cluster(tmp_path):
    replicas = [Replica("r1", tmp_path), Replica("r2", tmp_path)]
    port = free_port()
    snippet = subprocess.run(
        ["bash", str(ROOT / "deploy" / "nginx" / "make-config.sh"), f"127.0.0.1:{port}",
         *[f"{r.name}=127.0.0.1:{r.port}" for r in replicas]],
        check=True, capture_output=True, text=True).stdout
    (tmp_path / "hvcast.conf").write_text(snippet)
    (tmp_path / "nginx.conf").write_text(
        f"daemon off;\nworker_processes 1;\npid {tmp_path}/nginx.pid;\nerror_log {tmp_path}/error.log;\n"
        f"events {{ worker_connections 1024; }}\n"
        f"http {{\n  access_log {tmp_path}/access.log;\n  client_body_temp_path {tmp_path}/body;\n"
        f"  include {tmp_path}/hvcast.conf;\n}}\n")
    nginx = subprocess.Popen([NGINX, "-p", str(tmp_path), "-c", str(tmp_path / "nginx.conf")],
                             stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    proxy = hvcast.Client(f"127.0.0.1:{port}", timeout=20)

    def proxy_answers():
        if nginx.poll() is not None:
            raise AssertionError("nginx stopped: " + (tmp_path / "error.log").read_text())
        try:
            proxy.scenes()
            return True
        except hvcast.HvcastError:
            return False

    wait_for(proxy_answers, 30, "nginx")
    yield {"replicas": replicas, "proxy": proxy, "port": port, "dir": tmp_path}
    proxy.close()
    nginx.terminate()
    nginx.wait(10)
    for r in replicas:
        r.stop()


def test_private_work_spreads_over_the_replicas(cluster):
    proxy, replicas = cluster["proxy"], cluster["replicas"]
    for i in range(8):
        proxy.frame("hcn-hnc", time=i / 8, size=(32, 24), quality="draft")
    rendered = [r.stats().frames_rendered for r in replicas]
    assert sum(rendered) == 8 and min(rendered) > 0, rendered
    views = [proxy.interact("hcn-hnc", size=(32, 24)) for _ in range(4)]
    for v in views:
        v.open()
        v.next_frame()
    clients = [r.stats().clients for r in replicas]
    assert sum(clients) == 4 and min(clients) > 0, f"open sessions by replica: {clients}"
    for v in views:
        v.close()


def test_a_classroom_reaches_the_replica_that_holds_it_and_its_death_is_reported(cluster):
    proxy, replicas = cluster["proxy"], cluster["replicas"]
    tokens = proxy.create_session("hcn-hnc", size=(32, 24))
    owner = next(r for r in replicas if tokens.session_id.startswith(r.name + "."))
    other = next(r for r in replicas if r is not owner)
    presenter = proxy.join(tokens, token=tokens.presenter_token)
    presenter.open()
    viewers = [proxy.join(tokens) for _ in range(3)]
    for v in viewers:
        v.open()  # on the other replica this would be NOT_FOUND
        assert v.role == "viewer"
    moved = presenter.set_time(0.4)
    presenter.next_frame(after=moved)
    for v in viewers:
        v.wait_frame(lambda f: abs(f.time - 0.4) < 1e-9)
    assert owner.stats().clients == 4 and other.stats().clients == 0

    owner.kill()
    for view in [presenter, *viewers]:
        with pytest.raises(hvcast.HvcastError) as e:
            view.next_frame(timeout=20)
            view.next_frame(timeout=20)
        assert e.value.code.name in ("UNAVAILABLE", "INTERNAL", "UNKNOWN", "CANCELLED"), e.value
    # New classrooms and frames go to the replica that lives; no call fails on the dead one.
    for _ in range(4):
        assert proxy.create_session("hcn-hnc").session_id.startswith(other.name + ".")
        assert proxy.frame("hcn-hnc", size=(16, 16), quality="draft").jpeg
    with pytest.raises(hvcast.HvcastError) as gone:
        with proxy.join(tokens):
            pass
    assert gone.value.code.name in ("UNAVAILABLE", "NOT_FOUND", "INTERNAL", "UNKNOWN"), gone.value


def test_the_browser_gateway_works_through_the_proxy(cluster, tmp_path):
    port = free_port()
    gateway = subprocess.Popen(
        [str(BIN / "client" / "web" / "hvcast-web"), "--server", f"127.0.0.1:{cluster['port']}",
         "--listen", f"127.0.0.1:{port}"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        def scenes():
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/scenes", timeout=5) as r:
                    return r.read().decode()
            except OSError:
                return ""

        wait_for(lambda: "hcn-hnc" in scenes(), 30, "the gateway through nginx")
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/scenes/hcn-hnc", timeout=10) as r:
            assert re.search(r'"legend"', r.read().decode())
        # A classroom's tabs: the session made through the gateway on one replica, and each
        # tab's stream routed by the proxy to that replica (the gateway sends hvcast-session).
        tabs = ROOT / "tests" / "deploy" / "classroom_tabs.mjs"
        ws = ROOT / "tests" / "client" / "web" / "browser" / "node_modules" / "ws"
        if shutil.which("node") is None or not ws.is_dir():
            pytest.skip("node or the browser tests' npm packages (npm ci) are missing")
        run = subprocess.run(["node", str(tabs), f"http://127.0.0.1:{port}", "3"],
                             capture_output=True, text=True, timeout=60)
        assert run.returncode == 0, run.stdout + run.stderr
        seen = json.loads(run.stdout.strip().splitlines()[-1])
        assert seen["presenter"] > 0 and min(seen["viewers"]) > 0, seen
        print(f"classroom through the proxy: {seen}")
    finally:
        gateway.terminate()
        gateway.wait(10)
