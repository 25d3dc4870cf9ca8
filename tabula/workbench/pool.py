"""One session per page, kept in step with the case the page sends, so edits re-synthesize incrementally.

A page sends its whole case with every request (the server holds nothing a page cannot resend). With a
session token, the pool keeps that page's :class:`~tabula.session.Session` and brings it up to date by
editing recordings: the recordings both share from the start are kept with their results, the rest are
removed from the end and the new ones added, so only what an edit touches is synthesized again
(docs/semantics.md, "World changes between recordings"). Anything else that changed (domain, world,
penalties, map, backend, time limit) starts a new session. At most :data:`POOL_SIZE` sessions are kept
(the least recently used is dropped); each has a lock, so two requests of one page never edit it at once.
"""

from __future__ import annotations

import re
import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Callable, Sequence, TypeVar

from tabula.errors import InputError
from tabula.model import Case, Recording
from tabula.session import Session
from tabula.workbench.cases import session_for
from tabula.workbench.store import Store

__all__ = ["SessionPool", "sync_recordings", "POOL_SIZE"]

POOL_SIZE = 16
"""Sessions kept at once (one per open page)."""

T = TypeVar("T")
_TOKEN = re.compile(r"[A-Za-z0-9_-]{1,64}")


def sync_recordings(session: Session, recordings: Sequence[Recording]) -> int:
    """Edit ``session`` until it holds ``recordings``; returns how many leading recordings were kept."""
    current = session.recordings
    kept = 0
    while kept < min(len(current), len(recordings)) and current[kept] == recordings[kept]:
        kept += 1
    for index in range(len(current) - 1, kept - 1, -1):  # from the end: nothing after it to redo
        session.remove_recording(index)
    for recording in recordings[kept:]:
        session.add_recording(recording)
    return kept


@dataclass
class _Entry:
    """A page's session, the settings it was made with, and the lock its edits take."""

    settings: tuple
    session: Session
    lock: threading.Lock = field(default_factory=threading.Lock)


class SessionPool:
    """Sessions by page token, least recently used first out."""

    def __init__(self, store: Store, size: int = POOL_SIZE) -> None:
        self.store = store
        self.size = size
        self._lock = threading.Lock()
        self._entries: OrderedDict[str, _Entry] = OrderedDict()

    def run(self, token: str | None, case: Case, backend: str, time_limit: float,
            job: Callable[[Session], T]) -> T:
        """Bring the page's session in step with ``case`` and call ``job`` on it (a fresh session without a token)."""
        if token is None:
            session = session_for(case, self.store, backend, time_limit)
            sync_recordings(session, case.recordings)
            return job(session)
        if not isinstance(token, str) or not _TOKEN.fullmatch(token):
            raise InputError("session", token, "a session token is 1 to 64 letters, digits, '_' or '-'")
        settings = (case.domain, case.world, case.penalties, case.map, backend, time_limit)
        entry = self._entry(token, case, settings, backend, time_limit)
        with entry.lock:
            try:
                sync_recordings(entry.session, case.recordings)
            except BaseException:
                self.forget(token)  # a session an error interrupted may be half edited: start afresh next time
                raise
            return job(entry.session)

    def _entry(self, token: str, case: Case, settings: tuple, backend: str, time_limit: float) -> _Entry:
        with self._lock:
            entry = self._entries.get(token)
            if entry is not None and entry.settings == settings:
                self._entries.move_to_end(token)
                return entry
        entry = _Entry(settings, session_for(case, self.store, backend, time_limit))
        with self._lock:
            self._entries[token] = entry
            self._entries.move_to_end(token)
            while len(self._entries) > self.size:
                self._entries.popitem(last=False)
        return entry

    def forget(self, token: str) -> None:
        """Drop a page's session."""
        with self._lock:
            self._entries.pop(token, None)

    def __len__(self) -> int:
        with self._lock:
            return len(self._entries)
