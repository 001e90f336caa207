"""The hvcast client: one gRPC channel to an hvcast-server and a method per thing to do."""

from __future__ import annotations

import hashlib
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import grpc

from hvcast.errors import from_rpc_error
from hvcast.frame import Frame
from hvcast.ogg_opus import OggOpusWriter
from hvcast.v1 import scene_pb2, service_pb2 as pb, service_pb2_grpc

CameraLike = Union[pb.Camera, Mapping[str, Any], None]
EffectsLike = Union[scene_pb2.Effects, Mapping[str, Any], None]
PathLike = Union[str, Path]

QUALITIES = {
    "draft": pb.DRAFT,
    "interactive": pb.INTERACTIVE,
    "final": pb.FINAL,
    "reference": pb.REFERENCE,
}
OPTICAL_MODELS = {
    "emission_absorption": scene_pb2.Effects.EMISSION_ABSORPTION,
    "single_scattering": scene_pb2.Effects.SINGLE_SCATTERING,
}
DEFAULT_SIZE = (640, 480)


@dataclass(frozen=True)
class TLS:
    """TLS toward the server: ``ca`` the PEM file that signed its certificate (None: the
    system's roots); ``cert`` and ``key`` a client certificate where the server asks for one."""

    ca: Optional[PathLike] = None
    cert: Optional[PathLike] = None
    key: Optional[PathLike] = None


@dataclass(frozen=True)
class SessionTokens:
    """A shared session: the presenter drives it, viewers join it to watch."""

    session_id: str
    presenter_token: str
    viewer_token: str


def orbit(azimuth: float = 0.0, elevation: float = 0.0) -> pb.Camera:
    """The server's framing of the scene turned by azimuth and elevation (degrees)."""
    for name, v in (("azimuth", azimuth), ("elevation", elevation)):
        _require_finite(v, name)
    return pb.Camera(frame_scene=True, azimuth_deg=azimuth, elevation_deg=elevation)


def look_at(
    eye: Sequence[float],
    target: Sequence[float],
    up: Sequence[float] = (0.0, 0.0, 1.0),
    fov: float = 35.0,
    orthographic: bool = False,
) -> pb.Camera:
    """A camera at ``eye`` looking at ``target`` (bohr), vertical field of view in degrees."""
    return pb.Camera(
        eye=_vec3(eye, "eye"),
        target=_vec3(target, "target"),
        up=_vec3(up, "up"),
        fov_deg=fov,
        orthographic=orthographic,
    )


