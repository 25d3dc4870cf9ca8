"""HTTP plumbing of the studio: bounded JSON bodies, query options, errors as the CLI's one-line messages.

Every error leaves as ``{"error": "FIELD: MESSAGE (got VALUE)", "field": ..., "kind": ...}``: the same
line ``tabula`` prints after ``error:``. Bad input is HTTP 422, a body that is too large 413, one that
is not JSON 400, a POST without a JSON content type 415; a missing tool (graphviz, WordNet, a solver) 503.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from starlette.requests import Request
from starlette.responses import JSONResponse

from tabula.errors import CaseFormatError, InputError, TabulaError
from tabula.model.load import parse_json_text

__all__ = ["BODY_LIMIT", "MAP_BODY_LIMIT", "BodyError", "Options", "read_json", "options", "error_response",
           "mib"]

BODY_LIMIT = 2 * 1024 * 1024
"""Largest request body (bytes) of every endpoint but the map upload."""
MAP_BODY_LIMIT = 24 * 1024 * 1024
"""Largest body of ``POST /api/maps`` (a 16 MiB PGM image, base64-encoded, with its YAML)."""
DEFAULT_TIME_LIMIT = 10.0
"""Seconds per solve unless the client asks for another limit."""


def mib(size: int) -> str:
    return f"{size / (1024 * 1024):g} MiB"


class BodyError(InputError):
    """A request body the server does not read: too large, not JSON, or not declared as JSON."""

    def __init__(self, status: int, value: Any, message: str) -> None:
        super().__init__("body", value, message)
        self.status = status


async def read_json(request: Request, limit: int = BODY_LIMIT) -> Any:
    """The request's JSON body, refused unless declared as JSON and at most ``limit`` bytes."""
    kind = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if kind != "application/json":
        raise BodyError(415, kind or None, "send the body as JSON (Content-Type: application/json)")
    declared = request.headers.get("content-length", "")
    if declared.isdigit() and int(declared) > limit:
        raise BodyError(413, int(declared), f"request body too large; the limit is {mib(limit)}")
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > limit:
            raise BodyError(413, size, f"request body too large; the limit is {mib(limit)}")
        chunks.append(chunk)
    try:
        text = b"".join(chunks).decode("utf-8")
        return parse_json_text(text, "request body", "body")
    except UnicodeDecodeError as exc:
        raise BodyError(400, None, f"not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except CaseFormatError as exc:
        raise BodyError(400, exc.value, exc.message) from None


@dataclass(frozen=True)
class Options:
    """What a solving request asks for besides its body (query parameters)."""

    backend: str
    time_limit: float
    session: str | None
    feedback: bool


def options(request: Request) -> Options:
    """``?backend=astar&time_limit=10&session=TOKEN&feedback=1`` (all optional), checked."""
    from tabula.workbench.cases import check_options

    q = request.query_params
    backend, seconds = check_options(q.get("backend", "astar"), q.get("time_limit", DEFAULT_TIME_LIMIT))
    flag = q.get("feedback", "1")
    if flag not in ("0", "1"):
        raise InputError("feedback", flag, "must be 0 or 1")
    return Options(backend, seconds, q.get("session") or None, flag == "1")


def error_response(exc: Exception) -> JSONResponse:
    """An error as JSON with its HTTP status (see the module docstring)."""
    if isinstance(exc, BodyError):
        status = exc.status
    elif isinstance(exc, InputError):
        status = 422
    elif isinstance(exc, TabulaError):
        status = 503
    else:
        raise exc
    body = {"error": str(exc), "kind": type(exc).__name__}
    if isinstance(exc, InputError):
        body["field"] = exc.field
    return JSONResponse(body, status_code=status)
