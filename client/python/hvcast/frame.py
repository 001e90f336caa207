"""One rendered frame: the JPEG as the server sent it, what it shows, and how long it took."""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Union

from hvcast.v1 import service_pb2 as pb


@dataclass(frozen=True)
class Frame:
    """A frame from RenderFrame, RenderSequence or a session.

    ``jpeg`` is the encoded image; ``image()`` and ``array()`` decode it (Pillow, and numpy for
    the array); in Jupyter the frame shows itself.
    """

    jpeg: bytes
    width: int
    height: int
    time: float  # scene time in [0, 1]
    quality: str  # the preset it was rendered at: "draft", "interactive", "final", "reference"
    sequence: int  # per stream, from 1
    render_ms: float
    encode_ms: float
    kernel_ms: float  # GPU kernel time; negative on the CPU backend
    samples_per_pixel: float
    update_sequence: int = 0  # in a session: the newest update this frame reflects

    @classmethod
    def from_proto(cls, f: pb.Frame) -> "Frame":
        return cls(
            jpeg=bytes(f.jpeg),
            width=f.width,
            height=f.height,
            time=f.scene_time,
            quality=pb.Quality.Name(f.quality).lower(),
            sequence=f.sequence,
            render_ms=f.timings.render_ms,
            encode_ms=f.timings.encode_ms,
            kernel_ms=f.timings.kernel_ms,
            samples_per_pixel=f.timings.samples_per_pixel,
            update_sequence=f.update_sequence,
        )

    def image(self) -> Any:
        """The frame as a PIL image (RGB). Needs Pillow."""
        try:
            from PIL import Image
        except ImportError as e:
            raise ImportError(
                "Frame.image() needs Pillow (pip install pillow, or Debian's python3-pil)"
            ) from e
        img = Image.open(io.BytesIO(self.jpeg))
        img.load()
        return img.convert("RGB")

    def array(self) -> Any:
        """The frame as a numpy array of shape (height, width, 3), uint8. Needs numpy and
        Pillow (to decode the JPEG)."""
        try:
            import numpy as np
        except ImportError as e:
            raise ImportError(
                "Frame.array() needs numpy (pip install numpy, or Debian's python3-numpy)"
            ) from e
        return np.asarray(self.image(), dtype=np.uint8)

    def save(self, path: Union[str, Path]) -> Path:
        """Writes the JPEG as it came (no re-encoding); returns the path."""
        p = Path(path)
        p.write_bytes(self.jpeg)
        return p

    def _repr_jpeg_(self) -> bytes:
        return self.jpeg

    def __repr__(self) -> str:
        return (
            f"Frame({self.width}x{self.height}, t={self.time:.4f}, {self.quality}, "
            f"{len(self.jpeg)} bytes JPEG, render {self.render_ms:.1f} ms)"
        )
