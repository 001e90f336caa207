"""The Python client against a real hvcast-server: every call, its errors, and the ways a
connection can fail."""

from __future__ import annotations

import pathlib
import struct
import subprocess
import threading

import grpc
import pytest

import hvcast
from hvcast.ogg_opus import ogg_crc

CERTIFICATES = pathlib.Path(__file__).resolve().parents[2] / "make_test_certificates.sh"

JPEG_START = b"\xff\xd8\xff"


def test_scenes_and_describe_give_the_built_in_scene(client):
    names = [s.name for s in client.scenes()]
    assert "hcn-hnc" in names
    d = client.describe("hcn-hnc")
    assert d.name == "hcn-hnc"
    assert [p.id for p in d.probes] == ["nc-bond"]
    assert len(d.grid_dims) == 3 and all(n > 1 for n in d.grid_dims)
    assert d.legend.unit == "hartree/e"


def test_a_frame_is_a_jpeg_of_the_size_asked_for_that_decodes_and_shows_itself(client):
    f = client.frame("hcn-hnc", time=0.5, size=(96, 64), camera=hvcast.orbit(30, 15))
    assert f.jpeg.startswith(JPEG_START)
    assert (f.width, f.height, f.time, f.quality) == (96, 64, 0.5, "final")
    assert f.render_ms > 0
    assert f._repr_jpeg_() == f.jpeg
    pytest.importorskip("PIL")
    np = pytest.importorskip("numpy")
    assert f.image().size == (96, 64)
    a = f.array()
    assert a.shape == (64, 96, 3) and a.dtype == np.uint8
    assert a.max() > 100, "the molecule is in the picture"


def test_cameras_effects_and_quality_change_the_picture(client):
    np = pytest.importorskip("numpy")
    pytest.importorskip("PIL")
    base = client.frame("hcn-hnc", size=(64, 48), quality="draft").array().astype(int)
    turned = client.frame("hcn-hnc", size=(64, 48), quality="draft", camera={"azimuth": 90}).array()
    assert np.abs(base - turned).mean() > 1
    d = client.describe("hcn-hnc")
    eye = [d.framing.eye.x, d.framing.eye.y, d.framing.eye.z]
    target = [d.framing.target.x, d.framing.target.y, d.framing.target.z]
    framed = client.frame("hcn-hnc", size=(64, 48), quality="draft",
                          camera=hvcast.look_at(eye, target, (d.framing.up.x, d.framing.up.y, d.framing.up.z)))
    assert np.abs(base - framed.array()).mean() < 2, "look_at the framing is the default view"
    no_atoms = client.frame("hcn-hnc", size=(64, 48), quality="draft", effects={"balls_and_sticks": False})
    assert np.abs(base - no_atoms.array()).mean() > 0.5


def test_a_sweep_yields_every_frame_along_the_path_in_order(client):
    frames = list(client.sweep("hcn-hnc", frames=5, size=(48, 32), quality="draft", progress=False))
    assert [round(f.time, 3) for f in frames] == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert [f.sequence for f in frames] == [1, 2, 3, 4, 5]
    part = list(client.sweep("hcn-hnc", frames=3, time_from=0.2, time_to=0.4, size=(16, 16),
                             quality="draft", orbit_deg=45))
    assert [round(f.time, 2) for f in part] == [0.2, 0.3, 0.4]


def test_audio_is_a_valid_ogg_opus_file_with_the_probes_pitch(client, tmp_path):
    path = tmp_path / "nc.opus"
    track = client.audio("hcn-hnc", path, seconds=1.0)
    data = path.read_bytes()
    assert data == track.ogg_opus()
    assert 0.95 < track.seconds < 1.1
    # Every page: the capture pattern and a CRC that checks; the first holds OpusHead.
    offset, pages, last_granule = 0, 0, 0
    while offset < len(data):
        assert data[offset:offset + 4] == b"OggS"
        flags, granule = data[offset + 5], struct.unpack_from("<q", data, offset + 6)[0]
        count = data[offset + 26]
        size = 27 + count + sum(data[offset + 27:offset + 27 + count])
        page = bytearray(data[offset:offset + size])
        crc = struct.unpack_from("<I", page, 22)[0]
        page[22:26] = b"\0\0\0\0"
        assert ogg_crc(bytes(page)) == crc
        if pages == 0:
            assert flags & 0x02 and page[27 + count:27 + count + 8] == b"OpusHead"
        assert granule >= last_granule
        last_granule = granule
        offset += size
        pages += 1
    assert flags & 0x04, "the last page ends the stream"
    assert last_granule == track.packets[-1].first_sample + track.packets[-1].samples
    pitches = [p for _, _, p in track.pitch()]
    assert all(100 < p < 1000 for p in pitches)
    assert abs(pitches[0] - client.describe("hcn-hnc").probes[0].pitch_hz_at_start) < 1.0
    if subprocess.run(["which", "opusinfo"], capture_output=True).returncode == 0:
        assert subprocess.run(["opusinfo", str(path)], capture_output=True).returncode == 0


