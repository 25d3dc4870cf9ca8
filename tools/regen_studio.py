"""Drive the studio in headless Chromium: the browser tests' helpers, and the screenshots in docs/studio/.

    python tools/regen.py studio           # writes docs/studio/*.png
    python tools/regen.py --check studio   # exit status 1 if a screenshot docs/studio.md shows is missing

The browser is Debian's ``chromium`` (/usr/bin/chromium, installed by bootstrap.sh), driven through
Playwright's Python package with a fresh profile; nothing is downloaded. Screenshots depend on the
browser build and its fonts, so ``--check`` checks that each one exists with the expected size, not its bytes.
"""

from __future__ import annotations

import contextlib
import socket
import tempfile
import threading
import time
from pathlib import Path
from typing import Iterator

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
VIEWPORT = {"width": 1400, "height": 860}
SHOTS = ("groceries", "tidy", "spill", "hospital", "blank-groceries", "verify", "simulate", "pictures")
"""Screenshots of docs/studio/: one per example after synthesis, groceries built on a blank grid, a
counterexample on the map, a simulation stepped with event buttons, the pictures tab."""

GROCERIES_REGIONS = (("home base", (1, 1), (3, 3), ""), ("garage", (5, 1), (9, 5), "car(groceries)"),
                     ("kitchen", (12, 1), (17, 5), "cabinets"))
GROCERIES_UTTERANCE = "When I arrive, bring in the groceries."
GROCERIES_SKETCH = ((2, 2), (4, 2.5), (7, 3), (10.5, 3), (14.5, 3), (10.5, 4), (7, 3.5))


