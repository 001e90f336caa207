"""An Interact stream as a context manager: updates go out as they are made, a reader thread
collects what comes back (frames, sound, notices, refused updates)."""

from __future__ import annotations

import queue
import threading
import time as clock
from typing import Any, Callable, Iterator, List, Optional, Sequence

import grpc

from hvcast.client import (
    CameraLike,
    EffectsLike,
    _camera,
    _image,
    _require_finite,
    _time,
)
from hvcast.errors import HvcastError, error_for, from_rpc_error  # noqa: F401
from hvcast.frame import Frame
from hvcast.v1 import service_pb2 as pb

_END = object()


class Interaction:
    """A private session, or a seat in a shared one (``Client.interact``, ``Client.join``).

    Each update method returns the update's sequence number; ``next_frame(after=seq)`` waits
    for the first frame that reflects it, and raises the server's error if it refused that
    update. ``role`` is "private", "presenter", "viewer" or "detached"; ``notices``, ``errors``
    and ``audio`` keep what the server said, refused and played.
    """

    def __init__(self, client: Any, attach: pb.Attach):
        self._client = client
        self._attach = attach
        self._outgoing: "queue.Queue[Any]" = queue.Queue()
        self._sequence = 0
        self._lock = threading.Condition()
        self._latest: Optional[Frame] = None
        self._frames_seen = 0
        self._ended: Optional[HvcastError] = None
        self._finished = False
        self._cancelled = False
        self._call: Any = None
        self._reader: Optional[threading.Thread] = None
        self.role = ""
        self.session_id = ""
        self.notices: List[pb.SessionNotice] = []
        self.errors: List[pb.UpdateError] = []
        self.audio: List[pb.AudioPacket] = []

    # -- lifetime -------------------------------------------------------------------------------

    def __enter__(self) -> "Interaction":
        self.open()
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def open(self, timeout: float = 30.0) -> None:
        """Attaches and waits for the server's first word: a notice (attached) or the end of
        the stream (refused: raised)."""
        self._send(attach=self._attach)
        self._call = self._client._open_interact(self._requests(), self._attach.session_id)
        self._reader = threading.Thread(target=self._read, name="hvcast-interact", daemon=True)
        self._reader.start()
        deadline = clock.monotonic() + timeout
        with self._lock:
            while not self.notices and not self._finished:
                if not self._lock.wait(timeout=max(0.0, deadline - clock.monotonic())):
                    break
            if self._ended is not None:
                raise self._ended
            if not self.notices:
                self.close()
                raise error_for(grpc.StatusCode.DEADLINE_EXCEEDED, f"no answer to the attach in {timeout} s", "Interact")

    def close(self) -> None:
        """Ends the stream (the session ends with its last client)."""
        self._outgoing.put(_END)
        if self._call is not None and not self._finished:
            self._cancelled = True
            self._call.cancel()
        if self._reader is not None:
            self._reader.join(timeout=10)

    # -- updates --------------------------------------------------------------------------------

    def set_time(self, t: float) -> int:
        """Moves scene time (and pauses play)."""
        return self._send(time=_time(t, "time"))

    def set_camera(self, camera: CameraLike) -> int:
        """A new camera (``hvcast.orbit``, ``hvcast.look_at``, a dict or a Camera)."""
        return self._send(camera=_camera(camera))

    def orbit(self, azimuth: float, elevation: float = 0.0) -> int:
        """The scene's framing turned by azimuth and elevation (degrees)."""
        return self.set_camera({"azimuth": azimuth, "elevation": elevation})

    def play(self, rate: float = 0.1, loop: bool = True) -> int:
        """Plays scene time at ``rate`` per second (0 pauses; negative runs back)."""
        return self._send(play=pb.Play(rate=_require_finite(rate, "rate"), loop=bool(loop)))

    def set_image(self, size: Sequence[int], quality: str = "interactive", jpeg_quality: int = 90) -> int:
        return self._send(image=_image(size, quality, jpeg_quality))

    def set_effects(self, effects: EffectsLike) -> int:
        """The scene's effects with these changed (as ``Client.frame`` takes them)."""
        override = pb.EffectsOverride()
        scene = self._attach.scene
        if isinstance(effects, dict) and not scene:
            raise ValueError("set_effects with a dict needs the scene: pass an Effects message in a joined session")
        self._client._set_effects(override, scene, effects)
        return self._send(effects=override)

    def set_probe(self, probe: str) -> int:
        """Switches the sound to another probe ("" turns it off)."""
        if not isinstance(probe, str):
            raise ValueError(f"probe must be a probe id (str), not {probe!r}")
        return self._send(probe=probe)

    def detach(self) -> int:
        """A viewer leaves the shared view for its own camera."""
        return self._send(detach=True)

    # -- what comes back ------------------------------------------------------------------------

    @property
    def latest(self) -> Optional[Frame]:
        """The newest frame received, or None."""
        with self._lock:
            return self._latest

    def next_frame(self, after: Optional[int] = None, timeout: float = 30.0) -> Frame:
        """The next frame to arrive, or with ``after`` the first frame reflecting that update
        (one already here counts). Raises the server's error where it refused update ``after``
        or ended the stream, and DEADLINE_EXCEEDED after ``timeout`` seconds."""
        deadline = clock.monotonic() + timeout
        with self._lock:
            seen = self._frames_seen
            while True:
                if after is not None:
                    refused = next((e for e in self.errors if e.client_sequence == after), None)
                    if refused is not None:
                        raise error_for(grpc.StatusCode(_code(refused.code)), refused.message, "Interact update")
                    if self._latest is not None and self._latest.update_sequence >= after:
                        return self._latest
                elif self._frames_seen > seen:
                    return self._latest  # type: ignore[return-value]
                if self._finished:
                    raise self._ended or error_for(grpc.StatusCode.CANCELLED, "the stream ended", "Interact")
                left = deadline - clock.monotonic()
                if left <= 0 or not self._lock.wait(timeout=left):
                    if clock.monotonic() >= deadline:
                        raise error_for(
                            grpc.StatusCode.DEADLINE_EXCEEDED, f"no frame within {timeout} s", "Interact"
                        )

    def wait_frame(self, predicate: Callable[[Frame], bool], timeout: float = 30.0) -> Frame:
        """The first frame, the latest one included, for which ``predicate`` holds: how a viewer
        waits for what the presenter did (``lambda f: f.time == 0.7``)."""
        deadline = clock.monotonic() + timeout
        with self._lock:
            while True:
                if self._latest is not None and predicate(self._latest):
                    return self._latest
                if self._finished:
                    raise self._ended or error_for(grpc.StatusCode.CANCELLED, "the stream ended", "Interact")
                left = deadline - clock.monotonic()
                if left <= 0:
                    raise error_for(
                        grpc.StatusCode.DEADLINE_EXCEEDED, f"no such frame within {timeout} s", "Interact"
                    )
                self._lock.wait(timeout=left)

    def frames(self, count: int, timeout: float = 30.0) -> Iterator[Frame]:
        """The next ``count`` frames as they arrive."""
        for _ in range(count):
            yield self.next_frame(timeout=timeout)

    # -- plumbing -------------------------------------------------------------------------------

    def _send(self, **update: Any) -> int:
        with self._lock:
            if self._finished:
                raise self._ended or error_for(grpc.StatusCode.CANCELLED, "the stream has ended", "Interact")
            self._sequence += 1
            sequence = self._sequence
        message = pb.ClientUpdate(client_sequence=sequence, client_time_us=int(clock.monotonic() * 1e6), **update)
        self._outgoing.put(message)
        return sequence

    def _requests(self) -> Iterator[pb.ClientUpdate]:
        while True:
            item = self._outgoing.get()
            if item is _END:
                return
            yield item

    def _read(self) -> None:
        error: Optional[HvcastError] = None
        try:
            for event in self._call:
                kind = event.WhichOneof("event")
                with self._lock:
                    if kind == "frame":
                        self._latest = Frame.from_proto(event.frame)
                        self._frames_seen += 1
                    elif kind == "audio":
                        self.audio.append(event.audio)
                    elif kind == "notice":
                        self.notices.append(event.notice)
                        self.role = event.notice.role
                        self.session_id = event.notice.session_id or self.session_id
                    elif kind == "error":
                        self.errors.append(event.error)
                    self._lock.notify_all()
        except grpc.RpcError as e:
            if not (self._cancelled and e.code() == grpc.StatusCode.CANCELLED):
                error = from_rpc_error(e, "Interact")
        with self._lock:
            self._ended = error
            self._finished = True
            self._lock.notify_all()


def _code(value: int) -> tuple:
    """grpc.StatusCode's value for a numeric status code."""
    for status in grpc.StatusCode:
        if status.value[0] == value:
            return status.value
    return grpc.StatusCode.UNKNOWN.value
