"""The studio's ASGI app: the page, its static files and a JSON API that mirrors the library.

Every endpoint is listed by ``GET /api`` and documented in docs/studio.md. Work that synthesizes, verifies
or draws runs in worker threads, at most :data:`SOLVERS` at once (every solve under the request's time
limit), so the event loop keeps serving the page while a long solve runs; lighter work (parsing, map
images, uploads) has its own :data:`HELPERS` threads.
"""

from __future__ import annotations

import os
from importlib import resources
from typing import Any, Callable

import anyio
from starlette.applications import Starlette
from starlette.middleware import Middleware
from starlette.middleware.trustedhost import TrustedHostMiddleware
from starlette.requests import Request
from starlette.responses import HTMLResponse, JSONResponse, Response
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

from tabula.errors import InputError, TabulaError
from tabula.studio.web import BODY_LIMIT, MAP_BODY_LIMIT, error_response, options, read_json
from tabula.workbench import SessionPool, Store
from tabula.workbench import service as api

__all__ = ["create_app", "from_environment", "CASE_VARIABLE", "HOSTS_VARIABLE", "Studio", "ENDPOINTS", "SOLVERS", "HELPERS", "LOOPBACK_HOSTS"]

SOLVERS = 2
"""Worker threads that synthesize, verify and draw at once; further requests wait for one."""
HELPERS = 4
"""Worker threads for light work (parsing an utterance, map images, uploads)."""
CASE_VARIABLE = "TABULA_STUDIO_CASE"
"""Environment variable naming the case file the page opens with (empty or unset: a blank grid)."""
HOSTS_VARIABLE = "TABULA_STUDIO_HOSTS"
"""Environment variable: ``*`` to answer any Host header, else host names answered besides the loopback ones."""
LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "::1", "[::1]", "testserver")
"""Host headers a loopback studio answers (others are refused, against DNS rebinding)."""

ENDPOINTS = (
    ("GET", "/api", "this list"),
    ("GET", "/api/domains", "the domains a case may use: shipped, then uploaded"),
    ("GET", "/api/domains/{name}", "one domain, as its file holds it (state, actions, catalog)"),
    ("POST", "/api/domains?name=FILE.json", "upload a domain file (body: the file's JSON)"),
    ("GET", "/api/maps", "the maps a case may name: bundled, then uploaded"),
    ("GET", "/api/maps/image?image=NAME", "a map's occupancy grid as PNG"),
    ("POST", "/api/maps", "upload a ROS map: {name: FILE.pgm, yaml: TEXT, pgm: BASE64}"),
    ("GET", "/api/examples", "the bundled example cases"),
    ("GET", "/api/examples/{name}", "one example case (tabula-case/1)"),
    ("GET", "/api/initial", "the case `tabula serve CASE` was started with, or null"),
    ("POST", "/api/parse", "hints of an utterance: {utterance, case?, domain?}"),
    ("POST", "/api/synthesize", "body: a case; {program, warnings, failed, text, steps, recordings}"),
    ("POST", "/api/verify", "{case | program+domain, properties}: tabula verify --format json"),
    ("POST", "/api/simulate", "{case | program+domain, events, steps}: tabula simulate --format json"),
    ("POST", "/api/render?kind=map|program&format=svg|png", "body: a case; its picture"),
    ("POST", "/api/export?format=json|text|dot|legacy|yasmin|svg|png", "body: a case; the program file"),
)
"""(method, path, what it does) of every endpoint; solving endpoints take ?backend=&time_limit=&session=."""