class Client:
    """A connection to one hvcast-server.

    ``token``: the server's API token (default ``$HVCAST_API_TOKEN``, where set). ``tls``: None
    for plain text on loopback, True for TLS with the system's roots, a CA file's path, or a
    ``TLS`` with a client certificate. ``timeout``: seconds for each unary call.

    Every failed call raises an ``hvcast.HvcastError`` (a subclass by status: ``NotFound``,
    ``InvalidArgument``, ``Unavailable``, ...) carrying the gRPC status and the server's message;
    arguments that are wrong before anything is sent raise ValueError or TypeError naming them.
    """

    def __init__(
        self,
        address: str = "127.0.0.1:50051",
        token: Optional[str] = None,
        tls: Union[None, bool, PathLike, TLS] = None,
        timeout: float = 60.0,
    ):
        if not isinstance(address, str) or not address:
            raise ValueError(f"address must be 'HOST:PORT', not {address!r}")
        if not (isinstance(timeout, (int, float)) and timeout > 0):
            raise ValueError(f"timeout must be a positive number of seconds, not {timeout!r}")
        self.address = address
        self.timeout = float(timeout)
        if token is None:
            token = os.environ.get("HVCAST_API_TOKEN") or None
        self._metadata: Tuple[Tuple[str, str], ...] = (
            (("authorization", f"Bearer {token}"),) if token else ()
        )
        options = [
            ("grpc.max_receive_message_length", 64 * 1024 * 1024),
            ("grpc.max_send_message_length", 64 * 1024 * 1024),
        ]
        credentials = _channel_credentials(tls)
        self._channel = (
            grpc.secure_channel(address, credentials, options=options)
            if credentials is not None
            else grpc.insecure_channel(address, options=options)
        )
        self._stub = service_pb2_grpc.HvcastServiceStub(self._channel)
        self._effects_of: Dict[str, scene_pb2.Effects] = {}

    # -- connection -----------------------------------------------------------------------------

    def close(self) -> None:
        """Closes the channel; open sessions end."""
        self._channel.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"hvcast.Client({self.address!r})"

    # -- scenes ---------------------------------------------------------------------------------

    def scenes(self) -> List[pb.SceneSummary]:
        """The scenes the server holds (name, description, built-in or loaded)."""
        return list(self._unary("ListScenes", pb.ListScenesRequest()).scenes)

    def describe(self, scene: str) -> pb.SceneDescription:
        """A scene's atoms, probes, effects, field ranges, grid, framing and colour legend."""
        d = self._unary("DescribeScene", pb.DescribeSceneRequest(scene=_name(scene, "scene")))
        self._effects_of[d.name] = d.effects
        return d

    def load_scene(
        self,
        file: Optional[str] = None,
        json: Optional[str] = None,
        scene: Optional[scene_pb2.Scene] = None,
        replace: bool = False,
    ) -> pb.SceneDescription:
        """Loads a scene: a file in the server's scene folder, a scene file's JSON text, or a
        ``Scene`` message; exactly one of them. ``replace`` replaces a loaded scene of that name."""
        given = [k for k, v in (("file", file), ("json", json), ("scene", scene)) if v is not None]
        if len(given) != 1:
            raise ValueError(
                "load_scene takes exactly one of file, json or scene"
                + (f" (given: {', '.join(given)})" if given else "")
            )
        request = pb.LoadSceneRequest(replace=bool(replace))
        if file is not None:
            request.file = _name(file, "file")
        elif json is not None:
            if not isinstance(json, str):
                raise TypeError(f"json must be the scene file's text (str), not {type(json).__name__}")
            request.json = json
        else:
            if not isinstance(scene, scene_pb2.Scene):
                raise TypeError(f"scene must be an hvcast.v1.Scene message, not {type(scene).__name__}")
            request.scene.CopyFrom(scene)
        d = self._unary("LoadScene", request)
        self._effects_of[d.name] = d.effects
        return d

    def load_files(
        self,
        name: str,
        paths: Sequence[PathLike],
        replace: bool = False,
        progress: Optional[bool] = None,
    ) -> "MadeScene":
        """Uploads files from this machine (density and ESP cubes, .gz too, and a multi-frame XYZ
        of the path) and makes scene ``name`` from them. Only the bytes the server lacks are
        sent (files are named by their SHA-256; a cut upload resumes where it stopped), with a
        tqdm progress bar where tqdm is installed (``progress=False``: none). Returns the made
        scene's description, the guesses the server made and the scene's JSON to edit."""
        name = _name(name, "name")
        if isinstance(paths, (str, Path)) or not paths:
            raise ValueError("paths must be a non-empty list of file paths")
        files = []
        for p in paths:
            path = Path(p)
            if not path.is_file():
                raise ValueError(f"{path}: no such file")
            data = path.read_bytes()
            if not data:
                raise ValueError(f"{path}: the file is empty")
            files.append((path.name, data, hashlib.sha256(data).hexdigest()))
        self._upload(files, progress)
        request = pb.MakeSceneRequest(name=name, replace=bool(replace))
        for file_name, _, digest in files:
            request.files.add(sha256=digest, name=file_name)
        made = self._unary("MakeScene", request)
        self._effects_of[made.description.name] = made.description.effects
        return MadeScene(made.description, list(made.guesses), made.scene_json)

    def _upload(self, files: Sequence[Tuple[str, bytes, str]], progress: Optional[bool]) -> int:
        distinct = {digest: (file_name, data) for file_name, data, digest in files}
        held = self._unary("CheckUploads", pb.CheckUploadsRequest(sha256=list(distinct)))
        start = {}
        for h in held.files:
            size = len(distinct[h.sha256][1])
            start[h.sha256] = size if h.complete else (h.received if h.size == size else 0)
        total = sum(len(data) - start[d] for d, (_, data) in distinct.items())
        if total == 0:
            return 0
        bar = _progress_bar(total, "upload", unit="B") if progress is not False else None
        chunk = 1 << 20

        def chunks() -> Iterator[pb.UploadChunk]:
            for digest, (file_name, data) in distinct.items():
                for at in range(start[digest], len(data), chunk):
                    piece = data[at : at + chunk]
                    yield pb.UploadChunk(
                        sha256=digest, size=len(data), offset=at, data=piece, name=file_name
                    )
                    if bar is not None:
                        bar.update(len(piece))

        try:
            self._stub.Upload(chunks(), metadata=self._metadata)
        except grpc.RpcError as e:
            raise from_rpc_error(e, "Upload") from None
        finally:
            if bar is not None:
                bar.close()
        return total

    def unload_scene(self, scene: str) -> None:
        """Unloads a scene loaded earlier (built-in scenes stay)."""
        self._unary("UnloadScene", pb.UnloadSceneRequest(scene=_name(scene, "scene")))
        self._effects_of.pop(scene, None)

    def stats(self) -> pb.ServerStats:
        """The server's counters (backend, frames, sessions, JPEG encoder)."""
        return self._unary("GetStats", pb.StatsRequest())

    # -- frames ---------------------------------------------------------------------------------

    def frame(
        self,
        scene: str,
        time: float = 0.0,
        size: Sequence[int] = DEFAULT_SIZE,
        camera: CameraLike = None,
        quality: str = "final",
        effects: EffectsLike = None,
        jpeg_quality: int = 90,
    ) -> Frame:
        """One frame of ``scene`` at scene ``time`` in [0, 1].

        ``camera``: ``hvcast.orbit(azimuth, elevation)``, ``hvcast.look_at(...)``, a Camera
        message or a dict of its fields; None frames the scene from the front. ``effects``: the
        scene's effects with these changed, e.g. ``{"isosurface_highlight": True,
        "optical_model": "single_scattering"}``.
        """
        request = pb.FrameRequest(
            scene=_name(scene, "scene"),
            time=_time(time, "time"),
            camera=_camera(camera),
            image=_image(size, quality, jpeg_quality),
        )
        self._set_effects(request.effects, scene, effects)
        return Frame.from_proto(self._unary("RenderFrame", request))

    def sweep(
        self,
        scene: str,
        frames: int = 24,
        time_from: float = 0.0,
        time_to: float = 1.0,
        size: Sequence[int] = DEFAULT_SIZE,
        camera: CameraLike = None,
        orbit_deg: float = 0.0,
        quality: str = "final",
        effects: EffectsLike = None,
        jpeg_quality: int = 90,
        progress: bool = True,
    ) -> Iterator[Frame]:
        """Frames along the reaction path from ``time_from`` to ``time_to`` (inclusive), the
        camera turning ``orbit_deg`` about the scene over the sweep; yielded as they arrive,
        with a progress bar where tqdm is installed and ``progress`` is on (shown on a
        terminal or in Jupyter)."""
        request = self._sequence_request(
            scene, frames, time_from, time_to, size, camera, orbit_deg, quality, effects, jpeg_quality
        )
        bar = _progress_bar(frames, f"{scene} sweep") if progress else None
        try:
            for item in self._stream("RenderSequence", request):
                if item.HasField("frame"):
                    if bar is not None:
                        bar.update(1)
                    yield Frame.from_proto(item.frame)
        finally:
            if bar is not None:
                bar.close()

    def audio(
        self,
        scene: str,
        path: Optional[PathLike] = None,
        probe: Optional[str] = None,
        seconds: float = 5.0,
        time_from: float = 0.0,
        time_to: float = 1.0,
    ) -> "AudioTrack":
        """The sound of a probe (default: the scene's first) while scene time runs from
        ``time_from`` to ``time_to`` over ``seconds`` of playback, as Ogg Opus; written to
        ``path`` where given. The returned track also holds the probe's length and pitch per
        packet."""
        if probe is None:
            probes = self.describe(scene).probes
            if not probes:
                raise ValueError(f"scene {scene!r} has no audio probe")
            probe = probes[0].id
        if not (isinstance(seconds, (int, float)) and 0 < seconds <= 600):
            raise ValueError(f"seconds must be in (0, 600], not {seconds!r}")
        request = self._sequence_request(
            scene, 2, time_from, time_to, (16, 16), None, 0.0, "draft", None, 90
        )
        request.audio_probe = _name(probe, "probe")
        request.audio_seconds = float(seconds)
        packets = [item.audio for item in self._stream("RenderSequence", request) if item.HasField("audio")]
        track = AudioTrack(packets)
        if path is not None:
            track.save(path)
        return track

    # -- sessions -------------------------------------------------------------------------------

    def interact(
        self,
        scene: str,
        time: float = 0.0,
        size: Sequence[int] = DEFAULT_SIZE,
        camera: CameraLike = None,
        quality: str = "interactive",
        audio: bool = False,
        probe: Optional[str] = None,
    ) -> "Interaction":
        """A private interactive session, as a context manager: send camera, time, play and
        probe updates and read the frames (and sound) they give."""
        from hvcast.interaction import Interaction

        attach = pb.Attach(
            scene=_name(scene, "scene"),
            time=_time(time, "time"),
            camera=_camera(camera),
            image=_image(size, quality, 90),
            audio=bool(audio),
            probe=probe or "",
        )
        return Interaction(self, attach)

    def create_session(
        self,
        scene: str,
        time: float = 0.0,
        size: Sequence[int] = DEFAULT_SIZE,
        camera: CameraLike = None,
        quality: str = "interactive",
    ) -> SessionTokens:
        """A shared session (a classroom): its presenter token drives it, its viewer token
        joins it to watch (``join``)."""
        request = pb.CreateSessionRequest(
            scene=_name(scene, "scene"),
            time=_time(time, "time"),
            camera=_camera(camera),
            image=_image(size, quality, 90),
        )
        t = self._unary("CreateSession", request)
        return SessionTokens(t.session_id, t.presenter_token, t.viewer_token)

    def join(
        self,
        session: Union[SessionTokens, str],
        token: Optional[str] = None,
        audio: bool = False,
        take_over: bool = False,
    ) -> "Interaction":
        """Joins a shared session: as presenter with its presenter token, as viewer with its
        viewer token (default: the viewer's, given SessionTokens)."""
        from hvcast.interaction import Interaction

        if isinstance(session, SessionTokens):
            session_id = _metadata_value(session.session_id, "session.session_id")
            token = token if token is not None else session.viewer_token
        else:
            session_id = _metadata_value(session, "session")
        if not token:
            raise ValueError("join needs the session's presenter or viewer token")
        attach = pb.Attach(session_id=session_id, token=token, audio=bool(audio), take_over=take_over)
        return Interaction(self, attach)

    # -- plumbing -------------------------------------------------------------------------------

    def _unary(self, method: str, request: Any) -> Any:
        try:
            return getattr(self._stub, method)(request, metadata=self._metadata, timeout=self.timeout)
        except grpc.RpcError as e:
            raise from_rpc_error(e, method) from None

    def _stream(self, method: str, request: Any) -> Iterator[Any]:
        call = getattr(self._stub, method)(request, metadata=self._metadata)
        try:
            for item in call:
                yield item
        except grpc.RpcError as e:
            raise from_rpc_error(e, method) from None
        finally:
            call.cancel()

    def _open_interact(self, requests: Iterator[pb.ClientUpdate], session_id: str = "") -> Any:
        # Behind a proxy, a shared session's id routes the stream to the replica that holds it.
        metadata = self._metadata + ((("hvcast-session", session_id),) if session_id else ())
        return self._stub.Interact(requests, metadata=metadata)

    def _sequence_request(
        self, scene, frames, time_from, time_to, size, camera, orbit_deg, quality, effects, jpeg_quality
    ) -> pb.SequenceRequest:
        if not (isinstance(frames, int) and not isinstance(frames, bool) and 1 <= frames <= 10000):
            raise ValueError(f"frames must be an integer in [1, 10000], not {frames!r}")
        _require_finite(orbit_deg, "orbit_deg")
        request = pb.SequenceRequest(
            scene=_name(scene, "scene"),
            time_from=_time(time_from, "time_from"),
            time_to=_time(time_to, "time_to"),
            frame_count=frames,
            camera=_camera(camera),
            orbit_deg=float(orbit_deg),
            image=_image(size, quality, jpeg_quality),
        )
        self._set_effects(request.effects, scene, effects)
        return request

    def _set_effects(self, target: pb.EffectsOverride, scene: str, effects: EffectsLike) -> None:
        if effects is None:
            return
        if isinstance(effects, scene_pb2.Effects):
            chosen = effects
        elif isinstance(effects, Mapping):
            if scene not in self._effects_of:
                self.describe(scene)
            chosen = scene_pb2.Effects()
            chosen.CopyFrom(self._effects_of[scene])
            for key, value in effects.items():
                _set_effect(chosen, key, value)
        else:
            raise TypeError(f"effects must be a dict or an Effects message, not {type(effects).__name__}")
        target.set = True
        target.effects.CopyFrom(chosen)


