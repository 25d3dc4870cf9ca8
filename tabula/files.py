"""Reading and writing files safely: regular files only, with size limits; outputs whole or not at all.

Every file Tabula reads comes through :func:`read_bytes` / :func:`read_text`, and every file it
writes through :func:`write_bytes_atomic` / :func:`write_text_atomic`. A path that is missing, a
directory, a FIFO or device, too long, looping, or larger than its limit is an :class:`InputError`
naming the field and the path, never a hang, a traceback or a read that exhausts memory.

>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> write_text_atomic("hello\\n", folder / "out.txt", "output")
>>> read_text(folder / "out.txt", "input", limit=100)
'hello\\n'
>>> read_text("/dev/zero", "input", limit=100)
Traceback (most recent call last):
...
tabula.errors.InputError: input: cannot read: not a regular file (got '/dev/zero')
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from pathlib import Path

from tabula.errors import InputError

__all__ = [
    "CASE_FILE_LIMIT", "MAP_IMAGE_LIMIT", "MAP_YAML_LIMIT", "PROGRAM_FILE_LIMIT",
    "check_output", "read_bytes", "read_text", "write_bytes_atomic", "write_text_atomic",
]

CASE_FILE_LIMIT = 16 * 1024 * 1024
"""Largest case or domain file read (bytes)."""
PROGRAM_FILE_LIMIT = 16 * 1024 * 1024
"""Largest program JSON file read (bytes)."""
MAP_YAML_LIMIT = 1024 * 1024
"""Largest map YAML file read (bytes)."""
MAP_IMAGE_LIMIT = 64 * 1024 * 1024
"""Largest map image read (bytes): a 8,000 x 8,000 PGM fits."""

_REASONS = {
    errno.ENOENT: "no such file",
    errno.EISDIR: "is a directory, not a file",
    errno.EACCES: "permission denied",
    errno.EPERM: "permission denied",
    errno.ENAMETOOLONG: "file name too long",
    errno.ELOOP: "too many levels of symbolic links",
    errno.ENOTDIR: "a component of the path is not a directory",
}


def _reason(exc: OSError) -> str:
    return "cannot read: " + _REASONS.get(exc.errno or 0, exc.strerror or exc.__class__.__name__)


def read_bytes(
    path: str | Path, field: str, *, limit: int, what: str = "file", error: type[InputError] = InputError
) -> bytes:
    """The bytes of the regular file ``path``, at most ``limit`` of them; InputError otherwise.

    The file is opened without blocking (a FIFO cannot hang the reader) and checked to be a regular
    file before anything is read; reading stops one byte past the limit. ``error`` is the
    InputError subclass raised (a map reader raises its MapError).
    """
    shown = str(path)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except ValueError:  # a NUL byte in the path
        raise error(field, shown, f"not a valid {what} path") from None
    except OSError as exc:
        raise error(field, shown, _reason(exc) if exc.errno != errno.ENOENT else f"no such {what}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise error(field, shown, "cannot read: not a regular file")
        if info.st_size > limit:
            raise error(field, shown, f"{what} too large ({info.st_size} bytes; the limit is {limit})")
        chunks, total = [], 0
        while total <= limit:
            chunk = os.read(fd, min(1 << 20, limit + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
        if total > limit:
            raise error(field, shown, f"{what} too large (more than {limit} bytes)")
        return b"".join(chunks)
    except OSError as exc:
        raise error(field, shown, _reason(exc)) from None
    finally:
        os.close(fd)


def read_text(
    path: str | Path, field: str, *, limit: int, what: str = "file", error: type[InputError] = InputError
) -> str:
    """The UTF-8 text of the regular file ``path`` (see :func:`read_bytes`)."""
    data = read_bytes(path, field, limit=limit, what=what, error=error)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(field, str(path), f"not UTF-8 text (byte {exc.start})") from None


def _check_target(target: Path, field: str) -> Path:
    directory = target.parent if str(target.parent) else Path(".")
    try:
        if target.is_dir():
            raise InputError(field, str(target), "is a directory; give a file name")
        if not directory.is_dir():
            raise InputError(field, str(target), "its folder does not exist")
    except (OSError, ValueError):
        raise InputError(field, str(target), "not a valid output path") from None
    return directory


def check_output(path: str | Path | None, field: str = "output") -> None:
    """Check, before any work, that ``path`` can be written: its folder exists and it is not a directory
    (``None`` or ``-``: standard output). The same InputError the write itself would raise."""
    if path is None or str(path) in ("", "-"):
        return
    _check_target(Path(path), field)


def write_bytes_atomic(data: bytes, path: str | Path, field: str = "output") -> None:
    """Write ``data`` to ``path`` whole or not at all (a temporary file in the same folder, then a rename).

    A missing folder, a directory as target or an unwritable place is an InputError; nothing is left behind.
    """
    target = Path(path)
    directory = _check_target(target, field)
    try:
        mode = target.stat().st_mode & 0o777 if target.is_file() else 0o644  # mkstemp would leave 0600
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{target.name[:100]}.", suffix=".tmp")
    except OSError as exc:
        raise InputError(field, str(target), f"cannot write ({exc.strerror or exc.__class__.__name__})") from None
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.chmod(tmp, mode)
        os.replace(tmp, target)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise InputError(field, str(target), f"cannot write ({exc.strerror or exc.__class__.__name__})") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text_atomic(text: str, path: str | Path, field: str = "output") -> None:
    """Write ``text`` as UTF-8 (no newline translation) whole or not at all."""
    write_bytes_atomic(text.encode("utf-8"), path, field)
