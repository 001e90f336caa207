"""The examples and the notebook run against a real server and leave what they say they make."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from conftest import BIN_DIR, EXAMPLES


UPLOADS = EXAMPLES.parents[2] / "tests" / "data" / "uploads"


def run_example(server, tmp_path, *args: str) -> str:
    env = dict(os.environ, HVCAST_SERVER=server.address, HVCAST_OUT=str(tmp_path),
               HVCAST_FILES=str(UPLOADS / "psi4-water"),
               PYTHONPATH=os.pathsep.join([str(BIN_DIR / "python"), str(EXAMPLES)]))
    done = subprocess.run([sys.executable, *args], env=env, capture_output=True, text=True,
                          timeout=300, cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout


def test_render_path_writes_frames_and_an_animation(server, tmp_path):
    pytest.importorskip("PIL")
    out = run_example(server, tmp_path, str(EXAMPLES / "render_path.py"), "--out", str(tmp_path),
                      "--frames", "6", "--size", "64x48")
    assert len(list(tmp_path.glob("frame_*.jpg"))) == 6
    from PIL import Image

    with Image.open(tmp_path / "path.gif") as gif:
        assert gif.n_frames == 6
    assert "animated GIF" in out


def test_tf_sweep_renders_every_setting_and_unloads_its_scenes(server, client, tmp_path):
    out = run_example(server, tmp_path, str(EXAMPLES / "tf_sweep.py"), "--out", str(tmp_path))
    assert len(list(tmp_path.glob("hcn-hnc-shell*-bands*.jpg"))) == 6
    assert [s.name for s in client.scenes()] == ["hcn-hnc"], "the copies are unloaded"
    assert "contact sheet" in out or "PIL" not in sys.modules


def test_bond_pitch_reads_the_pitch_along_the_path(server, tmp_path):
    out = run_example(server, tmp_path, str(EXAMPLES / "bond_pitch.py"), "--out", str(tmp_path),
                      "--seconds", "2")
    rows = (tmp_path / "nc-bond.csv").read_text().splitlines()
    assert rows[0] == "scene_time,length_bohr,pitch_hz"
    assert len(rows) > 90
    pitches = [float(r.split(",")[2]) for r in rows[1:]]
    assert max(pitches) - min(pitches) > 20, "the bond's pitch changes along the path"
    assert (tmp_path / "nc-bond.opus").read_bytes()[:4] == b"OggS"
    assert "pitch Hz" in out


def test_the_notebook_runs_cell_by_cell(server, client, tmp_path):
    pytest.importorskip("nbformat")
    pytest.importorskip("PIL")
    out = run_example(server, tmp_path, str(EXAMPLES / "run_notebook.py"),
                      str(EXAMPLES / "reaction_path.ipynb"))
    assert "image/jpeg" in out
    assert (tmp_path / "path.gif").exists() and (tmp_path / "nc-bond.opus").exists()
    assert "- frame order: the order of the geometries in path.xyz" in out, "its own files loaded"
    client.unload_scene("my-path")