@dataclass(frozen=True)
class MadeScene:
    """What ``Client.load_files`` made: the scene's description, every guess the server made
    (each file's role, the frame order, the isovalue, the colour range, the probe, ...), and the
    scene as JSON: edit it and load it again with ``Client.load_scene(json=...)``."""

    description: pb.SceneDescription
    guesses: List[str] = field(default_factory=list)
    scene_json: str = ""

    @property
    def name(self) -> str:
        return self.description.name

    def __repr__(self) -> str:
        d = self.description
        return f"MadeScene({d.name!r}, {d.frame_count} frames, {len(self.guesses)} guesses)"


class AudioTrack:
    """A probe's sound as the server sent it: Opus packets with the probe's length and pitch."""

    def __init__(self, packets: Sequence[pb.AudioPacket]):
        self.packets = list(packets)

    @property
    def seconds(self) -> float:
        return sum(p.samples for p in self.packets) / 48000.0

    def pitch(self) -> List[Tuple[float, float, float]]:
        """(scene time, length in bohr, pitch in Hz) per packet."""
        return [(p.scene_time, p.length_bohr, p.pitch_hz) for p in self.packets]

    def ogg_opus(self) -> bytes:
        """The whole track as an Ogg Opus file's bytes."""
        import io

        buffer = io.BytesIO()
        self._write(buffer)
        return buffer.getvalue()

    def save(self, path: PathLike) -> Path:
        """Writes the track as an Ogg Opus file; returns the path."""
        p = Path(path)
        with open(p, "wb") as f:
            self._write(f)
        return p

    def _write(self, out: Any) -> None:
        if not self.packets:
            raise ValueError("no audio packets to write")
        writer = OggOpusWriter(out, pre_skip=self.packets[0].pre_skip)
        for p in self.packets:
            writer.add(p.opus, p.first_sample + p.samples)
        writer.close()

    def __repr__(self) -> str:
        probe = self.packets[0].probe if self.packets else "?"
        return f"AudioTrack({probe!r}, {len(self.packets)} packets, {self.seconds:.2f} s)"