class Studio:
    """The app's state: the store of maps and domains, one session per page, the worker limits."""

    def __init__(self, store: Store, initial: Any = None) -> None:
        self.store = store
        self.pool = SessionPool(store)
        self.initial = initial
        api.warm_up()
        self.solvers = anyio.CapacityLimiter(SOLVERS)
        self.helpers = anyio.CapacityLimiter(HELPERS)

    async def solve(self, job: Callable[[], Any]) -> Any:
        return await anyio.to_thread.run_sync(job, limiter=self.solvers)

    async def help(self, job: Callable[[], Any]) -> Any:
        return await anyio.to_thread.run_sync(job, limiter=self.helpers)

    # ------------------------------------------------------------ the page and reference data

    async def page(self, request: Request) -> Response:
        html = (resources.files("tabula.studio") / "static" / "index.html").read_text(encoding="utf-8")
        return HTMLResponse(html)

    async def index(self, request: Request) -> Response:
        return JSONResponse({"endpoints": [{"method": m, "path": p, "does": d} for m, p, d in ENDPOINTS]})

    async def domains(self, request: Request) -> Response:
        return JSONResponse(await self.help(lambda: api.domain_list(self.store)))

    async def domain(self, request: Request) -> Response:
        name = request.path_params["name"]
        return JSONResponse(await self.help(lambda: self.store.domain(name).model_dump(mode="json")))

    async def upload_domain(self, request: Request) -> Response:
        data = await read_json(request, BODY_LIMIT)
        name = request.query_params.get("name")
        return JSONResponse(await self.help(lambda: api.upload_domain(self.store, name, data)))

    async def maps(self, request: Request) -> Response:
        return JSONResponse({"maps": [m.as_json() for m in await self.help(self.store.maps)]})

    async def map_image(self, request: Request) -> Response:
        image = request.query_params.get("image", "")
        png = await self.help(lambda: self.store.occupancy(image, "image").to_png())
        return Response(png, media_type="image/png", headers={"Cache-Control": "no-cache"})

    async def upload_map(self, request: Request) -> Response:
        data = await read_json(request, MAP_BODY_LIMIT)
        return JSONResponse((await self.help(lambda: api.upload_map(self.store, data))).as_json())

    async def examples(self, request: Request) -> Response:
        return JSONResponse(await self.help(api.example_list))

    async def example(self, request: Request) -> Response:
        name = request.path_params["name"]
        return JSONResponse(await self.help(lambda: api.example_data(name)))

    async def initial_case(self, request: Request) -> Response:
        return JSONResponse({"case": self.initial})

    # ------------------------------------------------------------ the library

    async def parse(self, request: Request) -> Response:
        data = await read_json(request)
        return JSONResponse(await self.help(lambda: api.parse(self.store, data)))

    async def synthesize(self, request: Request) -> Response:
        data, opts = await read_json(request), options(request)
        return JSONResponse(await self.solve(lambda: api.synthesize(self.pool, data, opts)))

    async def verify(self, request: Request) -> Response:
        data, opts = await read_json(request), options(request)
        return JSONResponse(await self.solve(lambda: api.verify(self.pool, data, opts)))

    async def simulate(self, request: Request) -> Response:
        data, opts = await read_json(request), options(request)
        return JSONResponse(await self.solve(lambda: api.simulate(self.pool, data, opts)))

    async def render(self, request: Request) -> Response:
        data, opts = await read_json(request), options(request)
        kind, fmt = request.query_params.get("kind", "map"), request.query_params.get("format", "svg")
        picture = await self.solve(lambda: api.render(self.pool, data, opts, kind, fmt))
        return Response(picture, media_type="image/svg+xml" if fmt == "svg" else "image/png")

    async def export(self, request: Request) -> Response:
        data, opts = await read_json(request), options(request)
        fmt = request.query_params.get("format", "json")
        body, media, name = await self.solve(lambda: api.export(self.pool, data, opts, fmt))
        return Response(body, media_type=media, headers={"Content-Disposition": f'attachment; filename="{name}"'})


async def _error(request: Request, exc: Exception) -> Response:
    return error_response(exc)


class SecurityHeaders:
    """ASGI middleware: nothing on the page may come from anywhere but the studio itself."""

    POLICY = ("default-src 'self'; img-src 'self' data: blob:; style-src 'self'; script-src 'self'; "
              "connect-src 'self'; object-src 'none'; frame-ancestors 'none'; base-uri 'none'")

    def __init__(self, app: Callable) -> None:
        self.app = app

    async def __call__(self, scope, receive, send) -> None:
        async def send_with_headers(message) -> None:
            if message["type"] == "http.response.start":
                message["headers"] = [*message.get("headers", []), (b"content-security-policy", self.POLICY.encode()),
                                      (b"x-content-type-options", b"nosniff")]
            await send(message)

        await self.app(scope, receive, send_with_headers)


def create_app(store: Store | None = None, initial: Any = None,
               allowed_hosts: tuple[str, ...] | None = LOOPBACK_HOSTS) -> Starlette:
    """The studio as an ASGI app. ``initial`` is the case JSON the page opens with; ``allowed_hosts`` the
    Host headers it answers (None: any, for a studio bound to a non-loopback address)."""
    studio = Studio(store or Store(), initial)
    routes = [
        Route("/", studio.page),
        Route("/api", studio.index),
        Route("/api/domains", studio.domains, methods=["GET"]),
        Route("/api/domains", studio.upload_domain, methods=["POST"]),
        Route("/api/domains/{name}", studio.domain),
        Route("/api/maps", studio.maps, methods=["GET"]),
        Route("/api/maps", studio.upload_map, methods=["POST"]),
        Route("/api/maps/image", studio.map_image),
        Route("/api/examples", studio.examples),
        Route("/api/examples/{name}", studio.example),
        Route("/api/initial", studio.initial_case),
        *(Route(f"/api/{name}", getattr(studio, name), methods=["POST"])
          for name in ("parse", "synthesize", "verify", "simulate", "render", "export")),
        Mount("/static", StaticFiles(packages=[("tabula.studio", "static")]), name="static"),
    ]
    middleware = [Middleware(SecurityHeaders)]
    if allowed_hosts:
        middleware.append(Middleware(TrustedHostMiddleware, allowed_hosts=list(allowed_hosts)))
    app = Starlette(routes=routes, middleware=middleware,
                    exception_handlers={InputError: _error, TabulaError: _error})
    app.state.studio = studio
    return app



def from_environment() -> Starlette:
    """The studio ``tabula serve`` starts (``uvicorn --factory tabula.studio.app:from_environment`` does the same):
    the case named by :data:`CASE_VARIABLE`, the host names of :data:`HOSTS_VARIABLE`."""
    from tabula.workbench.cases import open_case_file

    store = Store()
    path = os.environ.get(CASE_VARIABLE, "")
    initial = open_case_file(path, store) if path else None
    hosts = os.environ.get(HOSTS_VARIABLE, "")
    allowed = None if hosts == "*" else (*LOOPBACK_HOSTS, *filter(None, hosts.split(",")))
    return create_app(store, initial, allowed_hosts=allowed)