def test_a_scene_loads_from_json_and_from_a_message_and_unloads(client):
    spec = client.describe("hcn-hnc").spec
    spec.name = "py-copy"
    d = client.load_scene(scene=spec)
    assert d.name == "py-copy"
    assert client.frame("py-copy", size=(16, 16), quality="draft").jpeg.startswith(JPEG_START)
    with pytest.raises(hvcast.HvcastError) as again:
        client.load_scene(scene=spec)
    assert "py-copy" in again.value.message
    client.load_scene(scene=spec, replace=True)
    client.unload_scene("py-copy")
    with pytest.raises(hvcast.NotFound):
        client.describe("py-copy")
    from google.protobuf import json_format

    spec.name = "py-json"
    text = json_format.MessageToJson(spec)
    assert client.load_scene(json=text).name == "py-json"
    client.unload_scene("py-json")


def test_an_interactive_session_follows_time_camera_and_play(client):
    with client.interact("hcn-hnc", size=(64, 48), audio=True) as view:
        assert view.role == "private"
        first = view.next_frame(timeout=30)
        assert first.time == 0.0
        moved = view.set_time(0.6)
        assert view.next_frame(after=moved).time == pytest.approx(0.6)
        turned = view.orbit(45, 10)
        assert view.next_frame(after=turned).update_sequence >= turned
        view.play(rate=1.0, loop=True)
        later = [view.next_frame(timeout=30).time for _ in range(3)]
        assert len(set(later)) > 1, "playing moves scene time"
        assert view.audio and view.audio[0].probe == "nc-bond"


def test_a_refused_update_raises_the_servers_error_and_the_session_goes_on(client):
    with client.interact("hcn-hnc", size=(32, 32)) as view:
        view.next_frame()
        bad = view.set_probe("no-such-probe")
        with pytest.raises(hvcast.HvcastError) as e:
            view.next_frame(after=bad, timeout=20)
        assert "no-such-probe" in e.value.message
        fine = view.set_time(0.3)
        assert view.next_frame(after=fine).time == pytest.approx(0.3)


def test_a_shared_session_shows_the_viewer_the_presenters_frames(client):
    tokens = client.create_session("hcn-hnc", size=(48, 32))
    with client.join(tokens, token=tokens.presenter_token) as presenter, client.join(tokens) as viewer:
        assert presenter.role == "presenter" and viewer.role == "viewer"
        moved = presenter.set_time(0.7)
        presenter.next_frame(after=moved)
        seen = viewer.wait_frame(lambda f: abs(f.time - 0.7) < 1e-9, timeout=30)
        assert seen.width == 48
    with pytest.raises(hvcast.Unauthenticated):
        with client.join(tokens.session_id, token="wrong-token"):
            pass


def test_bad_arguments_are_python_errors_naming_the_argument(client):
    cases = [
        (lambda: client.frame("hcn-hnc", size=(0, 10)), "size"),
        (lambda: client.frame("hcn-hnc", size="big"), "size"),
        (lambda: client.frame("hcn-hnc", time=2.0), "time"),
        (lambda: client.frame("hcn-hnc", time=float("nan")), "time"),
        (lambda: client.frame("hcn-hnc", quality="best"), "quality"),
        (lambda: client.frame("hcn-hnc", jpeg_quality=0), "jpeg_quality"),
        (lambda: client.frame("hcn-hnc", camera={"eye": (1, 2)}), "camera"),
        (lambda: client.frame("hcn-hnc", camera={"zoom": 2}), "zoom"),
        (lambda: client.frame("hcn-hnc", effects={"sparkle": True}), "sparkle"),
        (lambda: client.frame("hcn-hnc", effects={"optical_model": "xray"}), "optical_model"),
        (lambda: client.frame("", size=(8, 8)), "scene"),
        (lambda: list(client.sweep("hcn-hnc", frames=0)), "frames"),
        (lambda: client.audio("hcn-hnc", seconds=0), "seconds"),
        (lambda: client.load_scene(), "exactly one"),
        (lambda: hvcast.Client("127.0.0.1:1", tls=hvcast.TLS(ca="/no/such/ca.pem")), "CA"),
        # A session id travels as gRPC metadata: printable ASCII, at most 256 characters.
        (lambda: client.join("a\tb", token="t"), "session"),
        (lambda: client.join("\u00e9", token="t"), "printable ASCII"),
        (lambda: client.join("x" * 300, token="t"), "metadata"),
        (lambda: client.join(hvcast.SessionTokens("a\x00b", "p", "v")), "session_id"),
    ]
    for call, named in cases:
        with pytest.raises((ValueError, TypeError)) as e:
            call()
        assert named in str(e.value), f"{e.value!r} should name {named}"


