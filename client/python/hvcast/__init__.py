"""hvcast: the Python client of the hvcast render service.

    import hvcast
    with hvcast.Client("127.0.0.1:50051") as c:
        f = c.frame("hcn-hnc", time=0.5, size=(640, 480), camera=hvcast.orbit(30, 15))
        f.save("hcn.jpg")

See client/python/README.md for the guide.
"""

from hvcast.client import TLS, AudioTrack, Client, MadeScene, SessionTokens, look_at, orbit
from hvcast.errors import (
    FailedPrecondition,
    HvcastError,
    InvalidArgument,
    NotFound,
    ResourceExhausted,
    Unauthenticated,
    Unavailable,
)
from hvcast.frame import Frame
from hvcast.interaction import Interaction

__version__ = "0.1.0"

__all__ = [
    "AudioTrack",
    "Client",
    "FailedPrecondition",
    "Frame",
    "HvcastError",
    "Interaction",
    "InvalidArgument",
    "MadeScene",
    "NotFound",
    "ResourceExhausted",
    "SessionTokens",
    "TLS",
    "Unauthenticated",
    "Unavailable",
    "look_at",
    "orbit",
]