@contextlib.contextmanager
def live_studio(app=None) -> Iterator[str]:
    """The studio served by uvicorn on a free loopback port in a thread; yields its base URL."""
    import uvicorn

    from tabula.studio import create_app

    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
    server = uvicorn.Server(uvicorn.Config(app or create_app(), log_level="warning", lifespan="off"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + 30
    while not server.started:
        if time.monotonic() > deadline or not thread.is_alive():
            raise RuntimeError("the studio server did not start")
        time.sleep(0.02)
    try:
        yield f"http://127.0.0.1:{port}"
    finally:
        server.should_exit = True
        thread.join(10)
        sock.close()


@contextlib.contextmanager
def chromium(profile: Path | None = None) -> Iterator:
    """A Playwright browser context on /usr/bin/chromium with a fresh profile (RuntimeError if missing)."""
    from playwright.sync_api import sync_playwright

    if not CHROMIUM.is_file():
        raise RuntimeError(f"{CHROMIUM} is missing: install Debian's chromium (apt-get install chromium; bootstrap.sh does)")
    with contextlib.ExitStack() as stack:
        folder = profile or Path(stack.enter_context(tempfile.TemporaryDirectory(prefix="tabula-chromium-")))
        p = stack.enter_context(sync_playwright())
        context = p.chromium.launch_persistent_context(str(folder), executable_path=str(CHROMIUM), headless=True,
                                                       args=CHROMIUM_ARGS, viewport=VIEWPORT, accept_downloads=True)
        stack.callback(context.close)
        context.set_default_timeout(15000)
        yield context


class StudioPage:
    """One page of the studio, with what a person would do on it; ``problems`` collects console errors,
    page errors and requests that left the studio (a 4xx answer is the page's message to show, not a problem)."""

    ANSWERED = "Failed to load resource: the server responded with a status of 4"

    def __init__(self, context, base: str) -> None:
        self.base = base
        self.problems: list[str] = []
        self.page = context.new_page()
        self.page.on("console", lambda m: m.type == "error" and not m.text.startswith(self.ANSWERED)
                     and self.problems.append(f"console: {m.text}"))
        self.page.on("response", lambda r: r.status >= 500 and self.problems.append(f"HTTP {r.status}: {r.url}"))
        self.page.on("pageerror", lambda e: self.problems.append(f"page error: {e}"))
        self.page.on("request", lambda r: r.url.startswith((base, "data:", "blob:"))
                     or self.problems.append(f"request elsewhere: {r.url}"))
        self.page.goto(base + "/")
        self.page.wait_for_selector("body[data-ready='1']")

    def idle(self) -> None:
        self.page.wait_for_selector("body[data-busy='0']", state="attached")

    def screen(self, x: float, y: float) -> tuple[float, float]:
        """Where map point (x, y) is on the screen."""
        return tuple(self.page.evaluate("([x, y]) => window.tabulaStudio.view.toScreen(x, y)", [x, y]))

    def drag(self, points) -> None:
        mouse = self.page.mouse
        mouse.move(*self.screen(*points[0]))
        mouse.down()
        for p in points[1:]:
            mouse.move(*self.screen(*p), steps=6)
        mouse.up()

    def tool(self, name: str) -> None:
        self.page.click(f"[data-tool={name}]")

    def draw_region(self, name: str, corner: tuple, other: tuple, objects: str = "") -> None:
        """Drag a rectangle, type its name (and its objects) in the Regions panel."""
        self.tool("rect")
        self.drag([corner, other])
        index = self.page.locator(".region-item").count() - 1
        self.page.keyboard.type(name)
        self.page.keyboard.press("Tab")
        if objects:
            field = self.page.locator(f'.region-item[data-index="{index}"] .region-objects')
            field.fill(objects)
            field.press("Tab")

    def add_recording(self, utterance: str, sketch) -> None:
        self.page.click("[data-tab=recordings]")
        self.page.click("#add-recording")
        self.page.keyboard.type(utterance)
        self.page.keyboard.press("Tab")
        self.tool("sketch")
        self.drag(sketch)

    def synthesize(self) -> str:
        """Press Synthesize; the status line once the answer is shown."""
        self.page.click("#synthesize")
        self.page.wait_for_selector("#status[data-state=ok], #status[data-state=error]")
        self.idle()
        return self.page.inner_text("#status")

    def open_example(self, name: str) -> None:
        self.page.select_option("#example-select", name)
        self.page.wait_for_selector(f"#status:has-text('opened {name}')")
        self.idle()

    def steps(self) -> list[str]:
        return self.page.locator("#program li.step").all_inner_texts()

    def answer(self) -> dict:
        return self.page.evaluate("() => window.tabulaStudio.answer")

    def case(self) -> dict:
        return self.page.evaluate("() => window.tabulaStudio.caseJSON()")

    def build_groceries(self) -> None:
        """The groceries example from a blank grid, by clicks and typing only."""
        for name, a, b, objects in GROCERIES_REGIONS:
            self.draw_region(name, a, b, objects)
        self.add_recording(GROCERIES_UTTERANCE, GROCERIES_SKETCH)


def _shoot(studio: StudioPage, name: str) -> None:
    """Bring the page to the state screenshot ``name`` shows."""
    if name == "blank-groceries":
        studio.build_groceries()
        studio.synthesize()
        return
    studio.open_example(name if name in ("groceries", "tidy", "spill", "hospital") else "groceries")
    studio.synthesize()
    page = studio.page
    if name in ("verify", "simulate"):
        page.click("[data-tab=verify]")
        page.fill("#properties", "always (put -> carrying)\neventually at(kitchen)")
        page.click("#verify")
        page.wait_for_selector(".cx-show")
        page.click(".cx-show")
    if name == "simulate":
        page.click(".cx-simulate")
        studio.idle()
        page.click(".sim-event[data-token=approach]")
        studio.idle()
        for _ in range(3):
            page.click("#sim-step")
            studio.idle()
    if name == "pictures":
        page.click("[data-tab=pictures]")
        page.wait_for_function("() => document.getElementById('picture-program').naturalWidth > 0")


def screenshots(out_dir: Path) -> list[Path]:
    """Take every screenshot of :data:`SHOTS` into ``out_dir``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    with live_studio() as base, chromium() as context:
        for name in SHOTS:
            studio = StudioPage(context, base)
            _shoot(studio, name)
            path = out_dir / f"studio-{name}.png"
            studio.page.screenshot(path=str(path))
            studio.page.close()
            written.append(path)
    return written


def regenerate(root: Path, check: bool) -> list[Path]:
    """Write the screenshots (or, with ``check``, list those missing or of the wrong size)."""
    folder = root / "docs" / "studio"
    if not check:
        return screenshots(folder)
    from PIL import Image

    stale = []
    for name in SHOTS:
        path = folder / f"studio-{name}.png"
        if not path.is_file() or Image.open(path).size != (VIEWPORT["width"], VIEWPORT["height"]):
            stale.append(path)
    return stale
