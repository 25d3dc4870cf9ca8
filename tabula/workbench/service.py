"""The studio's operations on JSON, independent of HTTP: each takes what a request carries and returns JSON.

``tabula.studio`` only moves these between HTTP and a worker thread. Inputs are checked here, with the
library's one-line errors (an :class:`~tabula.errors.InputError` naming the field and the value).
"""

from __future__ import annotations

import base64
import binascii
import json
import re
from typing import Any, Callable, Protocol, TypeVar

from tabula.audit import verify_session
from tabula.errors import InputError
from tabula.model import Domain
from tabula.model.program import Program
from tabula.picture import program_picture
from tabula.program.render import program_from_json
from tabula.session import Session
from tabula.verify import verify_program
from tabula.workbench import answers
from tabula.workbench.cases import read_case, read_world
from tabula.workbench.pool import SessionPool
from tabula.workbench.store import MapInfo, Store, example_names
from tabula.workbench.store import example_data as _example_data

__all__ = ["warm_up", "domain_list", "upload_domain", "upload_map", "example_list", "example_data", "parse", "synthesize",
           "verify", "simulate", "render", "export", "MAX_UTTERANCE", "MAX_PROPERTIES"]

MAX_UTTERANCE = 2000
"""Longest utterance parsed (characters)."""
MAX_PROPERTIES = 50
"""Most properties verified in one request."""
DEFAULT_SIM_STEPS = 50
"""Step limit of a simulation unless the request gives one (as ``tabula simulate``)."""

T = TypeVar("T")
MEDIA = {"json": "application/json", "text": "text/plain", "dot": "text/vnd.graphviz", "legacy": "text/plain",
         "yasmin": "application/xml", "svg": "image/svg+xml", "png": "image/png"}
SUFFIX = {"json": ".json", "text": ".txt", "dot": ".dot", "legacy": ".txt", "yasmin": ".xml", "svg": ".svg",
          "png": ".png"}


class Settings(Protocol):
    """What a solving request asks for besides its body."""

    backend: str
    time_limit: float
    session: str | None
    feedback: bool


def warm_up() -> None:
    """Load the language front end (WordNet's verb table, derived through nltk if it is not kept yet) and
    the verifier once, before worker threads run: nltk's modules are not safe to import from two threads at once."""
    from tabula.language import parse_utterance
    from tabula.model.load import load_domain
    from tabula.verify import structure  # noqa: F401  (imported on first use by the feedback)

    parse_utterance("go to the kitchen", load_domain("home"))


def _object(data: Any, field: str, known: set[str]) -> dict:
    if not isinstance(data, dict):
        raise InputError(field, type(data).__name__, "must be a JSON object")
    unknown = sorted(set(data) - known)
    if unknown:
        raise InputError(f"{field}.{unknown[0]}" if field != "body" else unknown[0], data[unknown[0]],
                         f"unknown field; known: {', '.join(sorted(known))}")
    return data


# ---------------------------------------------------------------- reference data and uploads


def domain_list(store: Store) -> dict[str, Any]:
    """The domains a case may name, shipped first, each with its description."""
    uploaded = store.domains()
    out = []
    for name in store.domain_names():
        domain = uploaded.get(name) or store.domain(name)
        out.append({"name": name, "description": domain.description, "uploaded": name in uploaded})
    return {"domains": out}


def upload_domain(store: Store, name: Any, data: Any) -> dict[str, Any]:
    """Keep an uploaded domain file; its name is how cases refer to it."""
    domain = store.add_domain(name, data)
    return {"name": name, "domain": domain.model_dump(mode="json")}


def upload_map(store: Store, data: Any) -> MapInfo:
    """Keep an uploaded ROS map: ``{"name": FILE.pgm, "yaml": TEXT, "pgm": BASE64}``."""
    data = _object(data, "map", {"name", "yaml", "pgm"})
    for key in ("name", "yaml", "pgm"):
        if not isinstance(data.get(key), str):
            raise InputError(f"map.{key}", data.get(key), "missing or not a string")
    try:
        pgm = base64.b64decode(data["pgm"], validate=True)
    except (binascii.Error, ValueError):
        raise InputError("map.pgm", None, "not base64: send the PGM file's bytes base64-encoded") from None
    return store.add_map(data["name"], data["yaml"], pgm)


def example_list() -> dict[str, Any]:
    """The bundled examples: name and description."""
    return {"examples": [{"name": n, "description": _example_data(n).get("description", "")}
                         for n in example_names()]}


def example_data(name: str) -> Any:
    """One bundled example, as its file holds it."""
    return _example_data(name)


# ---------------------------------------------------------------- the library


def parse(store: Store, data: Any) -> dict[str, Any]:
    """``{"utterance", "case"?, "domain"?, "previous"?}`` -> the hints (``tabula parse --format json``), with the
    case's world (its recordings may be missing) or only a domain (default ``home``); ``previous`` is the
    utterance of the recording before (``tabula parse --after``)."""
    from tabula.language import parse_utterance

    data = _object(data, "body", {"utterance", "case", "domain", "previous"})
    utterance = _utterance(data, "utterance")
    previous = _utterance(data, "previous") if "previous" in data else None
    if "case" in data:
        domain, world = read_world(data["case"], store)
    else:
        domain, world = store.domain(data.get("domain", "home")), None
    return {"hints": parse_utterance(utterance, domain, world, previous).as_json(domain)}


