"""Exceptions: every failed call raises an HvcastError carrying the gRPC status and the
server's message (which names the field that was wrong)."""

from __future__ import annotations

import grpc


class HvcastError(Exception):
    """A call the server refused or could not finish.

    ``code`` is the gRPC status code (``grpc.StatusCode``), ``message`` the server's own words.
    """

    def __init__(self, code: grpc.StatusCode, message: str, call: str = ""):
        self.code = code
        self.message = message
        self.call = call
        where = f"{call}: " if call else ""
        super().__init__(f"{where}{code.name}: {message}")


class InvalidArgument(HvcastError, ValueError):
    """A request field out of range or malformed (INVALID_ARGUMENT)."""


class NotFound(HvcastError, LookupError):
    """No such scene, session or probe (NOT_FOUND)."""


class Unavailable(HvcastError, ConnectionError):
    """The server cannot be reached, or went away during the call (UNAVAILABLE)."""


class Unauthenticated(HvcastError, PermissionError):
    """A missing or wrong API token, or a session token that does not fit (UNAUTHENTICATED,
    PERMISSION_DENIED)."""


class ResourceExhausted(HvcastError):
    """Over one of the server's limits: image size, frame cost, sessions (RESOURCE_EXHAUSTED)."""


class FailedPrecondition(HvcastError):
    """Not possible in the current state, such as a second presenter (FAILED_PRECONDITION)."""


_BY_CODE = {
    grpc.StatusCode.INVALID_ARGUMENT: InvalidArgument,
    grpc.StatusCode.OUT_OF_RANGE: InvalidArgument,
    grpc.StatusCode.NOT_FOUND: NotFound,
    grpc.StatusCode.UNAVAILABLE: Unavailable,
    grpc.StatusCode.UNAUTHENTICATED: Unauthenticated,
    grpc.StatusCode.PERMISSION_DENIED: Unauthenticated,
    grpc.StatusCode.RESOURCE_EXHAUSTED: ResourceExhausted,
    grpc.StatusCode.FAILED_PRECONDITION: FailedPrecondition,
}


def error_for(code: grpc.StatusCode, message: str, call: str = "") -> HvcastError:
    """The exception for a status code: its subclass where there is one."""
    return _BY_CODE.get(code, HvcastError)(code, message, call)


def from_rpc_error(error: grpc.RpcError, call: str = "") -> HvcastError:
    """The exception for a failed gRPC call."""
    code = error.code() if hasattr(error, "code") else grpc.StatusCode.UNKNOWN
    details = error.details() if hasattr(error, "details") else str(error)
    return error_for(code, details or "", call)