def test_server_errors_carry_the_status_and_the_servers_message(client):
    with pytest.raises(hvcast.NotFound) as missing:
        client.frame("no-such-scene", size=(8, 8))
    assert missing.value.code == grpc.StatusCode.NOT_FOUND
    assert "no-such-scene" in missing.value.message
    with pytest.raises(hvcast.InvalidArgument) as big:
        client.frame("hcn-hnc", size=(100000, 8))
    assert "width" in big.value.message
    with pytest.raises(hvcast.NotFound):
        client.audio("hcn-hnc", probe="no-such-probe", seconds=0.5)


def test_a_server_that_goes_away_mid_sweep_raises_unavailable(fresh_server):
    server = fresh_server()
    with hvcast.Client(server.address) as c:
        frames = c.sweep("hcn-hnc", frames=2000, size=(320, 240), quality="final", progress=False)
        first = next(frames)
        assert first.sequence == 1
        threading.Timer(0.2, server.kill).start()
        with pytest.raises(hvcast.HvcastError) as e:
            for _ in frames:
                pass
        assert e.value.code in (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.INTERNAL,
                                grpc.StatusCode.UNKNOWN, grpc.StatusCode.CANCELLED)
    with hvcast.Client(server.address, timeout=3) as c:
        with pytest.raises(hvcast.Unavailable):
            c.scenes()


def test_an_api_token_is_required_and_accepted(fresh_server, monkeypatch):
    server = fresh_server("--api-token", "s3cret-token")
    monkeypatch.delenv("HVCAST_API_TOKEN", raising=False)
    with hvcast.Client(server.address) as c, pytest.raises(hvcast.Unauthenticated):
        c.scenes()
    with hvcast.Client(server.address, token="wrong") as c, pytest.raises(hvcast.Unauthenticated):
        c.scenes()
    with hvcast.Client(server.address, token="s3cret-token") as c:
        assert c.scenes()
    monkeypatch.setenv("HVCAST_API_TOKEN", "s3cret-token")
    with hvcast.Client(server.address) as c:
        assert c.scenes(), "the token from the environment"


def test_tls_with_the_servers_ca_connects_and_plain_text_does_not(fresh_server, tmp_path):
    if subprocess.run(["bash", str(CERTIFICATES), str(tmp_path)], capture_output=True).returncode:
        pytest.skip("openssl could not make test certificates")
    server = fresh_server("--tls-cert", str(tmp_path / "server.pem"), "--tls-key", str(tmp_path / "server.key"))
    with hvcast.Client(server.address, tls=tmp_path / "ca.pem") as c:
        assert c.frame("hcn-hnc", size=(16, 16), quality="draft").jpeg.startswith(JPEG_START)
    with hvcast.Client(server.address, timeout=3) as c, pytest.raises(hvcast.Unavailable):
        c.scenes()


UPLOADS = pathlib.Path(__file__).resolve().parents[2] / "data" / "uploads"


def test_load_files_uploads_a_psi4_path_and_makes_a_scene_that_renders(fresh_server):
    server = fresh_server()
    files = sorted((UPLOADS / "psi4-water").glob("*.cube.gz")) + [UPLOADS / "psi4-water" / "path.xyz"]
    with hvcast.Client(server.address) as c:
        made = c.load_files("water", files, progress=False)
        assert isinstance(made, hvcast.MadeScene)
        assert made.name == "water" and made.description.frame_count == 4
        assert any("path.xyz" in g for g in made.guesses)
        assert any("isovalue" in g for g in made.guesses)
        assert "series_manifest" in made.scene_json
        frame = c.frame("water", time=0.5, size=(64, 48), quality="draft")
        assert frame.jpeg.startswith(JPEG_START)
        pitches = [p for _, _, p in c.audio("water", seconds=1.0).pitch()]
        assert pitches[0] > pitches[-1] * 1.2, "the O-H bond stretches: the pitch falls"
        # Everything is held now: a second load sends nothing and replaces the scene.
        again = c.load_files("water", files, replace=True, progress=False)
        assert again.description.frame_count == 4
        edited = made.scene_json.replace('"name": "water"', '"name": "water-copy"', 1)
        assert c.load_scene(json=edited).name == "water-copy"
        one = c.load_files("hf", [UPLOADS / "nwchem-hf" / "hf-total.cube"], progress=False)
        assert any("no ESP" in g for g in one.guesses)
        with pytest.raises(ValueError, match="no such file"):
            c.load_files("x", [UPLOADS / "missing.cube"])
        with pytest.raises(ValueError, match="non-empty list"):
            c.load_files("x", [])
        with pytest.raises(hvcast.InvalidArgument) as bad:
            c.load_files("notes", [UPLOADS / "make_upload_data.py"], progress=False)
        assert "make_upload_data.py" in str(bad.value)