def _utterance(data: dict[str, Any], field: str) -> str:
    """``data[field]``, a string of at most :data:`MAX_UTTERANCE` characters."""
    text = data.get(field)
    if not isinstance(text, str):
        raise InputError(field, text, "missing or not a string")
    if len(text) > MAX_UTTERANCE:
        raise InputError(field, len(text), f"too long: at most {MAX_UTTERANCE} characters")
    return text


def synthesize(pool: SessionPool, data: Any, opts: Settings) -> dict[str, Any]:
    """Body: a case -> :func:`tabula.workbench.answers.synthesis_answer`."""
    case = read_case(data, pool.store)
    feedback_time = opts.time_limit if opts.feedback else None
    return pool.run(opts.session, case, opts.backend, opts.time_limit,
                    lambda s: answers.synthesis_answer(s, feedback_time))


def _program_of(session: Session) -> Program:
    if session.failed is not None:
        raise InputError("recordings", None, answers.failure_message(session.failed))
    program = session.program
    if program is None:
        raise InputError("recordings", None, "no program")
    return program


def _on_program(pool: SessionPool, data: dict, opts: Settings,
                job: Callable[[Program, Domain, Session | None, str], T]) -> T:
    """Run ``job`` on the program of ``data["case"]`` (synthesized) or ``data["program"]`` (as it is)."""
    if ("case" in data) == ("program" in data):
        raise InputError("body", sorted(data), "give either a case or a program")
    if "program" in data:
        program = program_from_json(json.dumps(data["program"]))
        domain = pool.store.domain(data.get("domain") or program.domain)
        return job(program, domain, None, "program")
    case = read_case(data["case"], pool.store)
    return pool.run(opts.session, case, opts.backend, opts.time_limit,
                    lambda s: job(_program_of(s), s.domain, s, case.name))


def verify(pool: SessionPool, data: Any, opts: Settings) -> dict[str, Any]:
    """``{case | program + domain?, properties}`` -> ``tabula verify --format json`` and its text."""
    data = _object(data, "body", {"case", "program", "domain", "properties"})
    properties = data.get("properties", [])
    if not isinstance(properties, list) or not all(isinstance(p, str) for p in properties):
        raise InputError("properties", properties, "must be a list of property texts")
    if len(properties) > MAX_PROPERTIES:
        raise InputError("properties", len(properties), f"at most {MAX_PROPERTIES} properties at once")

    def job(program: Program, domain: Domain, session: Session | None, source: str) -> dict[str, Any]:
        if session is None:
            return answers.verification_answer(verify_program(program, domain, properties), source, False)
        return answers.verification_answer(verify_session(session, properties), source, True)

    return _on_program(pool, data, opts, job)


def simulate(pool: SessionPool, data: Any, opts: Settings) -> dict[str, Any]:
    """``{case | program + domain?, events, steps}`` -> ``tabula simulate --format json`` and the choices."""
    data = _object(data, "body", {"case", "program", "domain", "events", "steps"})
    events, steps = data.get("events", []), data.get("steps", DEFAULT_SIM_STEPS)
    return _on_program(pool, data, opts, lambda p, d, s, src: answers.simulation_answer(p, d, events, steps))


def render(pool: SessionPool, data: Any, opts: Settings, kind: str, fmt: str) -> str | bytes:
    """Body: a case -> its map picture (``kind=map``) or automaton picture (``kind=program``), SVG or PNG."""
    if kind not in ("map", "program"):
        raise InputError("kind", kind, "must be map or program")
    if fmt not in ("svg", "png"):
        raise InputError("format", fmt, "must be svg or png")
    case = read_case(data, pool.store)
    if kind == "map":
        return pool.run(opts.session, case, opts.backend, opts.time_limit, lambda s: answers.map_picture(case, s, fmt))
    return pool.run(opts.session, case, opts.backend, opts.time_limit,
                    lambda s: program_picture(_program_of(s), fmt))


def export(pool: SessionPool, data: Any, opts: Settings, fmt: str) -> tuple[str | bytes, str, str]:
    """Body: a case -> (file content, media type, file name) of its program in ``fmt``."""
    if fmt not in answers.EXPORTS:
        raise InputError("format", fmt, f"unknown export format; known: {', '.join(answers.EXPORTS)}")
    case = read_case(data, pool.store)
    body = pool.run(opts.session, case, opts.backend, opts.time_limit,
                    lambda s: answers.export_program(_program_of(s), fmt))
    stem = re.sub(r"[^A-Za-z0-9._-]", "_", case.name)[:80] or "case"
    return body, MEDIA[fmt], f"{stem}-program{SUFFIX[fmt]}"