# -- argument checks (before anything is sent) -------------------------------------------------


def _require_finite(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, not {value!r}")
    return float(value)


def _time(value: Any, name: str) -> float:
    t = _require_finite(value, name)
    if not 0.0 <= t <= 1.0:
        raise ValueError(f"{name} must lie in [0, 1] (scene time along the path), not {value!r}")
    return t


def _name(value: Any, name: str) -> str:
    if not isinstance(value, str) or not value:
        raise ValueError(f"{name} must be a non-empty string, not {value!r}")
    return value


# Values sent as gRPC metadata (a session id routes the stream behind a proxy): printable ASCII
# and a bound, as client/connection.h checks them, so a bad id is a ValueError, not a failed call.
_MAX_METADATA_VALUE_BYTES = 256


def _metadata_value(value: Any, name: str) -> str:
    value = _name(value, name)
    if len(value) > _MAX_METADATA_VALUE_BYTES:
        raise ValueError(
            f"{name}: {len(value)} characters, more than the {_MAX_METADATA_VALUE_BYTES} "
            "a value sent as gRPC metadata may have"
        )
    for i, c in enumerate(value):
        if not " " <= c <= "~":
            raise ValueError(
                f"{name}: character {i} ({c!r}) is not printable ASCII, which gRPC metadata must be"
            )
    return value


def _vec3(value: Any, name: str) -> pb.Vec3:
    try:
        x, y, z = (float(c) for c in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be three numbers (bohr), not {value!r}") from None
    for c in (x, y, z):
        _require_finite(c, name)
    return pb.Vec3(x=x, y=y, z=z)


def _camera(camera: CameraLike) -> pb.Camera:
    if camera is None:
        return orbit(0.0, 0.0)
    if isinstance(camera, pb.Camera):
        return camera
    if isinstance(camera, Mapping):
        if "azimuth" in camera or "elevation" in camera:
            return orbit(camera.get("azimuth", 0.0), camera.get("elevation", 0.0))
        known = {"eye", "target", "up", "fov", "orthographic"}
        unknown = set(camera) - known
        if unknown:
            raise ValueError(
                f"camera: unknown key(s) {sorted(unknown)}; use azimuth/elevation or "
                "eye/target/up/fov/orthographic"
            )
        if "eye" not in camera or "target" not in camera:
            raise ValueError("camera needs eye and target (bohr), or azimuth/elevation")
        return look_at(
            camera["eye"],
            camera["target"],
            camera.get("up", (0.0, 0.0, 1.0)),
            camera.get("fov", 35.0),
            camera.get("orthographic", False),
        )
    raise TypeError(f"camera must be a dict, a Camera message or None, not {type(camera).__name__}")


def _size(size: Any) -> Tuple[int, int]:
    try:
        w, h = size
    except (TypeError, ValueError):
        raise ValueError(f"size must be (width, height) in pixels, not {size!r}") from None
    for v in (w, h):
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise ValueError(f"size must be (width, height) of positive integers, not {size!r}")
    return w, h


def _image(size: Any, quality: str, jpeg_quality: int) -> pb.ImageOptions:
    w, h = _size(size)
    if quality not in QUALITIES:
        raise ValueError(f"quality must be one of {', '.join(QUALITIES)}, not {quality!r}")
    if isinstance(jpeg_quality, bool) or not isinstance(jpeg_quality, int) or not 1 <= jpeg_quality <= 100:
        raise ValueError(f"jpeg_quality must be an integer in [1, 100], not {jpeg_quality!r}")
    return pb.ImageOptions(width=w, height=h, quality=QUALITIES[quality], jpeg_quality=jpeg_quality)


def _set_effect(effects: scene_pb2.Effects, key: str, value: Any) -> None:
    if key == "optical_model":
        if value not in OPTICAL_MODELS:
            raise ValueError(f"effects: optical_model must be one of {', '.join(OPTICAL_MODELS)}, not {value!r}")
        effects.optical_model = OPTICAL_MODELS[value]
        return
    if key not in ("shading", "isosurface_highlight", "balls_and_sticks", "audio"):
        raise ValueError(
            f"effects: unknown effect {key!r} (optical_model, shading, isosurface_highlight, "
            "balls_and_sticks, audio)"
        )
    if not isinstance(value, bool):
        raise ValueError(f"effects: {key} must be True or False, not {value!r}")
    setattr(effects, key, value)


def _channel_credentials(tls: Union[None, bool, PathLike, TLS]) -> Optional[grpc.ChannelCredentials]:
    if tls is None or tls is False:
        return None
    if tls is True:
        return grpc.ssl_channel_credentials()
    if isinstance(tls, (str, Path)):
        tls = TLS(ca=tls)
    if not isinstance(tls, TLS):
        raise TypeError(f"tls must be None, True, a CA file's path or hvcast.TLS, not {type(tls).__name__}")

    def read(path: Optional[PathLike], what: str) -> Optional[bytes]:
        if path is None:
            return None
        try:
            return Path(path).read_bytes()
        except OSError as e:
            raise ValueError(f"tls: cannot read the {what} file {str(path)!r}: {e.strerror}") from None

    if (tls.cert is None) != (tls.key is None):
        raise ValueError("tls: a client certificate needs both cert and key")
    return grpc.ssl_channel_credentials(
        root_certificates=read(tls.ca, "CA"),
        private_key=read(tls.key, "key"),
        certificate_chain=read(tls.cert, "certificate"),
    )


def _progress_bar(total: int, description: str, unit: str = "frame") -> Any:
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    # disable=None: shown on a terminal (and in Jupyter), silent in logs and pipes.
    scale = {"unit_scale": True, "unit_divisor": 1024} if unit == "B" else {}
    return tqdm(total=total, desc=description, unit=unit, disable=None, **scale)
